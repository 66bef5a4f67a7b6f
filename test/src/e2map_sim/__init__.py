"""e2map_sim: the MuJoCo simulator of the E2Map stack and its world file, ROS-free.

world   load_world / World / WorldObject / write_ground_truth (config/worlds/*.yaml)
raster  World -> occupancy and label rasters (the sample map of config/maps/room)
mjcf    World -> MuJoCo MJCF
sim     Simulator: diff-drive base, RGB-D + segmentation camera, laser, contacts
"""

from .world import World, WorldError, WorldObject, default_world_path, load_world, write_ground_truth

__all__ = ["World", "WorldError", "WorldObject", "default_world_path", "load_world", "write_ground_truth"]
