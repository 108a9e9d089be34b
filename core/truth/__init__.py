"""Ground truth: what holds in a scenario's true world. Which places its true map lets the
robot reach, the shortest plans of a sub-task or mission, how many sub-task sequences
complete a mission, and the mission distributions drawn from feasible missions.

May import ``core.simulation`` (the grid the true map is rasterised on), ``core.world``,
``core.ltl``, ``core.scenario`` and ``core.errors``.
"""
