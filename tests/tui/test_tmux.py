"""The real console in a real terminal: tmux runs it, sends keys and reads the screen."""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
import time
from pathlib import Path

import pytest

from core.session_log import read_session_log

ROOT = Path(__file__).parents[2]

pytestmark = pytest.mark.skipif(shutil.which("tmux") is None, reason="needs tmux")


def _tmux(*args: str) -> str:
    done = subprocess.run(["tmux", *args], capture_output=True, text=True, check=True)
    return done.stdout


def _screen_shows(name: str, text: str, seconds: float = 30) -> str:
    deadline = time.monotonic() + seconds
    while time.monotonic() < deadline:
        screen = _tmux("capture-pane", "-t", name, "-p")
        if text in screen:
            return screen
        time.sleep(0.1)
    raise AssertionError(f"{text!r} never appeared; the screen was:\n{screen}")


def _session(name: str, command: str, size: tuple[int, int] = (100, 30)) -> None:
    # Under pytest the new tmux server hands its shells COLUMNS=80 and LINES=24, which
    # Textual would believe over the real window size.
    shell = f"env -u COLUMNS -u LINES {command}; echo exit status $?; sleep 60"
    width, height = (str(n) for n in size)
    _tmux("new-session", "-d", "-s", name, "-x", width, "-y", height, "-c", str(ROOT), shell)


def test_operating_a_mission_then_replaying_it_in_tmux(tmp_path: Path) -> None:
    log = tmp_path / "run.jsonl"
    name = f"heracles-test-{os.getpid()}-{tmp_path.name}"
    _session(name, f"{sys.executable} -m tests.tui.console {log}")
    try:
        screen = _screen_shows(name, "PAUSED")
        assert "Deliver the apple to location A" in screen and "threshold 1-q̄ 0.300" in screen
        _tmux("send-keys", "-t", name, "a")
        screen = _screen_shows(name, "The prediction set holds 2 decisions")
        assert "Help needed: pi1 step 1 (mission step 1)" in screen
        assert "────── threshold 1-q̄" in screen
        _tmux("send-keys", "-t", name, "2")
        screen = _screen_shows(name, "DONE")
        assert "put down" in screen and "✓ pi1" in screen
        _tmux("send-keys", "-t", name, "q")
        screen = _screen_shows(name, "exit status 0")
        assert "Mission accomplished" in screen and "Traceback" not in screen
    finally:
        subprocess.run(["tmux", "kill-session", "-t", name], capture_output=True, check=False)
    kinds = [e["type"] for e in read_session_log(log).events]
    assert kinds.count("help_answer") == 1 and kinds[-1] == "mission_end"

    heracles = Path(sys.executable).parent / "heracles"
    _session(name, f"{heracles} replay {log}")
    try:
        screen = _screen_shows(name, f"Event 0 of {len(kinds)}")
        assert "REPLAY" in screen and "Nothing done yet." in screen
        _tmux("send-keys", "-t", name, "n")
        screen = _screen_shows(name, "help requested")
        assert "|C| = 2" in screen and "go to the counter" in screen
        _tmux("send-keys", "-t", name, "End")
        screen = _screen_shows(name, f"Event {len(kinds)} of {len(kinds)}")
        assert "mission accomplished" in screen and "✓ pi1" in screen
        _tmux("send-keys", "-t", name, "q")
        screen = _screen_shows(name, "exit status 0")
        assert "Traceback" not in screen
    finally:
        subprocess.run(["tmux", "kill-session", "-t", name], capture_output=True, check=False)


def test_the_console_with_its_output_piped_refuses_and_points_to_headless(tmp_path: Path) -> None:
    name = f"heracles-test-{os.getpid()}-{tmp_path.name}-piped"
    heracles = Path(sys.executable).parent / "heracles"
    log = tmp_path / "piped.jsonl"
    _session(name, f"{heracles} run kitchen --world symbolic --log {log} 2>&1 | cat")
    try:
        screen = _screen_shows(name, "exit status")
        joined = " ".join(screen.split())
        assert "The operator console needs a terminal, but standard output is piped" in joined
        assert "--headless" in joined and "Traceback" not in screen
    finally:
        subprocess.run(["tmux", "kill-session", "-t", name], capture_output=True, check=False)
    assert not log.exists()


def test_at_80x24_a_help_request_rings_the_bell_and_keys_and_ctrl_c_work_over_it(
    tmp_path: Path,
) -> None:
    log = tmp_path / "run.jsonl"
    name = f"heracles-test-{os.getpid()}-{tmp_path.name}-bell"
    # The pane has a title of its own first, which the console must give back on exit.
    titled = f"printf '\\033]2;%s\\007' own-title; exec {sys.executable} -m tests.tui.console {log}"
    _session(name, f'sh -c "{titled}"', size=(80, 24))
    try:
        _screen_shows(name, "PAUSED")
        assert _tmux("display-message", "-p", "-t", name, "#{window_bell_flag}").strip() == "0"
        _tmux("send-keys", "-t", name, "a")
        # The box takes the set's place (a narrow one names the step shortly).
        screen = _screen_shows(name, "Help: pi1 step 1, mission step 1")
        assert "The prediction set holds 2 decisions" in screen and "h halt, which" in screen
        flags = _tmux("display-message", "-p", "-t", name, "#{window_bell_flag} #{pane_title}")
        assert flags.strip() == "1 HERACLEs: the robot asks for help (pi1)"
        _tmux("send-keys", "-t", name, "?")
        screen = _screen_shows(name, "When the robot asks for help")
        _tmux("send-keys", "-t", name, "Escape")
        _tmux("send-keys", "-t", name, "C-c")
        screen = _screen_shows(name, "The mission is still running. Quit now?")
        _tmux("send-keys", "-t", name, "C-c")
        screen = _screen_shows(name, "exit status 1")
        unwrapped = "".join(screen.split())  # the terminal breaks the long path anywhere
        assert "".join(f"heracles run --resume {log} continues it".split()) in unwrapped
        assert "Traceback" not in screen
        assert _tmux("display-message", "-p", "-t", name, "#{pane_title}").strip() == "own-title"
    finally:
        subprocess.run(["tmux", "kill-session", "-t", name], capture_output=True, check=False)
    kinds = [e["type"] for e in read_session_log(log).events]
    assert kinds[-1] == "help_requested"
