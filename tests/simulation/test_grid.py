"""The occupancy grid: cell arithmetic, rasterised footprints, and A* paths."""

import itertools
import math

import networkx as nx
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from core.scenario.loader import load
from core.scenario.model import Region
from core.simulation.grid import (
    FREE,
    OCCUPIED,
    UNKNOWN,
    OccupancyGrid,
    navigation_graph,
    rasterize,
    shortest_path,
    snap,
)


def _grid(rows: list[str], resolution: float = 1.0) -> OccupancyGrid:
    """A grid from text, top row last in y: '.' free, '#' occupied, '?' unknown."""
    codes = {".": FREE, "#": OCCUPIED, "?": UNKNOWN}
    cells = np.array([[codes[ch] for ch in row] for row in reversed(rows)], dtype=np.int8)
    return OccupancyGrid(cells, resolution)


@given(
    x=st.floats(-5, 5, allow_nan=False),
    y=st.floats(-5, 5, allow_nan=False),
    resolution=st.sampled_from([0.05, 0.1, 0.25]),
)
def test_a_point_lies_in_the_cell_whose_centre_is_nearest(
    x: float, y: float, resolution: float
) -> None:
    grid = OccupancyGrid.filled((2.0, 2.0), resolution, origin=(-1.0, 0.5))
    cx, cy = grid.centre_of(grid.cell_of((x, y)))
    assert abs(cx - x) <= resolution / 2 + 1e-9
    assert abs(cy - y) <= resolution / 2 + 1e-9


def test_cells_are_row_along_y_and_col_along_x() -> None:
    grid = OccupancyGrid.filled((4.0, 2.0), 0.5, FREE)
    assert grid.shape == (4, 8)
    assert grid.cell_of((3.9, 0.1)) == (0, 7)
    assert grid.centre_of((3, 0)) == (0.25, 1.75)
    assert grid.in_bounds((3, 7)) and not grid.in_bounds((4, 0)) and not grid.in_bounds((0, -1))


def test_a_grid_is_read_only_and_checked() -> None:
    grid = OccupancyGrid.filled((1.0, 1.0), 0.5)
    with pytest.raises(ValueError, match="read-only"):
        grid.cells[0, 0] = FREE
    with pytest.raises(ValueError, match="int8"):
        OccupancyGrid(np.zeros((2, 2)), 0.5)
    with pytest.raises(ValueError, match="UNKNOWN, FREE or OCCUPIED"):
        OccupancyGrid(np.full((2, 2), 7, dtype=np.int8), 0.5)
    with pytest.raises(ValueError, match="positive"):
        OccupancyGrid(np.zeros((2, 2), dtype=np.int8), 0.0)


def test_path_goes_around_a_wall_and_is_shortest() -> None:
    grid = _grid(
        [
            ".....",
            ".###.",
            ".....",
        ]
    )
    path = shortest_path(grid, (0.5, 1.5), (4.5, 1.5), unknown_is_free=False)
    assert path is not None
    assert path[0] == (0.5, 1.5) and path[-1] == (4.5, 1.5)
    length = sum(math.dist(a, b) for a, b in itertools.pairwise(path))
    assert length == pytest.approx(6.0)  # no diagonal past the wall's end cells


def test_diagonal_steps_never_cut_corners() -> None:
    grid = _grid(
        [
            ".#",
            "#.",
        ]
    )
    assert shortest_path(grid, (0.5, 1.5), (1.5, 0.5), unknown_is_free=False) is None
    graph = navigation_graph(grid, unknown_is_free=False)
    assert graph.number_of_edges() == 0


def test_unknown_cells_are_free_only_when_asked() -> None:
    grid = _grid([".?."])
    assert shortest_path(grid, (0.5, 0.5), (2.5, 0.5), unknown_is_free=False) is None
    assert shortest_path(grid, (0.5, 0.5), (2.5, 0.5), unknown_is_free=True) == [
        (0.5, 0.5),
        (1.5, 0.5),
        (2.5, 0.5),
    ]


def test_region_goal_stops_at_the_first_cell_inside() -> None:
    grid = _grid(["......"])
    region = Region(centre=(4.5, 0.5), size=(3.0, 1.0))
    path = shortest_path(grid, (0.5, 0.5), region, unknown_is_free=False)
    assert path is not None and path[-1] == (3.5, 0.5)


def test_start_inside_an_inflated_footprint_snaps_to_the_nearest_free_cell() -> None:
    grid = _grid(["#...."], resolution=0.25)
    path = shortest_path(grid, (0.1, 0.1), (1.1, 0.1), unknown_is_free=False)
    assert path is not None and path[0] == (0.375, 0.125)


