"""The occupancy map as text cells: what the robot has mapped, places, objects, path, robot.

:func:`map_rows` is a pure function from a :class:`WorldPicture` to rows of styled text that
fit a width and height; a terminal cell is about twice as tall as wide, so one row covers
twice the distance of one column. A block of map cells shows as an obstacle when any of
them is occupied, as free when any is free, and as unknown otherwise.
"""

from __future__ import annotations

import math
from collections import Counter
from collections.abc import Sequence

import numpy as np
from rich.console import Group, RenderableType
from rich.text import Text
from textual.reactive import reactive
from textual.widget import Widget

from core.scenario.model import Scenario
from core.simulation.grid import FREE, OCCUPIED, XY, OccupancyGrid
from core.simulation.snapshot import WorldPicture
from heracles_tui.flow import Flow, Item

Cell = tuple[str, str]
"""A map cell on screen: its character and style."""
_CELL: dict[int, Cell] = {OCCUPIED: ("█", "grey70"), FREE: (" ", ""), -1: ("·", "grey35")}
_HEADINGS = "→↗↑↖←↙↓↘"
SYMBOLS: tuple[tuple[str, str, str], ...] = (
    ("↑", "bold red", "robot, heading"),
    ("*", "bold yellow", "object"),
    ("█", "grey70", "obstacle"),
    ("·", "grey35", "unknown"),
    ("•", "green", "path"),
)
PLACE_STYLE = "bold cyan"
_NEAR = sorted(
    ((di, dj) for di in range(-2, 3) for dj in range(-3, 4)),
    key=lambda d: (abs(d[0]) * 2 + abs(d[1]), abs(d[0]), -d[1]),
)
"""Cells around a mark, nearest first (a row counts twice a column, as on the screen): where
a place's label or an object goes when its own cell is taken."""


def legend(scenario: Scenario) -> Flow:
    """The map's symbols, and every place's label with the place it stands for; it wraps
    between entries, never inside one."""
    items: list[Item] = [
        (Text.assemble((glyph, style), f" {what}"),) for glyph, style, what in SYMBOLS
    ]
    labels = place_labels(scenario)
    for location in scenario.locations:
        entry = Text.assemble((labels[location.id], PLACE_STYLE), f" {location.name}")
        items.append((entry,))
    return Flow(items, gap=2)


def place_labels(scenario: Scenario) -> dict[str, str]:
    """The labels of the scenario's places (:func:`unique_labels`), by place id."""
    return unique_labels([location.id for location in scenario.locations])


def unique_labels(place_ids: Sequence[str]) -> dict[str, str]:
    """A label for each place, none twice: one letter (``location_A`` is A, ``by_fridge``
    F, ``table`` T) where no other place starts with it; else two letters (``depot`` beside
    ``location_D`` is De); else the letter and a digit (D1, D2)."""
    parts = {place: place.rsplit("_", maxsplit=1)[-1] or place for place in place_ids}
    first = {place: part[0].upper() for place, part in parts.items()}
    shared = Counter(first.values())
    labels = {
        place: first[place] if shared[first[place]] == 1 or len(part) == 1 else part[:2].title()
        for place, part in parts.items()
    }
    repeated = Counter(labels.values())
    counted: Counter[str] = Counter()
    for place, label in list(labels.items()):
        if repeated[label] > 1:
            counted[label[0]] += 1
            labels[place] = f"{label[0]}{counted[label[0]]}"
    taken: set[str] = set()
    for place, label in labels.items():
        unique, n = label, 1
        while unique in taken:
            n += 1
            unique = f"{label}{n}"
        labels[place] = unique
        taken.add(unique)
    return labels


def place_label(place_id: str) -> str:
    """One letter for a place on its own: ``location_A`` is A, ``by_fridge`` F, ``table``
    T (:func:`place_labels` makes a scenario's unique)."""
    return place_id.rsplit("_", maxsplit=1)[-1][0].upper()


def _blocks(grid: OccupancyGrid, per_col: float, out_w: int, out_h: int) -> list[list[Cell]]:
    """The grid in ``out_w`` x ``out_h`` cells of ``per_col`` metres by twice that: an
    obstacle where any map cell is occupied, free where any is free, else unknown."""
    rows, cols = grid.shape
    extent_y = rows * grid.resolution
    cells = [[_CELL[-1] for _ in range(out_w)] for _ in range(out_h)]
    for i in range(out_h):
        top = extent_y - i * 2 * per_col
        r0 = max(0, math.floor((top - 2 * per_col) / grid.resolution))
        r1 = min(rows, max(r0 + 1, math.ceil(top / grid.resolution)))
        for j in range(out_w):
            c0 = min(cols - 1, math.floor(j * per_col / grid.resolution))
            c1 = min(cols, max(c0 + 1, math.ceil((j + 1) * per_col / grid.resolution)))
            block = grid.cells[r0:r1, c0:c1]
            if np.any(block == OCCUPIED):
                cells[i][j] = _CELL[OCCUPIED]
            elif np.any(block == FREE):
                cells[i][j] = _CELL[FREE]
    return cells


