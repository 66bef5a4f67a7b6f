# Used by catkin_python_setup(); do not run directly (see catkin docs).
from setuptools import setup
from catkin_pkg.python_setup import generate_distutils_setup

setup(**generate_distutils_setup(
    packages=["e2map_llm_bridge"],
    package_dir={"": "src"},
))
