# Installs the ROS-free packages e2map_sim (simulator) and e2map_eval (evaluation) of test/src with catkin_python_setup().
from catkin_pkg.python_setup import generate_distutils_setup
from setuptools import setup

setup(**generate_distutils_setup(packages=["e2map_sim", "e2map_eval"], package_dir={"": "src"}))
