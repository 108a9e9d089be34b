"""``heracles world --snapshot``: a PNG is written; bad input is exit 2 with a sentence."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest
from typer.testing import CliRunner

from core.scenario.loader import load
from core.simulation.physical import PhysicalWorld
from core.simulation.snapshot import draw_png
from core.world.decisions import by_text
from heracles_tui.cli import app, main

pytestmark = pytest.mark.slow

PNG_MAGIC = b"\x89PNG\r\n\x1a\n"
RUNNER = CliRunner()


def test_snapshot_writes_a_png_and_summarises_the_map(tmp_path: Path) -> None:
    out = tmp_path / "kitchen.png"
    result = RUNNER.invoke(app, ["world", "kitchen", "--snapshot", str(out)])
    assert result.exit_code == 0, result.output
    assert out.read_bytes().startswith(PNG_MAGIC)
    assert f"wrote {out}: 6 depth scans; map " in result.output
    assert "% unknown" in result.output


def test_explore_reports_every_location(tmp_path: Path) -> None:
    out = tmp_path / "kitchen.png"
    result = RUNNER.invoke(app, ["world", "kitchen", "--snapshot", str(out), "--explore"])
    assert result.exit_code == 0, result.output
    for location in load("kitchen").locations:
        assert f"go to {location.id}: reached" in result.output


def test_a_robot_holding_an_object_with_a_path_is_drawn(tmp_path: Path) -> None:
    kitchen = load("kitchen")
    with PhysicalWorld(kitchen) as world:
        for text in ("go to the table", "pick up the apple", "go to location A"):
            world.execute(by_text(kitchen, text))
        picture = world.picture()
    assert picture.held == "apple"
    assert len(picture.path) > 1
    out = tmp_path / "holding.png"
    draw_png(picture, out)
    assert out.read_bytes().startswith(PNG_MAGIC)


@pytest.mark.parametrize(
    ("arguments", "message"),
    [
        (["world", "atlantis", "--snapshot", "x.png"], "There is no scenario file 'atlantis'"),
        (["world", "kitchen", "--snapshot", "/no/such/dir/x.png"], "the folder '/no/such/dir'"),
        (
            ["world", "kitchen", "--snapshot", "/tmp"],
            "/tmp is a folder; the snapshot is a PNG file to write, such as /tmp/world.png "
            "(on the command line: --snapshot).",
        ),
    ],
)
def test_bad_input_exits_2_with_a_message_and_no_traceback(
    arguments: list[str],
    message: str,
    monkeypatch: pytest.MonkeyPatch,
    capsys: pytest.CaptureFixture[str],
) -> None:
    monkeypatch.setattr(sys, "argv", ["heracles", *arguments])
    with pytest.raises(SystemExit) as exit_info:
        main()
    assert exit_info.value.code == 2
    err = capsys.readouterr().err
    assert message in err
    assert "Traceback" not in err


def test_the_command_prints_only_its_own_lines(tmp_path: Path) -> None:
    out = tmp_path / "city.png"
    heracles = str(Path(sys.executable).with_name("heracles"))
    result = subprocess.run(
        [heracles, "world", "city", "--snapshot", str(out)],
        capture_output=True,
        text=True,
        check=False,
        timeout=120,
    )
    assert result.returncode == 0, result.stderr
    assert result.stderr == ""
    (line,) = result.stdout.splitlines()
    assert line.startswith(f"wrote {out}: ")
