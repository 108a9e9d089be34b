"""``heracles replay LOG --snapshot FILE --step N``: the world of a recorded session at one
of its steps, drawn from the log (the stand-in world rebuilds it here in milliseconds)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from matplotlib import image
from typer.testing import CliRunner

from core.errors import UserError
from core.operation.timeline import Timeline, read_timeline
from heracles_tui.cli import app
from heracles_tui.cli.session_views import session_pictures, write_snapshot
from tests.foxglove.standin import stand_in_world

TITLE_ROWS = 80
"""Pixel rows at the top of a snapshot that hold its title, which names the step."""


@pytest.fixture(scope="module")
def timeline(example_1_log: Path) -> Timeline:
    return read_timeline(example_1_log)


def _drawn(timeline: Timeline, folder: Path, step: int) -> np.ndarray:
    """The picture below the title of the snapshot at ``step``."""
    out = folder / f"step-{step}.png"
    assert write_snapshot(timeline, out, step, session_pictures(timeline, stand_in_world)) == step
    return np.asarray(image.imread(out))[TITLE_ROWS:]


def test_a_step_where_the_world_changed_draws_otherwise(timeline: Timeline, tmp_path: Path) -> None:
    texts = [e.text for e in timeline.events if e.type in ("action", "blocked")]
    assert texts[:3] == ["go to location B", "pick up traffic cone 3", "go to location A"]
    assert texts[5:7] == ["remain idle", "remain idle"]
    start, at_a = _drawn(timeline, tmp_path, 0), _drawn(timeline, tmp_path, 3)
    assert not np.array_equal(start, at_a)
    # Idling at step 7 changes nothing the stand-in draws (its map grows at even steps).
    assert np.array_equal(_drawn(timeline, tmp_path, 6), _drawn(timeline, tmp_path, 7))


def test_without_a_step_the_last_is_drawn_and_the_title_names_it(
    timeline: Timeline, tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    titles: list[str] = []
    monkeypatch.setattr(
        "core.simulation.snapshot.draw_png", lambda _p, _o, title: titles.append(title)
    )
    assert (
        write_snapshot(
            timeline, tmp_path / "last.png", None, session_pictures(timeline, stand_in_world)
        )
        == 14
    )
    assert (
        write_snapshot(
            timeline, tmp_path / "first.png", 0, session_pictures(timeline, stand_in_world)
        )
        == 0
    )
    assert titles == [
        "city, mission example_1, after step 14 of 14: remain idle\n"
        "(the robot's map after 14 depth scans)",
        "city, mission example_1, before the first step\n(the robot's map after 0 depth scans)",
    ]


def test_a_step_past_the_end_or_an_unwritable_path_gets_a_sentence(
    timeline: Timeline, tmp_path: Path
) -> None:
    with pytest.raises(UserError, match=r"has 14 steps; --step takes 0 .* to 14 .*, not 15\."):
        write_snapshot(timeline, tmp_path / "x.png", 15, session_pictures(timeline, stand_in_world))
    with pytest.raises(UserError, match=r"the folder '.*nowhere' does not exist"):
        write_snapshot(
            timeline, tmp_path / "nowhere" / "x.png", 2, session_pictures(timeline, stand_in_world)
        )
    with pytest.raises(UserError, match="is a folder; the snapshot is a PNG file"):
        write_snapshot(timeline, tmp_path, 2, session_pictures(timeline, stand_in_world))
    assert list(tmp_path.iterdir()) == []


@pytest.mark.parametrize(
    ("options", "message"),
    [
        (["--step", "2"], "--step chooses the step --snapshot draws"),
        (["--mcap", "x.mcap", "--recorded"], "--mcap, --snapshot and --foxglove draw a log"),
        (["--foxglove", "0", "--verify"], "--mcap, --snapshot and --foxglove draw a log"),
        (["--speed", "2"], "--speed sets how fast --foxglove plays the log"),
        (["--foxglove", "0", "--speed", "0"], "Invalid value for '--speed'"),
        (["--snapshot", "x.png", "--step", "-1"], "Invalid value for '--step'"),
    ],
)
def test_options_that_do_not_go_together_are_refused(
    example_1_log: Path, options: list[str], message: str
) -> None:
    """In process a UserError comes out as itself (main() makes it exit 2 with the sentence);
    typer's own refusals exit 2 here too."""
    result = CliRunner().invoke(app, ["replay", str(example_1_log), *options])
    if isinstance(result.exception, UserError):
        assert message in result.exception.message
    else:
        assert result.exit_code == 2 and message in result.output
