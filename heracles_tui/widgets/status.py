"""The status line: what the run is doing, and since when."""

from __future__ import annotations

from dataclasses import dataclass
from enum import StrEnum

from rich.console import RenderableType
from rich.text import Text
from textual.geometry import Size
from textual.reactive import reactive
from textual.widget import Widget

from heracles_tui.flow import flow_lines, words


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
    timings: tuple[str, ...] = ()
    """Shown on the right, most important first: a narrow line drops them from the end."""


def timings_text(
    step: int, scored: float | None = None, elapsed: float | None = None
) -> tuple[str, ...]:
    """``mission step 3``, ``elapsed 01:05``, ``scored in 2.9 s``: the mission's step (the
    plan's numbering), the time since the mission started and the last scoring's duration,
    each when known, in the order a narrow status line keeps them."""
    parts = [f"mission step {step}"]
    if elapsed is not None:
        parts.append(f"elapsed {_clock(elapsed)}")
    if scored is not None:
        parts.append(f"scored in {scored:.1f} s")
    return tuple(parts)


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


def status_lines(status: RunStatus, width: int) -> list[Text]:
    """The status line in ``width`` cells: the phase's badge, the message, the progress,
    then the timings on the right. Nothing is cut: the timings that do not fit are dropped
    from the end, and a message too long for one line wraps (between words) onto a second.
    """
    width = max(1, width)
    badge = Text(f" {status.phase.value.upper()} ", style=f"bold {_STYLE[status.phase]}")
    pieces = [badge, *words(status.message)]
    if status.total:
        pieces.append(Text(progress_text(status.done or 0, status.total), style="cyan"))
    head = Text(" ").join(pieces)
    # Too long for one line, the message wraps between words.
    lines = [head] if head.cell_len <= width else flow_lines([pieces], width, gap=1)
    for keep in range(len(status.timings), 0, -1):
        timings = "  ".join(status.timings[:keep])
        if lines[-1].cell_len + 2 + len(timings) <= width:
            lines[-1] = _with_timings(lines[-1], timings, width)
            return lines
    if status.timings:
        # Not even the step fits beside the message's end: the timings get a line.
        lines.append(_with_timings(Text(), "  ".join(status.timings), width))
    return lines


def _with_timings(line: Text, timings: str, width: int) -> Text:
    """``line`` with ``timings`` right-aligned after it, in ``width`` cells."""
    line = line.copy()
    line.append(" " * max(1, width - line.cell_len - len(timings)))
    line.append(timings, style="dim")
    line.truncate(width, overflow="ellipsis")
    return line


class StatusLine(Widget):
    """The phase as a badge, the message, progress, timings on the right: one line, or two
    when the message is too long to sit beside them (:func:`status_lines`)."""

    status: reactive[RunStatus] = reactive(RunStatus(Phase.LOADING, "Starting ..."), layout=True)
    """What to show."""

    def get_content_height(self, container: Size, viewport: Size, width: int) -> int:
        return len(status_lines(self.status, width))

    def render(self) -> RenderableType:
        return Text("\n").join(status_lines(self.status, self.size.width))
