"""Writing a world's picture: the PNG lands whole, and a failed write is a sentence."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from core.errors import UserError
from core.scenario.loader import load
from core.simulation.grid import FREE, OccupancyGrid
from core.simulation.snapshot import WorldPicture, draw_png, write_png

PNG_MAGIC = b"\x89PNG\r\n\x1a\n"


def _picture() -> WorldPicture:
    return WorldPicture(
        scenario=load("kitchen"),
        grid=OccupancyGrid(np.full((60, 80), FREE, dtype=np.int8), 0.1),
        robot=(1.0, 1.0, 0.0),
        objects={},
        held=None,
        open_containers=frozenset(),
        discovered=frozenset(),
        path=(),
        scans=0,
    )


def test_a_full_device_is_reported_not_said_to_be_written() -> None:
    """matplotlib's PNG writer loses the ENOSPC of /dev/full; `world` then said "wrote"."""
    with pytest.raises(UserError) as raised:
        draw_png(_picture(), Path("/dev/full"))
    assert raised.value.message == (
        "/dev/full: cannot write the snapshot (No space left on device); free some space on "
        "that disk, or choose a file on another one."
    )


def test_a_snapshot_replaces_a_file_whole_and_writes_into_a_device(tmp_path: Path) -> None:
    out = tmp_path / "world.png"
    out.write_bytes(b"old")
    draw_png(_picture(), out)
    assert out.read_bytes().startswith(PNG_MAGIC)
    assert [p.name for p in tmp_path.iterdir()] == ["world.png"]
    write_png(PNG_MAGIC, Path("/dev/null"))
    assert Path("/dev/null").is_char_device()
