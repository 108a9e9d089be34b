"""The physical world: the pybullet scene, the depth camera, the occupancy grid and the
robot's map, navigation on it, top-down snapshots, and the executor over it.

May import ``core.world``, ``core.scenario`` and ``core.errors``. pybullet loads only when a
world is set up, so a world can be built and passed around without a simulator.
"""
