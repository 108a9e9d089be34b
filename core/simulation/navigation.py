"""Pure helpers of the ``go to`` skill: the map the planner sees, and the path the robot drives.

The robot is a disc; planning treats it as a point on a map whose occupied cells are grown
by its radius. Unknown cells stay traversable (the robot is optimistic about what it has not
seen), so a path may run into an obstacle found on the way, and is then re-planned.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

from core.simulation.grid import OCCUPIED, XY, OccupancyGrid


def inflate(grid: OccupancyGrid, radius: float) -> OccupancyGrid:
    """``grid`` with every cell within ``radius`` (plus half a cell) of an occupied cell occupied.

    The half cell matches :func:`core.simulation.grid.rasterize`, so the prior map and the map
    built from scans are grown alike.
    """
    reach = radius / grid.resolution + 0.5
    span = math.floor(reach)
    occupied = grid.cells == OCCUPIED
    grown = occupied.copy()
    rows, cols = occupied.shape
    for d_row in range(-span, span + 1):
        for d_col in range(-span, span + 1):
            if abs(d_row) >= rows or abs(d_col) >= cols:
                continue
            if (d_row or d_col) and math.hypot(d_row, d_col) <= reach:
                src = occupied[
                    max(0, -d_row) : rows - max(0, d_row), max(0, -d_col) : cols - max(0, d_col)
                ]
                grown[
                    max(0, d_row) : rows - max(0, -d_row), max(0, d_col) : cols - max(0, -d_col)
                ] |= src
    cells = grid.cells.copy()
    cells[grown] = OCCUPIED
    return OccupancyGrid(cells, grid.resolution, grid.origin)


def waypoints(path: Sequence[XY], spacing: float) -> list[int]:
    """Indices of points along ``path`` about ``spacing`` metres apart, ending at its last.

    The first point (where the robot already stands) is left out.
    """
    chosen: list[int] = []
    travelled = 0.0
    for index in range(1, len(path)):
        travelled += math.dist(path[index - 1], path[index])
        if travelled >= spacing or index == len(path) - 1:
            chosen.append(index)
            travelled = 0.0
    return chosen


def first_blocked(grid: OccupancyGrid, path: Sequence[XY]) -> int | None:
    """Index of the first point of ``path`` on an occupied cell of ``grid``, or None."""
    if not path:
        return None
    cells = np.array([grid.cell_of(point) for point in path])
    hit = np.nonzero(grid.cells[cells[:, 0], cells[:, 1]] == OCCUPIED)[0]
    return int(hit[0]) if len(hit) else None


def heading(start: XY, end: XY, default: float) -> float:
    """The yaw from ``start`` to ``end``, or ``default`` when they coincide."""
    dx, dy = end[0] - start[0], end[1] - start[1]
    return math.atan2(dy, dx) if math.hypot(dx, dy) > 1e-9 else default
