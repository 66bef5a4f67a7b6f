"""Node parameters -> the library's settings objects and configuration (rospy side)."""

import rospy

from e2map_llm_bridge.config import load_config
from e2map_llm_bridge.paths import resolve_path
from e2map_llm_bridge.settings import settings_from_mapping


def read_settings(cls):
    """The node's settings: its private parameters (``~<field>``) read once into ``cls``
    (a dataclass of e2map_llm_bridge.settings; unset fields keep its defaults). Unknown
    private parameters are logged as a warning (a typo must not pass unnoticed). Raises
    ConfigError on a value of the wrong type or out of range."""
    params = rospy.get_param("~", {})
    settings, unknown = settings_from_mapping(cls, params)
    if unknown:
        known = ", ".join(sorted(cls.__dataclass_fields__))
        rospy.logwarn(
            "%s: unknown parameter(s) %s ignored (known: %s)",
            rospy.get_name(),
            ", ".join("~" + k for k in unknown),
            known,
        )
    return settings


def bridge_config(settings, roles=None):
    """The BridgeConfig of a node from its ModelRoleParams settings.

    ``models_config`` ("" = the library's default config/llm_models.yaml, or
    $E2MAP_LLM_CONFIG) is loaded; ``backend``, ``base_url`` and ``model`` override it for
    ``roles`` (default all) when non-empty. Raises ConfigError on a bad file or value, and
    when a role needs an API key that is not in the environment, so the node fails at
    start rather than at the first request.
    """
    path = resolve_path(settings.models_config) or None
    cfg = load_config(path)
    cfg = cfg.with_overrides(
        backend=settings.backend or None, base_url=settings.base_url or None, model=settings.model or None, roles=roles
    )
    for name in roles or cfg.roles.keys():
        role = cfg.role(name)
        if role.backend != "offline":
            role.resolve_api_key()
    return cfg
