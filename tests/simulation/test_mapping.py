"""Occupancy mapping from scans: what becomes occupied, free or stays unknown, and why."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

from core.simulation.camera import NO_BODY, DepthScan
from core.simulation.grid import FREE, OCCUPIED, UNKNOWN, OccupancyGrid
from core.simulation.mapping import HeightBand, VoxelMap, clear_disc, integrate

FRAME = OccupancyGrid.filled((4.0, 3.0), 0.1)
EYE = np.array([0.55, 1.55, 0.6])
WALL = 7
CONE = 9


def _scan(points: list[list[float]], bodies: list[int]) -> DepthScan:
    array = np.array(points, dtype=np.float64).reshape(-1, 3)
    body = np.array(bodies, dtype=np.int32)
    return DepthScan(EYE, array, body != NO_BODY, body)


def _cell(grid: OccupancyGrid, x: float, y: float) -> int:
    return int(grid.cells[grid.cell_of((x, y))])


def test_a_fresh_map_is_unknown_except_for_known_footprints() -> None:
    prior = np.full(FRAME.shape, FREE, dtype=np.int8)
    prior[0, :] = OCCUPIED
    grid = VoxelMap.empty(FRAME, prior=OccupancyGrid(prior, 0.1)).grid()
    assert (grid.cells[0] == OCCUPIED).all()
    assert (grid.cells[1:] == UNKNOWN).all()


def test_a_hit_in_the_band_is_occupied_and_the_ray_before_it_is_free() -> None:
    grid = integrate(VoxelMap.empty(FRAME), _scan([[3.05, 1.55, 0.5]], [WALL])).grid()
    assert _cell(grid, 3.05, 1.55) == OCCUPIED
    assert all(_cell(grid, x, 1.55) == FREE for x in np.arange(0.55, 2.95, 0.1))
    assert _cell(grid, 3.55, 1.55) == UNKNOWN
    assert _cell(grid, 1.55, 2.55) == UNKNOWN


def test_floor_hits_are_free_and_never_occupied() -> None:
    grid = integrate(VoxelMap.empty(FRAME), _scan([[2.05, 1.55, 0.02]], [1])).grid()
    assert _cell(grid, 2.05, 1.55) == FREE
    assert not (grid.cells == OCCUPIED).any()


def test_ignored_bodies_leave_no_obstacle() -> None:
    vmap = integrate(VoxelMap.empty(FRAME), _scan([[2.05, 1.55, 0.3]], [CONE]), ignore={CONE})
    assert not (vmap.grid().cells == OCCUPIED).any()


def test_hits_above_the_band_do_not_block_and_rays_leaving_the_band_stop_seeing() -> None:
    band = HeightBand(floor=0.1, top=1.0)
    # Rising from 0.6 m to 1.4 m over 2 m: it leaves the band (1.0 m) half way.
    scan = _scan([[2.55, 1.55, 1.4]], [WALL])
    grid = integrate(VoxelMap.empty(FRAME, band), scan).grid()
    assert not (grid.cells == OCCUPIED).any()
    assert _cell(grid, 1.05, 1.55) == FREE
    assert _cell(grid, 2.05, 1.55) == UNKNOWN


def test_rays_that_hit_nothing_see_free_space_up_to_their_end() -> None:
    grid = integrate(VoxelMap.empty(FRAME), _scan([[2.55, 1.55, 0.6]], [NO_BODY])).grid()
    assert _cell(grid, 2.35, 1.55) == FREE
    assert not (grid.cells == OCCUPIED).any()


def test_occupied_is_sticky_against_later_free_rays() -> None:
    vmap = integrate(VoxelMap.empty(FRAME), _scan([[2.05, 1.55, 0.5]], [WALL]))
    vmap = integrate(vmap, _scan([[3.55, 1.55, 0.02]], [1]))
    assert _cell(vmap.grid(), 2.05, 1.55) == OCCUPIED
    assert _cell(vmap.grid(), 3.05, 1.55) == FREE


def test_a_hit_at_the_very_top_of_the_band_still_blocks() -> None:
    band = HeightBand(floor=0.1, top=1.3)
    grid = integrate(VoxelMap.empty(FRAME, band), _scan([[2.05, 1.55, 1.3]], [WALL])).grid()
    assert _cell(grid, 2.05, 1.55) == OCCUPIED


def test_points_off_the_grid_are_dropped() -> None:
    vmap = integrate(VoxelMap.empty(FRAME), _scan([[9.0, 9.0, 0.5], [-3, 1.5, 0.5]], [WALL] * 2))
    assert not (vmap.grid().cells == OCCUPIED).any()


def test_clear_disc_frees_the_robot_footprint() -> None:
    grid = clear_disc(VoxelMap.empty(FRAME), (2.0, 1.5), 0.3).grid()
    assert _cell(grid, 2.0, 1.5) == FREE
    assert _cell(grid, 2.25, 1.5) == FREE
    assert _cell(grid, 2.45, 1.5) == UNKNOWN


def test_bad_height_bands_are_rejected() -> None:
    with pytest.raises(ValueError, match="floor < top"):
        HeightBand(floor=1.0, top=0.5)


points = arrays(
    np.float64,
    st.tuples(st.integers(1, 60), st.just(3)),
    elements=st.floats(-0.5, 4.5, allow_nan=False),
)


def _off_faces(points: np.ndarray, band: HeightBand) -> np.ndarray:
    shifted = points - [0.0, 0.0, band.floor]
    fraction = np.abs(shifted / 0.1 - np.round(shifted / 0.1))
    return points[np.all(fraction > 1e-5, axis=1)]


@settings(max_examples=40, deadline=None)
@given(first=points, second=points)
def test_knowledge_only_grows_and_occupied_voxels_are_where_the_points_are(
    first: np.ndarray, second: np.ndarray
) -> None:
    band = HeightBand(floor=0.1, top=1.3)
    # A point within a micrometre of a voxel face may land on either side of it (open3d
    # averages points per voxel); such points say nothing about the mapping, so drop them.
    first, second = _off_faces(first, band), _off_faces(second, band)
    before = integrate(VoxelMap.empty(FRAME, band), _scan(first.tolist(), [WALL] * len(first)))
    after = integrate(before, _scan(second.tolist(), [WALL] * len(second)))
    old, new = before.grid().cells, after.grid().cells
    assert (new[old == OCCUPIED] == OCCUPIED).all()
    assert (new[old != UNKNOWN] != UNKNOWN).all()
    both = np.concatenate([first, second])
    in_band = both[(both[:, 2] >= band.floor) & (both[:, 2] <= band.top)]
    expected = np.zeros(FRAME.shape, dtype=bool)
    for x, y, _ in in_band:
        row, col = FRAME.cell_of((x, y))
        if FRAME.in_bounds((row, col)):
            expected[row, col] = True
    np.testing.assert_array_equal(new == OCCUPIED, expected)