def robot_glyph(yaw: float) -> str:
    """An arrow for the robot's heading (yaw in radians, 0 along +x)."""
    return _HEADINGS[round(yaw / (math.pi / 4)) % 8]


def map_rows(picture: WorldPicture, width: int, height: int) -> list[Text]:
    """The map drawn in at most ``width`` x ``height`` cells, north up.

    Every place's label is drawn whole: beside its centre when the robot or another label
    is there, and an object under a label is drawn beside it.
    """
    grid = picture.grid
    rows, cols = grid.shape
    extent_x, extent_y = cols * grid.resolution, rows * grid.resolution
    per_col = max(extent_x / max(1, width), extent_y / max(1, 2 * height), 1e-9)
    out_w = max(1, min(width, math.ceil(extent_x / per_col)))
    out_h = max(1, min(height, math.ceil(extent_y / (2 * per_col))))
    cells = _blocks(grid, per_col, out_w, out_h)

    def cell(xy: XY) -> tuple[int, int]:
        j = math.floor((xy[0] - grid.origin[0]) / per_col)
        i = math.floor((extent_y - (xy[1] - grid.origin[1])) / (2 * per_col))
        return min(max(i, 0), out_h - 1), min(max(j, 0), out_w - 1)

    def inside(xy: XY) -> bool:
        j = math.floor((xy[0] - grid.origin[0]) / per_col)
        i = math.floor((extent_y - (xy[1] - grid.origin[1])) / (2 * per_col))
        return 0 <= i < out_h and 0 <= j < out_w

    taken: set[tuple[int, int]] = set()
    lettered: set[tuple[int, int]] = set()

    def free_near(at: tuple[int, int], length: int = 0) -> tuple[int, int] | None:
        """The nearest cell from which a label of ``length`` letters (0: an object) fits
        on no other mark and touches no other label."""
        for di, dj in _NEAR:
            i, j = at[0] + di, at[1] + dj
            span = {(i, j + n) for n in range(max(1, length))}
            margin = {(i, j - 1), (i, j + length)} if length else set()
            fits = 0 <= i < out_h and j >= 0 and j + max(1, length) <= out_w
            if fits and not span & taken and not margin & lettered:
                return i, j
        return None

    for point in picture.path:
        if inside(point):
            i, j = cell(point)
            cells[i][j] = ("•", "green")
    x, y, yaw = picture.robot
    robot = cell((x, y)) if inside((x, y)) else None
    if robot is not None:
        taken.add(robot)
    labels = place_labels(picture.scenario)
    for location in picture.scenario.locations:
        label = labels[location.id]
        at = free_near(cell(location.centre), len(label)) if inside(location.centre) else None
        if at is not None:
            for n, char in enumerate(label):
                cells[at[0]][at[1] + n] = (char, PLACE_STYLE)
                taken.add((at[0], at[1] + n))
                lettered.add((at[0], at[1] + n))
    for xy in picture.objects.values():
        spot = free_near(cell(xy)) if inside(xy) else None
        if spot is not None:
            cells[spot[0]][spot[1]] = ("*", "bold yellow")
    if robot is not None:
        cells[robot[0]][robot[1]] = (robot_glyph(yaw), "bold red")
    return [Text.assemble(*row) for row in cells]


class OccupancyPanel(Widget):
    """The robot's map as it grows; hidden while there is neither a map nor a note about it
    (the symbolic world draws none)."""

    picture: reactive[WorldPicture | None] = reactive(None)
    """The latest picture of the world."""
    note: reactive[str] = reactive("")
    """Why there is no map yet, or none at all (a replay rebuilding it, or unable to)."""

    def on_mount(self) -> None:
        self._update_display()

    def watch_picture(self) -> None:
        self._update_display()

    def watch_note(self) -> None:
        self._update_display()

    def _update_display(self) -> None:
        self.set_class(self.picture is None and not self.note, "-empty")
        self.set_class(self.picture is None, "note-only")

    def render(self) -> RenderableType:
        if self.picture is None:
            return Text(self.note, style="dim")
        key = legend(self.picture.scenario)
        lines = len(key.lines(max(1, self.size.width)))
        rows = map_rows(self.picture, self.size.width, max(1, self.size.height - lines))
        return Group(*rows, key)
