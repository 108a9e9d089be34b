"""Occupancy mapping: depth scans integrated into a voxel map, projected to the 2D grid.

The map is a voxel grid over the floor, ``resolution`` metres on a side, covering the robot's
height band (points below ``band.floor`` are the floor, points above ``band.top`` cannot stop
the robot). A scan marks the voxels its obstacle points fall in as occupied, and the floor
cells its rays crossed inside the band as seen free. Occupied is sticky (the paper's
obstacles are static) and wins over free; cells neither seen nor known stay unknown.
Projected to 2D, a cell is occupied when any voxel above it is, or when a known footprint
covers it (the robot's prior map).

Every function here is pure: integrating a scan returns a new map.
"""

from __future__ import annotations

import math
from collections.abc import Collection
from dataclasses import dataclass, replace

import numpy as np
import numpy.typing as npt
import open3d as o3d

from core.simulation.camera import DepthScan
from core.simulation.grid import FREE, OCCUPIED, UNKNOWN, XY, OccupancyGrid

BoolArray = npt.NDArray[np.bool_]


@dataclass(frozen=True)
class HeightBand:
    """The heights that matter to the robot: above ``floor`` and below ``top`` (metres)."""

    floor: float = 0.1
    top: float = 1.3

    def __post_init__(self) -> None:
        if not 0.0 <= self.floor < self.top:
            raise ValueError("the height band needs 0 <= floor < top")


@dataclass(frozen=True, eq=False)
class VoxelMap:
    """What the robot knows of the floor: occupied voxels, seen-free cells, known footprints.

    ``occupied`` is ``(rows, cols, layers)``; ``free`` and ``known`` are ``(rows, cols)``,
    indexed like :class:`~core.simulation.grid.OccupancyGrid` cells.
    """

    occupied: BoolArray
    free: BoolArray
    known: BoolArray
    resolution: float
    origin: XY
    band: HeightBand

    @classmethod
    def empty(
        cls,
        frame: OccupancyGrid,
        band: HeightBand = HeightBand(),
        prior: OccupancyGrid | None = None,
    ) -> VoxelMap:
        """An all-unknown map with ``frame``'s cells; ``prior``'s occupied cells are known."""
        layers = max(1, math.ceil((band.top - band.floor) / frame.resolution - 1e-9))
        known = np.zeros(frame.shape, dtype=bool)
        if prior is not None:
            if prior.shape != frame.shape:
                raise ValueError("the prior map must have the frame's shape")
            known = np.asarray(prior.cells == OCCUPIED)
        return cls(
            occupied=np.zeros((*frame.shape, layers), dtype=bool),
            free=np.zeros(frame.shape, dtype=bool),
            known=known,
            resolution=frame.resolution,
            origin=frame.origin,
            band=band,
        )

    @property
    def shape(self) -> tuple[int, int]:
        """``(rows, cols)`` of the 2D projection."""
        return (int(self.free.shape[0]), int(self.free.shape[1]))

    def grid(self) -> OccupancyGrid:
        """The 2D occupancy grid: occupied over free over unknown."""
        cells = np.full(self.shape, UNKNOWN, dtype=np.int8)
        cells[self.free] = FREE
        cells[self.known | self.occupied.any(axis=2)] = OCCUPIED
        return OccupancyGrid(cells, self.resolution, self.origin)


def integrate(vmap: VoxelMap, scan: DepthScan, *, ignore: Collection[int] = ()) -> VoxelMap:
    """``vmap`` with ``scan`` integrated; rays that hit a body in ``ignore`` mark no voxel.

    Bodies to ignore are the robot itself and the objects whose places the robot already
    knows: they must not become obstacles, and nothing behind them is seen.
    """
    band = vmap.band
    z = scan.points[:, 2]
    ignored = scan.hit & np.isin(scan.body, np.fromiter(ignore, dtype=np.int32))
    obstacle = scan.hit & ~ignored & (z >= band.floor) & (z <= band.top)
    floor_hit = scan.hit & ~ignored & (z < band.floor)

    occupied = vmap.occupied.copy()
    rows, cols, layers = _voxels(vmap, scan.points[obstacle])
    occupied[rows, cols, layers] = True

    free = vmap.free.copy()
    _trace_free(free, vmap, scan.origin, _band_ends(scan, band))
    rows, cols = _cells(vmap, scan.points[floor_hit, :2])
    inside = _in_bounds(vmap, rows, cols)
    free[rows[inside], cols[inside]] = True
    return replace(vmap, occupied=occupied, free=free)


