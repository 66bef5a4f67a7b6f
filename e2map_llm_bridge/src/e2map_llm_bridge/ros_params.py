"""Node parameters -> library configuration (the only rospy use besides the nodes)."""

import os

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
    path = resolve_path(rospy.get_param("~models_config", "")) or None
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


def resolve_path(path, must_exist=True, environ=None):
    """An absolute path for a path parameter.

    roslaunch starts nodes in $ROS_HOME, so a relative path is meant from the directory
    roslaunch was started in ($PWD, inherited): a relative path that exists from the
    node's working directory is taken from there, else it is taken from $PWD (for inputs
    only if it exists there). "" stays "".
    """
    if not path:
        return ""
    env = os.environ if environ is None else environ
    path = os.path.expanduser(path)
    if os.path.isabs(path):
        return path
    if must_exist and os.path.exists(path):
        return os.path.abspath(path)
    pwd = env.get("PWD", "")
    if pwd:
        candidate = os.path.join(pwd, path)
        if not must_exist or os.path.exists(candidate):
            return os.path.normpath(candidate)
    return os.path.abspath(path)
