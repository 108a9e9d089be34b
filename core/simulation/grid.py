"""A 2D occupancy grid of the floor, rasterised footprints, and A* paths over it.

The same grid type serves two maps: the one drawn from a scenario's footprints (the robot's
prior map, or the true map when unknown obstacles are included) and the one the physical
world builds from depth scans. Cells are indexed ``(row, col)``: ``row`` counts along y and
``col`` along x from ``origin``, the world point at the lower left corner of cell ``(0, 0)``,
so ``cells[row, col]`` is the state of the cell.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Final

import networkx as nx
import numpy as np
import numpy.typing as npt

from core.scenario.model import Region, Scenario

UNKNOWN: Final = -1
FREE: Final = 0
OCCUPIED: Final = 1

Cell = tuple[int, int]
XY = tuple[float, float]

_GOAL: Final = "goal"
_SNAP: Final = 0.5


@dataclass(frozen=True, eq=False)
class OccupancyGrid:
    """Cells of ``UNKNOWN``, ``FREE`` or ``OCCUPIED`` (an int8 array, read-only once built)."""

    cells: npt.NDArray[np.int8]
    resolution: float
    origin: XY = (0.0, 0.0)

    def __post_init__(self) -> None:
        if self.cells.ndim != 2 or self.cells.dtype != np.int8:
            raise ValueError("an occupancy grid is a 2D int8 array")
        if not self.resolution > 0:
            raise ValueError("the grid resolution must be positive")
        if not np.isin(self.cells, (UNKNOWN, FREE, OCCUPIED)).all():
            raise ValueError("grid cells must be UNKNOWN, FREE or OCCUPIED")
        self.cells.flags.writeable = False

    @classmethod
    def filled(
        cls, size: XY, resolution: float, value: int = UNKNOWN, origin: XY = (0.0, 0.0)
    ) -> OccupancyGrid:
        """A grid covering ``size`` metres (width along x, depth along y), all ``value``."""
        shape = (math.ceil(size[1] / resolution - 1e-9), math.ceil(size[0] / resolution - 1e-9))
        return cls(np.full(shape, value, dtype=np.int8), resolution, origin)

    @property
    def shape(self) -> tuple[int, int]:
        """``(rows, cols)``."""
        return (int(self.cells.shape[0]), int(self.cells.shape[1]))

    def cell_of(self, xy: XY) -> Cell:
        """The cell containing the world point ``xy`` (it may lie outside the grid)."""
        return (
            math.floor((xy[1] - self.origin[1]) / self.resolution),
            math.floor((xy[0] - self.origin[0]) / self.resolution),
        )

    def centre_of(self, cell: Cell) -> XY:
        """The world point at the centre of ``cell``."""
        return (
            self.origin[0] + (cell[1] + 0.5) * self.resolution,
            self.origin[1] + (cell[0] + 0.5) * self.resolution,
        )

    def in_bounds(self, cell: Cell) -> bool:
        """Whether ``cell`` is on the grid."""
        return 0 <= cell[0] < self.shape[0] and 0 <= cell[1] < self.shape[1]

    def traversable(self, *, unknown_is_free: bool) -> npt.NDArray[np.bool_]:
        """Mask of the cells a path may use."""
        if unknown_is_free:
            return np.asarray(self.cells != OCCUPIED)
        return np.asarray(self.cells == FREE)

    def cells_in(self, region: Region) -> npt.NDArray[np.bool_]:
        """Mask of the cells whose centre lies in ``region`` (its edges included).

        A centre on an edge counts even when float rounding puts it a hair outside.
        """
        slack = 1e-9 * self.resolution
        x_min, y_min, x_max, y_max = region.bounds
        xs, ys = self._centres()
        inside_x = (xs >= x_min - slack) & (xs <= x_max + slack)
        return np.asarray(inside_x & (ys >= y_min - slack) & (ys <= y_max + slack))

    def _centres(self) -> tuple[npt.NDArray[np.float64], npt.NDArray[np.float64]]:
        rows, cols = np.indices(self.shape, dtype=np.float64)
        xs = self.origin[0] + (cols + 0.5) * self.resolution
        ys = self.origin[1] + (rows + 0.5) * self.resolution
        return xs, ys


def rasterize(
    scenario: Scenario,
    *,
    include_unknown_obstacles: bool,
    inflate: float,
    resolution: float = 0.1,
) -> OccupancyGrid:
    """The floor as FREE, with every footprint OCCUPIED, grown by ``inflate`` metres.

    Footprints are walls, furniture, containers and the obstacles (the unknown ones only if
    asked: without them this is the robot's prior map, with them the true map). Pass the
    robot's radius as ``inflate`` so that a path of cell centres keeps the body clear. A
    cell counts as occupied when its centre is within ``inflate`` plus half a cell of a
    footprint, so that thin walls never fall between cell centres.
    """
    grid = OccupancyGrid.filled(scenario.floor.size, resolution, FREE)
    xs, ys = grid._centres()
    cells = grid.cells.copy()
    margin = inflate + resolution / 2
    footprints: list[Region] = [
        *scenario.walls,
        *scenario.furniture,
        *scenario.containers,
        *(o for o in scenario.obstacles if o.known or include_unknown_obstacles),
    ]
    for footprint in footprints:
        x_min, y_min, x_max, y_max = footprint.bounds
        dx = np.maximum(np.maximum(x_min - xs, xs - x_max), 0.0)
        dy = np.maximum(np.maximum(y_min - ys, ys - y_max), 0.0)
        cells[np.hypot(dx, dy) <= margin] = OCCUPIED
    return OccupancyGrid(cells, resolution, grid.origin)


def navigation_graph(grid: OccupancyGrid, *, unknown_is_free: bool) -> nx.Graph:
    """The 8-connected graph of traversable cells, edges weighted by length in metres.

    A diagonal step is only allowed when both cells it cuts past are traversable, so paths
    never squeeze through the corner between two occupied cells.
    """
    ok = grid.traversable(unknown_is_free=unknown_is_free)
    n_rows, n_cols = ok.shape
    graph = nx.Graph()
    rows, cols = np.nonzero(ok)
    graph.add_nodes_from(zip(rows.tolist(), cols.tolist(), strict=True))
    for d_row, d_col in ((0, 1), (1, 0), (1, 1), (1, -1)):
        lo, hi = max(0, -d_col), n_cols - max(0, d_col)
        both = ok[: n_rows - d_row, lo:hi] & ok[d_row:, lo + d_col : hi + d_col]
        if d_row and d_col:
            both &= ok[d_row:, lo:hi] & ok[: n_rows - d_row, lo + d_col : hi + d_col]
        r, c = np.nonzero(both)
        c += lo
        graph.add_edges_from(
            zip(
                zip(r.tolist(), c.tolist(), strict=True),
                zip((r + d_row).tolist(), (c + d_col).tolist(), strict=True),
                strict=True,
            ),
            weight=grid.resolution * math.hypot(d_row, d_col),
        )
    return graph


def shortest_path(
    grid: OccupancyGrid,
    start_xy: XY,
    goal: XY | Region,
    *,
    unknown_is_free: bool,
    graph: nx.Graph | None = None,
) -> list[XY] | None:
    """The shortest 8-connected path of cell centres from ``start_xy`` to ``goal``, or None.

    ``goal`` is a point (reach its cell) or a region (reach any traversable cell inside it).
    A* with the Euclidean distance to the goal as heuristic (admissible, so the path is
    shortest). If the start cell itself is not traversable (the robot stands at the edge of
    an inflated footprint), the nearest traversable cell within half a metre is used.
    ``graph`` may be passed to reuse :func:`navigation_graph` across queries.
    """
    nav = graph if graph is not None else navigation_graph(grid, unknown_is_free=unknown_is_free)
    start = snap(grid, nav, start_xy)
    goal_cells = _goal_cells(grid, goal, nav)
    if start is None or not goal_cells:
        return None
    nav.add_node(_GOAL)
    nav.add_edges_from((cell, _GOAL, {"weight": 0.0}) for cell in goal_cells)
    box = goal.bounds if isinstance(goal, Region) else (*goal, *goal)

    def heuristic(node: object, _target: object) -> float:
        if node == _GOAL:
            return 0.0
        x, y = grid.centre_of(node)  # type: ignore[arg-type]
        dx = max(box[0] - x, 0.0, x - box[2])
        dy = max(box[1] - y, 0.0, y - box[3])
        return math.hypot(dx, dy)

    try:
        cells = nx.astar_path(nav, start, _GOAL, heuristic=heuristic, weight="weight")
    except nx.NetworkXNoPath:
        return None
    finally:
        nav.remove_node(_GOAL)
    return [grid.centre_of(cell) for cell in cells[:-1]]


def _goal_cells(grid: OccupancyGrid, goal: XY | Region, nav: nx.Graph) -> list[Cell]:
    if isinstance(goal, Region):
        rows, cols = np.nonzero(grid.cells_in(goal))
        candidates = list(zip(rows.tolist(), cols.tolist(), strict=True))
    else:
        candidates = [grid.cell_of(goal)]
    return [cell for cell in candidates if cell in nav]


def snap(grid: OccupancyGrid, graph: nx.Graph, xy: XY) -> Cell | None:
    """The cell of ``xy`` if it is in ``graph``, else the nearest one within half a metre."""
    cell = grid.cell_of(xy)
    if cell in graph:
        return cell
    reach = math.ceil(_SNAP / grid.resolution)
    near = [
        (math.hypot(dr, dc), (cell[0] + dr, cell[1] + dc))
        for dr in range(-reach, reach + 1)
        for dc in range(-reach, reach + 1)
        if (cell[0] + dr, cell[1] + dc) in graph and math.hypot(dr, dc) <= reach
    ]
    return min(near)[1] if near else None