def _voxels(
    vmap: VoxelMap, points: npt.NDArray[np.float64]
) -> tuple[npt.NDArray[np.int64], npt.NDArray[np.int64], npt.NDArray[np.int64]]:
    """Indices ``(rows, cols, layers)`` of the map voxels the points fall in, by open3d.

    open3d's voxel down-sampling returns one centroid per occupied voxel of a grid whose
    corner is half a voxel below the cloud's lowest point. One anchor point half a voxel
    below the map's corner puts that grid exactly on the map's voxels (shifted by one),
    so each centroid lies in its own map voxel; the anchor's voxel is dropped as off-map.
    """
    none = np.zeros(0, dtype=np.int64)
    corner = np.array([vmap.origin[0], vmap.origin[1], vmap.band.floor])
    shape = np.array(vmap.occupied.shape)[[1, 0, 2]]
    # The band's top belongs to the top layer, which may end a rounding error below it.
    top = corner[2] + (shape[2] - 1e-6) * vmap.resolution
    points = np.column_stack([points[:, :2], np.minimum(points[:, 2], top)])
    index = np.floor((points - corner) / vmap.resolution).astype(np.int64)
    points = points[np.all((index >= 0) & (index < shape), axis=1)]
    if len(points) == 0:
        return none, none, none
    anchored = np.vstack([corner - vmap.resolution / 2, points])
    cloud = o3d.geometry.PointCloud(o3d.utility.Vector3dVector(anchored))
    centroids = np.asarray(cloud.voxel_down_sample(vmap.resolution).points)
    index = np.floor((centroids - corner) / vmap.resolution).astype(np.int64)
    index = index[np.all((index >= 0) & (index < shape), axis=1)]
    return index[:, 1], index[:, 0], index[:, 2]


def clear_disc(vmap: VoxelMap, centre: XY, radius: float) -> VoxelMap:
    """``vmap`` with the cells within ``radius`` of ``centre`` seen free (the robot's own
    footprint: it stands there, so nothing else does)."""
    rows, cols = np.indices(vmap.shape)
    xs = vmap.origin[0] + (cols + 0.5) * vmap.resolution
    ys = vmap.origin[1] + (rows + 0.5) * vmap.resolution
    disc = np.hypot(xs - centre[0], ys - centre[1]) <= radius
    return replace(vmap, free=vmap.free | disc)


def _band_ends(scan: DepthScan, band: HeightBand) -> npt.NDArray[np.float64]:
    """Per ray, the floor point where it stops telling anything: its end, or where it
    climbs out of the band (a ray above the robot's height passes over obstacles)."""
    offset = scan.points - scan.origin
    rising = offset[:, 2] > 1e-9
    fraction = np.ones(len(offset))
    fraction[rising] = np.minimum(1.0, (band.top - scan.origin[2]) / offset[rising, 2])
    return np.asarray(scan.origin[:2] + offset[:, :2] * np.clip(fraction, 0.0, 1.0)[:, None])


def _trace_free(
    free: BoolArray, vmap: VoxelMap, origin: npt.NDArray[np.float64], ends: npt.NDArray[np.float64]
) -> None:
    """Mark free, in place, the cells the rays from ``origin`` cross on their way to ``ends``.

    Seen from above, rays in the same narrow bearing (half a cell wide at the longest
    ray's end) cover the same cells, the longest one all of them; so one ray per bearing,
    as long as the longest there, is traced, sampled at half-cell steps, all at once.
    """
    start = (origin[:2] - np.asarray(vmap.origin)) / vmap.resolution
    targets = (ends - np.asarray(vmap.origin)) / vmap.resolution - start
    lengths = np.hypot(targets[:, 0], targets[:, 1])
    longest = float(lengths.max(initial=0.0))
    if longest == 0.0:
        return
    width = 0.5 / longest
    bins = math.ceil(2 * math.pi / width) + 1
    bearing = np.floor((np.arctan2(targets[:, 1], targets[:, 0]) + math.pi) / width)
    reach = np.zeros(bins)
    np.maximum.at(reach, bearing.astype(np.int64), lengths)
    used = np.nonzero(reach)[0]
    angle = (used + 0.5) * width - math.pi
    rays = reach[used, None] * np.stack([np.cos(angle), np.sin(angle)], axis=1)
    steps = max(1, math.ceil(2.0 * longest))
    fractions = np.arange(steps + 1) / steps
    samples = start + fractions[None, :, None] * rays[:, None, :]
    rows = np.floor(samples[..., 1]).astype(np.int64).ravel()
    cols = np.floor(samples[..., 0]).astype(np.int64).ravel()
    inside = _in_bounds(vmap, rows, cols)
    free[rows[inside], cols[inside]] = True


def _cells(
    vmap: VoxelMap, xy: npt.NDArray[np.float64]
) -> tuple[npt.NDArray[np.int64], npt.NDArray[np.int64]]:
    rows = np.floor((xy[:, 1] - vmap.origin[1]) / vmap.resolution).astype(np.int64)
    cols = np.floor((xy[:, 0] - vmap.origin[0]) / vmap.resolution).astype(np.int64)
    return rows, cols


def _in_bounds(
    vmap: VoxelMap, rows: npt.NDArray[np.int64], cols: npt.NDArray[np.int64]
) -> BoolArray:
    return np.asarray((rows >= 0) & (rows < vmap.shape[0]) & (cols >= 0) & (cols < vmap.shape[1]))
