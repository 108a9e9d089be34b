"""Which locations the robot can reach on the true map, and the "go to" decisions it blocks.

This is the symbolic stand-in for the physical world's report of a blocked "go to": the
true map (every footprint, the obstacles unknown to the robot included, inflated by the
robot's radius) is rasterised, and a location is reachable when some free cell inside it
is connected to the robot's start. Ground truth uses it; at run time the physical world is
the one that finds a path blocked, once its sensors have seen the obstacle.
"""

from __future__ import annotations

import networkx as nx
import numpy as np

from core.scenario.model import Scenario, Skill
from core.simulation.grid import navigation_graph, rasterize, snap
from core.world.decisions import Decision


def unreachable_locations(scenario: Scenario, *, resolution: float | None = None) -> frozenset[str]:
    """Ids of the locations no path reaches from the robot's start on the true map.

    The grid's cells default to half the robot's radius: fine enough for any gap the robot
    fits through, as footprints are grown by the radius plus half a cell.
    """
    grid = rasterize(
        scenario,
        include_unknown_obstacles=True,
        inflate=scenario.robot.radius,
        resolution=scenario.robot.radius / 2 if resolution is None else resolution,
    )
    graph = navigation_graph(grid, unknown_is_free=False)
    start = snap(grid, graph, scenario.robot.position)
    if start is None:
        return frozenset(loc.id for loc in scenario.locations)
    component = nx.node_connected_component(graph, start)
    unreachable = set()
    for location in scenario.locations:
        rows, cols = np.nonzero(grid.cells_in(location))
        if not any(cell in component for cell in zip(rows.tolist(), cols.tolist(), strict=True)):
            unreachable.add(location.id)
    return frozenset(unreachable)


def blocked_reason(
    scenario: Scenario, decision: Decision, unreachable: frozenset[str]
) -> str | None:
    """Why ``decision`` is blocked by the map (a "go to" an unreachable place), else None."""
    if decision.skill is Skill.GO_TO and decision.argument in unreachable:
        name = scenario.location(decision.argument).name
        return f"No path leads to {name}: obstacles block every way there."
    return None
