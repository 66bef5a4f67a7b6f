# Installs the ROS-free simulator package e2map_sim (test/src) with catkin_python_setup().
from catkin_pkg.python_setup import generate_distutils_setup
from setuptools import setup

setup(**generate_distutils_setup(packages=["e2map_sim"], package_dir={"": "src"}))
