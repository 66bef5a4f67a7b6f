"""The library e2map_llm_bridge must not import ROS: every module is walked with ast and
any import of a ROS module, anywhere in it (also inside functions), fails the test."""

import ast
import os

import pytest

SRC = os.path.normpath(os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "src"))
LIBRARY = os.path.join(SRC, "e2map_llm_bridge")
ADAPTERS = os.path.join(SRC, "e2map_llm_bridge_ros")

#: Top-level modules of ROS 1 (plus our ROS adapters) the library must not use.
ROS_MODULES = {
    "rospy",
    "roslib",
    "rosgraph",
    "rosbag",
    "rospkg",
    "rosservice",
    "rostopic",
    "rosnode",
    "roslaunch",
    "rostest",
    "actionlib",
    "tf",
    "tf2_ros",
    "tf2_py",
    "tf2_geometry_msgs",
    "cv_bridge",
    "genpy",
    "genmsg",
    "message_filters",
    "dynamic_reconfigure",
    "catkin",
    "catkin_pkg",
    "e2map_llm_bridge_ros",
}


def is_ros_module(name):
    top = name.split(".")[0]
    return top in ROS_MODULES or top.endswith("_msgs") or top.endswith("_srvs")


def imported_names(tree):
    """(line, module) of every import statement and every literal __import__ /
    importlib.import_module call in a module's syntax tree."""
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            for alias in node.names:
                yield node.lineno, alias.name
        elif isinstance(node, ast.ImportFrom) and node.level == 0 and node.module:
            yield node.lineno, node.module
        elif isinstance(node, ast.Call) and node.args:
            func = node.func
            fname = func.id if isinstance(func, ast.Name) else func.attr if isinstance(func, ast.Attribute) else ""
            arg = node.args[0]
            if (
                fname in ("__import__", "import_module")
                and isinstance(arg, ast.Constant)
                and isinstance(arg.value, str)
            ):
                yield node.lineno, arg.value


def python_files(top):
    for root, _dirs, files in os.walk(top):
        for f in sorted(files):
            if f.endswith(".py"):
                yield os.path.join(root, f)


def ros_imports(path):
    with open(path) as f:
        tree = ast.parse(f.read(), filename=path)
    return [
        "%s:%d imports %s" % (os.path.relpath(path, SRC), line, name)
        for line, name in imported_names(tree)
        if is_ros_module(name)
    ]


def test_library_imports_no_ros_module():
    files = list(python_files(LIBRARY))
    assert len(files) > 20, files  # the walk found the library
    found = [hit for path in files for hit in ros_imports(path)]
    assert not found, "the ROS-free library imports ROS:\n" + "\n".join(found)


def test_checker_sees_lazy_and_aliased_imports(tmp_path):
    probe = tmp_path / "probe.py"
    probe.write_text(
        "import numpy\n"
        "def f():\n    from sensor_msgs.msg import Image\n"
        "def g():\n    import rospy as r\n"
        "def h():\n    import importlib\n    importlib.import_module('tf2_ros')\n"
        "from e2map_llm_bridge_ros import params\n"
        "from std_srvs.srv import Trigger\n"
    )
    names = sorted(hit.split(" imports ")[1] for hit in ros_imports(str(probe)))
    assert names == ["e2map_llm_bridge_ros", "rospy", "sensor_msgs.msg", "std_srvs.srv", "tf2_ros"]


@pytest.mark.parametrize("name", ["params", "server_emotion", "msg_convert"])
def test_adapters_exist_on_the_ros_side(name):
    assert os.path.isfile(os.path.join(ADAPTERS, name + ".py"))
    assert not os.path.exists(os.path.join(LIBRARY, name + ".py"))


def test_no_ros_prefixed_module_left_in_the_library():
    assert [f for f in os.listdir(LIBRARY) if f.startswith("ros_")] == []
