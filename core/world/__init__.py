"""The symbolic world: the decision set, the robot's state, skill effects, goals, the
interface a run executes decisions against, and cautions on a prediction set.

May import ``core.scenario`` and ``core.errors``; it knows nothing of LTL, geometry or
simulation, so that the skill effects are the same in every world built on it.
"""
