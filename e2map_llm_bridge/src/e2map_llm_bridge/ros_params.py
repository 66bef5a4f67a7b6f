"""Node parameters -> library configuration (the only rospy use besides the nodes)."""

import rospy

from .config import load_config


def bridge_config_from_params(roles=None):
    """The BridgeConfig of a node from its private parameters.

    ``~models_config`` (default "": the library's default config/llm_models.yaml, or
    $E2MAP_LLM_CONFIG) is loaded; ``~backend``, ``~base_url`` and ``~model`` override it
    for ``roles`` (default all) when set (non-empty). Raises ConfigError on a bad file or
    value, and when a role needs an API key that is not in the environment, so the node
    fails at start rather than at the first request.
    """
    path = rospy.get_param("~models_config", "") or None
    cfg = load_config(path)
    cfg = cfg.with_overrides(backend=rospy.get_param("~backend", "") or None,
                             base_url=rospy.get_param("~base_url", "") or None,
                             model=rospy.get_param("~model", "") or None,
                             roles=roles)
    for name in (roles or cfg.roles.keys()):
        role = cfg.role(name)
        if role.backend != "offline":
            role.resolve_api_key()
    return cfg
