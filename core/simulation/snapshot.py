"""A top-down picture of a world: the map so far, places, objects, obstacles, robot, path.

:class:`WorldPicture` is what is drawn, gathered by the physical world; :func:`draw_png`
renders it with matplotlib's Agg back end (no display needed) into a PNG file.
Obstacles the robot knew about are outlined solid; unknown ones dashed, red once its camera
has seen them and pale while still undiscovered (they are drawn from the scenario's truth,
for the operator; the robot's map shows only what it saw).
"""

from __future__ import annotations

import io
import math
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from core import atomic_file
from core.errors import Setting, UserError
from core.scenario.model import Region, Scenario
from core.simulation.grid import XY, OccupancyGrid
from core.simulation.scene import shape_of

_UNKNOWN_RGB = "#c9ccd1"
_FREE_RGB = "#ffffff"
_OCCUPIED_RGB = "#3b3f45"
_LOCATION_RGB = "#2f7ed8"
_PATH_RGB = "#1a9850"
_FOUND_RGB = "#d7301f"
_HIDDEN_RGB = "#f4a582"


@dataclass(frozen=True, eq=False)
class WorldPicture:
    """Everything a snapshot shows, in world coordinates (metres)."""

    scenario: Scenario
    grid: OccupancyGrid
    robot: tuple[float, float, float]
    objects: Mapping[str, XY]
    held: str | None
    open_containers: frozenset[str]
    discovered: frozenset[str]
    path: tuple[XY, ...]
    scans: int


def check_snapshot_path(out: Path) -> None:
    """Refuse, before any drawing, a snapshot path that cannot be written: a folder, or a
    file in a folder that does not exist or does not let a file be created in it."""
    if not out.parent.is_dir():
        raise UserError(
            f"Cannot write the snapshot {str(out)!r}: the folder {str(out.parent)!r} "
            "does not exist; create it or choose another path."
        )
    if out.is_dir():
        raise UserError(
            f"{out} is a folder; the snapshot is a PNG file to write, such as {out / 'world.png'}.",
            [Setting.SNAPSHOT],
        )
    if not out.exists():
        atomic_file.check_folder(out, "snapshot")


def draw_png(picture: WorldPicture, out: Path, title: str | None = None) -> None:
    """Render ``picture`` into the PNG file ``out`` (see :func:`write_png`), under ``title``
    (by default the scenario's name and how many depth scans made the map)."""
    import matplotlib

    matplotlib.use("Agg")
    from matplotlib import pyplot as plt

    width, depth = picture.scenario.floor.size
    figure, axes = plt.subplots(figsize=(11, 11 * depth / width * 0.85 + 1.2), dpi=110)
    _draw_map(axes, picture.grid)
    _draw_places(axes, picture)
    _draw_obstacles(axes, picture)
    _draw_path(axes, picture.path)
    _draw_objects(axes, picture)
    _draw_robot(axes, picture)
    _draw_legend(axes)
    axes.set_xlim(0, width)
    axes.set_ylim(0, depth)
    axes.set_aspect("equal")
    axes.set_xlabel("x (m)")
    axes.set_ylabel("y (m)")
    axes.set_title(
        title or f"{picture.scenario.name}: robot's map after {picture.scans} depth scans"
    )
    figure.tight_layout()
    png = io.BytesIO()
    figure.savefig(png, format="png")
    plt.close(figure)
    write_png(png.getvalue(), out)


def write_png(data: bytes, out: Path) -> None:
    """Write the PNG ``data`` to ``out``: a new or regular file atomically, anything else (a
    device such as ``/dev/stdout``, a named pipe) by writing to it; a failed write is a
    UserError naming ``out`` (matplotlib's own writer loses the error of ``/dev/full``)."""
    if not out.exists() or out.is_file():
        atomic_file.write_bytes(out, data)
        return
    try:
        with out.open("wb") as stream:
            stream.write(data)
    except OSError as error:
        raise atomic_file.write_error(out, error, "snapshot") from None


def _box(axes: Any, region: Region, **style: Any) -> None:
    from matplotlib.patches import Rectangle

    x_min, y_min, x_max, y_max = region.bounds
    axes.add_patch(Rectangle((x_min, y_min), x_max - x_min, y_max - y_min, **style))


def _draw_map(axes: Any, grid: OccupancyGrid) -> None:
    from matplotlib.colors import ListedColormap

    rows, cols = grid.shape
    extent = (
        grid.origin[0],
        grid.origin[0] + cols * grid.resolution,
        grid.origin[1],
        grid.origin[1] + rows * grid.resolution,
    )
    axes.imshow(
        grid.cells + 1,
        origin="lower",
        extent=extent,
        cmap=ListedColormap([_UNKNOWN_RGB, _FREE_RGB, _OCCUPIED_RGB]),
        vmin=0,
        vmax=2,
        interpolation="nearest",
        zorder=0,
    )


