"""The pure parts of "go to": map inflation, waypoints, blocked-path checks, headings."""

from __future__ import annotations

import math

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

from core.simulation.grid import FREE, OCCUPIED, UNKNOWN, OccupancyGrid
from core.simulation.navigation import first_blocked, heading, inflate, waypoints

cells = arrays(
    np.int8,
    st.tuples(st.integers(1, 12), st.integers(1, 12)),
    elements=st.sampled_from([UNKNOWN, FREE, OCCUPIED]),
)


@settings(max_examples=60, deadline=None)
@given(cells=cells, radius=st.floats(0.0, 0.5))
def test_inflation_occupies_exactly_the_cells_within_reach(
    cells: np.ndarray, radius: float
) -> None:
    grid = OccupancyGrid(cells, 0.1)
    grown = inflate(grid, radius).cells
    reach = radius / 0.1 + 0.5
    occupied = np.argwhere(cells == OCCUPIED)
    for row, col in np.ndindex(cells.shape):
        near = any(math.hypot(row - r, col - c) <= reach for r, c in occupied)
        assert (grown[row, col] == OCCUPIED) == near
        if not near:
            assert grown[row, col] == cells[row, col]


def test_waypoints_are_spaced_and_end_at_the_goal() -> None:
    path = [(float(i), 0.0) for i in range(23)]
    assert waypoints(path, 6.0) == [6, 12, 18, 22]
    assert waypoints(path[:1], 6.0) == []
    assert waypoints(path[:2], 6.0) == [1]


def test_first_blocked_finds_the_first_occupied_point() -> None:
    cells = np.full((3, 5), FREE, dtype=np.int8)
    cells[1, 3] = OCCUPIED
    grid = OccupancyGrid(cells, 1.0)
    path = [(0.5, 1.5), (1.5, 1.5), (2.5, 1.5), (3.5, 1.5), (4.5, 1.5)]
    assert first_blocked(grid, path) == 3
    assert first_blocked(grid, path[:3]) is None
    assert first_blocked(grid, []) is None


def test_heading_points_at_the_target_or_keeps_the_old_yaw() -> None:
    assert heading((0.0, 0.0), (0.0, 2.0), 0.0) == math.pi / 2
    assert heading((1.0, 1.0), (1.0, 1.0), 0.7) == 0.7
