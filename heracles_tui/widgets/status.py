"""The status line: what the run is doing, and since when."""

from __future__ import annotations

from dataclasses import dataclass
from enum import StrEnum

from rich.console import RenderableType
from rich.text import Text
from textual.reactive import reactive
from textual.widget import Widget


class Phase(StrEnum):
    """Where the run is."""

    LOADING = "loading"
    PAUSED = "paused"
    RUNNING = "running"
    HELP = "waiting for help"
    BLOCKED = "blocked"
    DONE = "done"
    FAILED = "failed"
    REPLAY = "replay"


_STYLE = {
    Phase.LOADING: "black on cyan",
    Phase.PAUSED: "black on white",
    Phase.RUNNING: "black on green",
    Phase.HELP: "black on yellow",
    Phase.BLOCKED: "white on red",
    Phase.DONE: "black on green",
    Phase.FAILED: "white on red",
    Phase.REPLAY: "black on magenta",
}


@dataclass(frozen=True, slots=True)
class RunStatus:
    """What the status line says about the run, live or replayed: the phase, one sentence
    about it, optional progress, and timings."""

    phase: Phase
    message: str
    done: int | None = None
    total: int | None = None
    timings: str = ""


def timings_text(t: int, scored: float | None = None, elapsed: float | None = None) -> str:
    """``t=3  scored in 2.9 s  elapsed 01:05``: the mission's step, the last scoring's
    duration and the time since the mission started, each when known."""
    parts = [f"t={t}"]
    if scored is not None:
        parts.append(f"scored in {scored:.1f} s")
    if elapsed is not None:
        parts.append(f"elapsed {_clock(elapsed)}")
    return "  ".join(parts)


def stage_timings(done: int, total: int, elapsed: float) -> str:
    """``elapsed 01:05  about 03:10 left``: how long a countable stage (calibrating) has
    run and, once part of it is done, how long the rest takes at the same pace."""
    parts = [f"elapsed {_clock(elapsed)}"]
    if 0 < done < total:
        parts.append(f"about {_clock(elapsed / done * (total - done))} left")
    return "  ".join(parts)


def _clock(seconds: float) -> str:
    whole = int(seconds)
    return f"{whole // 60:02d}:{whole % 60:02d}"


def progress_text(done: int, total: int, width: int = 20) -> str:
    """``[=====     ] 5/20``: a text progress bar."""
    filled = round(width * done / total) if total else width
    return f"[{'=' * filled}{' ' * (width - filled)}] {done}/{total}"


class StatusLine(Widget):
    """One line: the phase as a badge, the message, progress, timings on the right.

    A long message is cut with an ellipsis so that the timings always show.
    """

    status: reactive[RunStatus] = reactive(RunStatus(Phase.LOADING, "Starting ..."))
    """What to show."""

    def render(self) -> RenderableType:
        status = self.status
        line = Text.assemble((f" {status.phase.value.upper()} ", f"bold {_STYLE[status.phase]}"))
        line.append(f" {status.message}")
        if status.total:
            line.append(f" {progress_text(status.done or 0, status.total)}", style="cyan")
        if status.timings:
            line.truncate(max(0, self.size.width - len(status.timings) - 1), overflow="ellipsis")
            line.append(" " * max(1, self.size.width - line.cell_len - len(status.timings)))
            line.append(status.timings, style="dim")
        line.truncate(self.size.width, overflow="ellipsis")
        return line