def _draw_places(axes: Any, picture: WorldPicture) -> None:
    scenario = picture.scenario
    for location in scenario.locations:
        _box(axes, location, facecolor=_LOCATION_RGB, alpha=0.18, edgecolor=_LOCATION_RGB, lw=1.5)
        x_min, _, _, y_max = location.bounds
        axes.text(
            x_min + 0.05 * min(location.size),
            y_max,
            location.name,
            color=_LOCATION_RGB,
            fontsize=9,
            fontweight="bold",
            va="bottom",
            zorder=6,
        )
    for solid in (*scenario.walls, *scenario.furniture):
        _box(axes, solid, fill=False, edgecolor="#6b4c2a", lw=1.2, zorder=3)
    for container in scenario.containers:
        status = "open" if container.id in picture.open_containers else "closed"
        _box(axes, container, fill=False, edgecolor="#555", lw=1.5, hatch="..", zorder=3)
        # At the bottom edge: the objects inside sit at the centre.
        _, y_min, _, _ = container.bounds
        axes.text(
            container.centre[0],
            y_min + 0.04 * container.size[1],
            f"{container.name}\n({status})",
            ha="center",
            va="bottom",
            fontsize=8,
            zorder=6,
            bbox={"boxstyle": "round,pad=0.2", "fc": "white", "alpha": 0.8, "lw": 0},
        )


def _draw_obstacles(axes: Any, picture: WorldPicture) -> None:
    for obstacle in picture.scenario.obstacles:
        if obstacle.known:
            style: dict[str, Any] = {"edgecolor": "#333", "ls": "-", "lw": 1.8}
            tag, ink = "known", "white"
        elif obstacle.id in picture.discovered:
            style = {"edgecolor": _FOUND_RGB, "ls": "--", "lw": 2.0}
            tag, ink = "found", _FOUND_RGB
        else:
            style = {"edgecolor": _HIDDEN_RGB, "ls": ":", "lw": 1.8}
            tag, ink = "unknown", "#d6604d"
        _box(axes, obstacle, fill=False, zorder=4, **style)
        axes.text(
            *obstacle.centre,
            f"{obstacle.label}\n({tag})",
            ha="center",
            va="center",
            fontsize=7,
            color=ink,
            zorder=6,
        )


def _draw_path(axes: Any, path: tuple[XY, ...]) -> None:
    if len(path) < 2:
        return
    xs, ys = zip(*path, strict=True)
    axes.plot(xs, ys, color=_PATH_RGB, lw=2.2, zorder=5)
    axes.plot(xs[-1], ys[-1], marker="*", ms=14, color=_PATH_RGB, zorder=5)


def _draw_objects(axes: Any, picture: WorldPicture) -> None:
    names = {obj.id: obj for obj in picture.scenario.objects}
    resting = sorted(
        ((oid, xy) for oid, xy in picture.objects.items() if oid != picture.held),
        key=lambda item: item[1],
    )
    for index, (oid, (x, y)) in enumerate(resting):
        # Neighbours' labels alternate below and above, so that they do not overlap.
        crowd = sum(math.dist((x, y), xy) < 1.5 for _, xy in resting[:index])
        rgba = shape_of(names[oid]).rgba
        axes.plot(x, y, marker="o", ms=8, mfc=rgba[:3], mec="black", mew=0.8, zorder=7)
        # Above the robot, which may stand on the object's place.
        axes.annotate(
            names[oid].name,
            (x, y),
            xytext=(4, -11 if crowd % 2 == 0 else 5),
            textcoords="offset points",
            fontsize=7,
            zorder=10,
        )


def _draw_robot(axes: Any, picture: WorldPicture) -> None:
    from matplotlib.patches import Circle

    x, y, yaw = picture.robot
    radius = picture.scenario.robot.radius
    axes.add_patch(Circle((x, y), radius, facecolor="#264b96", edgecolor="white", zorder=8))
    axes.arrow(
        x,
        y,
        radius * 1.4 * math.cos(yaw),
        radius * 1.4 * math.sin(yaw),
        width=radius * 0.15,
        color="#f0c808",
        zorder=9,
        length_includes_head=True,
    )
    if picture.held is not None:
        axes.annotate(
            f"holding {picture.scenario.object(picture.held).name}",
            (x, y),
            xytext=(8, 8),
            textcoords="offset points",
            fontsize=8,
            fontweight="bold",
            color="#264b96",
            zorder=9,
        )


def _draw_legend(axes: Any) -> None:
    from matplotlib.lines import Line2D
    from matplotlib.patches import Patch

    legend = [
        Patch(facecolor=_UNKNOWN_RGB, edgecolor="#999", label="map: unknown"),
        Patch(facecolor=_FREE_RGB, edgecolor="#999", label="map: free"),
        Patch(facecolor=_OCCUPIED_RGB, label="map: occupied"),
        Patch(facecolor=_LOCATION_RGB, alpha=0.3, label="location"),
        Line2D([], [], color="#333", lw=1.8, label="obstacle, known"),
        Line2D([], [], color=_FOUND_RGB, ls="--", lw=2, label="obstacle, found by camera"),
        Line2D([], [], color=_HIDDEN_RGB, ls=":", lw=1.8, label="obstacle, not yet seen"),
        Line2D([], [], color=_PATH_RGB, lw=2.2, label="last path"),
        Line2D([], [], marker="o", color="#264b96", ls="", ms=10, label="robot"),
    ]
    axes.legend(
        handles=legend,
        loc="upper center",
        bbox_to_anchor=(0.5, -0.06),
        ncol=5,
        fontsize=8,
        frameon=False,
    )
