# Installs the ROS-free packages of test/src with catkin_python_setup():
# e2map_sim (the simulator) and e2map_eval (the evaluation).
from catkin_pkg.python_setup import generate_distutils_setup
from setuptools import setup

setup(**generate_distutils_setup(packages=["e2map_sim", "e2map_eval"], package_dir={"": "src"}))
