"""Path parameters of the nodes, resolved without ROS."""

import os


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


def default_journal_path(ros_home):
    """The reflection journal used when ~journal is "": <ros_home>/e2map/reflections.jsonl."""
    return os.path.join(ros_home, "e2map", "reflections.jsonl")


def default_map_path():
    """The sample room's E2Map (config/maps/room beside the package sources, built by make build
    from the simulator): the map the CLI uses when none is given. "" if it is not there."""
    here = os.path.dirname(os.path.abspath(__file__))
    room = os.path.normpath(os.path.join(here, "..", "..", "..", "config", "maps", "room"))
    return room if os.path.isfile(os.path.join(room, "e2map.yaml")) else ""
