"""The occupancy map as text cells: what the robot has mapped, places, objects, path, robot.

:func:`map_rows` is a pure function from a :class:`WorldPicture` to rows of styled text that
fit a width and height; a terminal cell is about twice as tall as wide, so one row covers
twice the distance of one column. A block of map cells shows as an obstacle when any of
them is occupied, as free when any is free, and as unknown otherwise.
"""

from __future__ import annotations

import math

import numpy as np
from rich.console import Group, RenderableType
from rich.text import Text
from textual.reactive import reactive
from textual.widget import Widget

from core.scenario.model import Scenario
from core.simulation.grid import FREE, OCCUPIED, XY
from core.simulation.snapshot import WorldPicture

_CELL = {OCCUPIED: ("█", "grey70"), FREE: (" ", ""), -1: ("·", "grey35")}
_HEADINGS = "→↗↑↖←↙↓↘"
LEGEND = Text.assemble(
    ("↑", "bold red"),
    " robot, heading  ",
    ("*", "bold yellow"),
    " object  ",
    ("█", "grey70"),
    " obstacle  ",
    ("·", "grey35"),
    " unknown  ",
    ("•", "green"),
    " path",
)


def legend(scenario: Scenario) -> Text:
    """The map's symbols, and every place letter with the place it stands for."""
    text = LEGEND.copy()
    for location in scenario.locations:
        text.append("  ")
        text.append(place_label(location.id), "bold cyan")
        text.append(f" {location.name}")
    return text


def place_label(place_id: str) -> str:
    """One letter for a place: ``location_A`` is A, ``by_fridge`` F, ``table`` T."""
    return place_id.rsplit("_", maxsplit=1)[-1][0].upper()


def robot_glyph(yaw: float) -> str:
    """An arrow for the robot's heading (yaw in radians, 0 along +x)."""
    return _HEADINGS[round(yaw / (math.pi / 4)) % 8]


def map_rows(picture: WorldPicture, width: int, height: int) -> list[Text]:
    """The map drawn in at most ``width`` x ``height`` cells, north up."""
    grid = picture.grid
    rows, cols = grid.shape
    extent_x, extent_y = cols * grid.resolution, rows * grid.resolution
    per_col = max(extent_x / max(1, width), extent_y / max(1, 2 * height), 1e-9)
    out_w = max(1, min(width, math.ceil(extent_x / per_col)))
    out_h = max(1, min(height, math.ceil(extent_y / (2 * per_col))))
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

    def put(xy: XY, glyph: str, style: str) -> None:
        j = math.floor((xy[0] - grid.origin[0]) / per_col)
        i = math.floor((extent_y - (xy[1] - grid.origin[1])) / (2 * per_col))
        if 0 <= i < out_h and 0 <= j < out_w:
            cells[i][j] = (glyph, style)

    for point in picture.path:
        put(point, "•", "green")
    for location in picture.scenario.locations:
        put(location.centre, place_label(location.id), "bold cyan")
    for xy in picture.objects.values():
        put(xy, "*", "bold yellow")
    x, y, yaw = picture.robot
    put((x, y), robot_glyph(yaw), "bold red")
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
        lines = len(key.wrap(self.app.console, max(1, self.size.width)))
        rows = map_rows(self.picture, self.size.width, max(1, self.size.height - lines))
        return Group(*rows, key)
