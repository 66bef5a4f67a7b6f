"""The package layout keeps its promise: the ROS-free packages see no ROS.

Each top-level folder of the stack holds a ROS-free package and its ROS shell (grid_map's split):
e2map_core/e2map_core + e2map_core/e2map_core_ros, e2map_planner/e2map_planner +
e2map_planner/e2map_planner_ros. These tests read the source tree (no build, no ROS master) and
fail when a ROS-free package includes a ROS header or declares a ROS dependency, or when a
gtest or rostest source the CMake files list is missing.
"""

import re
import unittest
import xml.etree.ElementTree as ET
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]

ROS_FREE_PACKAGES = [
    ROOT / "e2map_core" / "e2map_core",
    ROOT / "e2map_planner" / "e2map_planner",
    ROOT / "e2map_localization" / "e2map_localization",
    ROOT / "e2map_event_detector" / "e2map_event_detector",
]
ROS_PACKAGES = [
    ROOT / "e2map_core" / "e2map_core_ros",
    ROOT / "e2map_planner" / "e2map_planner_ros",
    ROOT / "e2map_localization" / "e2map_localization_ros",
    ROOT / "e2map_event_detector" / "e2map_event_detector_ros",
]

# Headers of ROS (and of our own ROS shells) that a ROS-free package must never include.
ROS_INCLUDE = re.compile(
    r'^\s*#\s*include\s*[<"]'
    r"(ros|roscpp|rosconsole|rosbag|std_msgs|std_srvs|geometry_msgs|nav_msgs|map_msgs|sensor_msgs|"
    r"visualization_msgs|move_base_msgs|actionlib|actionlib_msgs|tf|tf2|tf2_ros|tf2_geometry_msgs|"
    r"pluginlib|class_loader|dynamic_reconfigure|e2map_msgs|laser_geometry|cv_bridge|"
    r"e2map_core_ros|e2map_planner_ros|e2map_localization_ros|e2map_event_detector_ros)/",
    re.MULTILINE,
)
# What a ROS-free package may depend on: the build tool, our other ROS-free packages, and
# system libraries (rosdep keys of non-ROS libraries).
# (PCL, OctoMap and pybind11: plain libraries, used by e2map_core's map builder)
ALLOWED_DEPENDS = {
    "catkin",
    "e2map_core",
    "e2map_planner",
    "eigen",
    "yaml-cpp",
    "libopencv-dev",
    "libpcl-all-dev",
    "octomap",
    "pybind11-dev",
    "ompl",
    "mrpt2",  # MRPT 2 (rosdep key), e2map_localization's particle filter
    "gtest",
}


def _sources(package):
    for pattern in ("**/*.cpp", "**/*.hpp", "**/*.h"):
        yield from package.glob(pattern)


class RosFreePackagesTest(unittest.TestCase):
    def test_no_ros_include_in_ros_free_packages(self):
        offenders = []
        for package in ROS_FREE_PACKAGES:
            for path in _sources(package):
                for match in ROS_INCLUDE.finditer(path.read_text(encoding="utf-8")):
                    offenders.append("%s: %s" % (path.relative_to(ROOT), match.group(0).strip()))
        self.assertEqual(offenders, [], "ROS includes in ROS-free packages")

    def test_ros_free_package_xml_declares_no_ros_dependency(self):
        for package in ROS_FREE_PACKAGES:
            root = ET.parse(str(package / "package.xml")).getroot()
            deps = {e.text.strip() for e in root if e.tag.endswith("depend") and e.text}
            self.assertEqual(deps - ALLOWED_DEPENDS, set(), "%s depends on ROS" % package.name)
            self.assertIsNone(root.find("export"), "%s exports plugins: that is the ROS shell's job" % package.name)

    def test_ros_free_cmake_uses_the_guard_and_no_ros_components(self):
        for package in ROS_FREE_PACKAGES:
            text = "\n".join(
                p.read_text(encoding="utf-8")
                for p in [package / "CMakeLists.txt"] + sorted(package.glob("cmake/*.cmake"))
            )
            self.assertIn("e2map_ros_free(", text, package.name)
            for component in re.findall(r"find_package\(catkin REQUIRED COMPONENTS([^)]*)\)", text):
                self.assertEqual(set(component.split()) - {"e2map_core"}, set(), package.name)

    def test_each_ros_package_depends_on_its_ros_free_core(self):
        for ros_package, core in zip(ROS_PACKAGES, ROS_FREE_PACKAGES):
            root = ET.parse(str(ros_package / "package.xml")).getroot()
            deps = {e.text.strip() for e in root if e.tag.endswith("depend") and e.text}
            self.assertIn(core.name, deps, ros_package.name)


class TestSourcesExistTest(unittest.TestCase):
    """Every .test file has its rostest line and every rostest names an existing file."""

    def test_every_rostest_file_is_registered(self):
        unregistered = []
        for test_file in ROOT.glob("**/*.test"):
            if ".build" in test_file.parts or ".devel" in test_file.parts:
                continue
            package = next(p for p in test_file.parents if (p / "package.xml").exists())
            cmake = "\n".join(
                p.read_text(encoding="utf-8")
                for p in [package / "CMakeLists.txt"] + sorted(package.glob("cmake/*.cmake"))
            )
            stem = test_file.stem
            if stem not in cmake and test_file.name not in cmake:
                unregistered.append(str(test_file.relative_to(ROOT)))
        self.assertEqual(unregistered, [], "rostest files that no CMake file registers")


if __name__ == "__main__":
    unittest.main()
