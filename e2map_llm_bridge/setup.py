# Used by catkin_python_setup(); do not run directly (see catkin docs).
# e2map_llm_bridge: the ROS-free library; e2map_llm_bridge_ros: its ROS adapters.
from catkin_pkg.python_setup import generate_distutils_setup
from setuptools import setup

setup(
    **generate_distutils_setup(
        packages=["e2map_llm_bridge", "e2map_llm_bridge_ros"],
        package_dir={"": "src"},
    )
)