def test_rasterize_inflates_footprints_by_the_robot_radius() -> None:
    kitchen = load("kitchen")
    bare = rasterize(kitchen, include_unknown_obstacles=True, inflate=0.0)
    fat = rasterize(kitchen, include_unknown_obstacles=True, inflate=kitchen.robot.radius)
    assert (bare.cells == OCCUPIED).sum() < (fat.cells == OCCUPIED).sum()
    assert bare.cells[bare.cell_of((4.0, 5.5))] == OCCUPIED  # the fridge
    assert bare.cells[bare.cell_of((4.0, 4.6))] == FREE  # in front of it
    assert fat.cells[fat.cell_of((4.0, 5.0))] == OCCUPIED  # within a radius of it
    assert bare.cells[bare.cell_of((0.02, 3.0))] == OCCUPIED  # the thin west wall


def test_every_kitchen_location_is_reachable() -> None:
    kitchen = load("kitchen")
    grid = rasterize(kitchen, include_unknown_obstacles=True, inflate=kitchen.robot.radius)
    graph = navigation_graph(grid, unknown_is_free=False)
    for location in kitchen.locations:
        path = shortest_path(
            grid, kitchen.robot.position, location, unknown_is_free=False, graph=graph
        )
        assert path is not None, location.id
        assert location.contains(path[-1])


def test_the_city_cars_box_in_location_c_on_the_true_map_only() -> None:
    city = load("city")
    location_c, start = city.location("location_C"), city.robot.position
    prior = rasterize(city, include_unknown_obstacles=False, inflate=0.4, resolution=0.2)
    true = rasterize(city, include_unknown_obstacles=True, inflate=0.4, resolution=0.2)
    assert shortest_path(prior, start, location_c, unknown_is_free=False) is not None
    graph = navigation_graph(true, unknown_is_free=False)
    assert shortest_path(true, start, location_c, unknown_is_free=False, graph=graph) is None
    to_b = shortest_path(
        true, start, city.location("location_B"), unknown_is_free=False, graph=graph
    )
    assert to_b is not None and city.location("location_B").contains(to_b[-1])


@settings(max_examples=60, deadline=None)
@given(
    cells=st.lists(
        st.lists(st.sampled_from([FREE, FREE, FREE, OCCUPIED, UNKNOWN]), min_size=6, max_size=6),
        min_size=5,
        max_size=5,
    ),
    start=st.tuples(st.integers(0, 4), st.integers(0, 5)),
    goal=st.tuples(st.integers(0, 4), st.integers(0, 5)),
    unknown_is_free=st.booleans(),
)
def test_paths_are_connected_traversable_and_shortest(
    cells: list[list[int]], start: tuple[int, int], goal: tuple[int, int], unknown_is_free: bool
) -> None:
    grid = OccupancyGrid(np.array(cells, dtype=np.int8), 0.5, origin=(1.0, -2.0))
    graph = navigation_graph(grid, unknown_is_free=unknown_is_free)
    path = shortest_path(
        grid, grid.centre_of(start), grid.centre_of(goal), unknown_is_free=unknown_is_free
    )
    ok = grid.traversable(unknown_is_free=unknown_is_free)
    origin = snap(grid, graph, grid.centre_of(start))  # the start cell, or the nearest free one
    reachable = origin is not None and goal in graph and nx.has_path(graph, origin, goal)
    assert (path is not None) == reachable
    if path is None:
        return
    steps = [grid.cell_of(xy) for xy in path]
    assert steps[0] == origin and steps[-1] == goal
    assert all(ok[cell] for cell in steps)
    for (r0, c0), (r1, c1) in itertools.pairwise(steps):
        assert max(abs(r1 - r0), abs(c1 - c0)) == 1
        if r0 != r1 and c0 != c1:
            assert ok[r0, c1] and ok[r1, c0]
    length = sum(math.dist(a, b) for a, b in itertools.pairwise(path))
    assert length == pytest.approx(nx.dijkstra_path_length(graph, origin, goal))


@given(
    first=st.tuples(st.integers(0, 19), st.integers(0, 19)),
    extent=st.tuples(st.integers(1, 10), st.integers(1, 10)),
    resolution=st.sampled_from([0.05, 0.1, 0.3]),
)
def test_a_region_counts_the_cells_whose_centres_lie_on_its_edges(
    first: tuple[int, int], extent: tuple[int, int], resolution: float
) -> None:
    grid = OccupancyGrid.filled((10.0, 10.0), resolution, origin=(-0.7, 0.3))
    (col, row), (wide, deep) = first, extent
    x0, y0 = grid.centre_of((row, col))
    x1, y1 = grid.centre_of((row + deep, col + wide))
    region = Region(centre=((x0 + x1) / 2, (y0 + y1) / 2), size=(x1 - x0, y1 - y0))
    assert int(grid.cells_in(region).sum()) == (wide + 1) * (deep + 1)
