"""One line of the event log pane for each event of a run.

A line is read in the context of the run so far (the :class:`RunView` before the event), so
that a help answer names the decision picked, not only its index. A line holding anything
that would act on a terminal (a log can be edited) is shown escaped and unstyled instead.
"""

from __future__ import annotations

from rich.text import Text

from core.events import (
    ActionBlocked,
    ActionExecuted,
    DfaTransition,
    Event,
    HelpAnswered,
    HelpRequested,
    MissionEnded,
    PredictionSetFormed,
    PromptBuilt,
    Scored,
    SubtaskAssigned,
    UncChanged,
    mission_step,
)
from core.operation.digits import threshold_text
from core.operation.run_view import RunView
from core.terminal_text import first_unsafe, printable


def in_event_log(event: Event) -> bool:
    """Whether the event log pane lists the event: a DFA self-loop is not worth a line."""
    return not (isinstance(event, DfaTransition) and event.source == event.target)


STEP_WIDTH = 3
"""Cells for the mission step that starts each line."""


def log_line(event: Event, before: RunView | None = None) -> Text:
    """The event as a short line, prefixed with the mission step it belongs to (the plan's
    numbering, :func:`~core.operation.run_view.mission_step`); ``before`` is the run as it was
    when the event happened, which names the sub-task whose step it is."""
    line = Text(f"{mission_step(event):>{STEP_WIDTH}} ", style="dim")
    match event:
        case SubtaskAssigned():
            unsafe = ", ".join(sorted(event.unsafe)) or "none"
            line.append(f"sub-task {event.next}: {event.text} (unsafe: {unsafe})", "bold")
        case PromptBuilt():
            step = subtask_step(event.k, before)
            line.append(f"prompt for {step} ({len(event.prompt)} chars)", "dim")
        case Scored():
            line.append(f"scored {len(event.options)} decisions in {event.seconds:.1f} s", "dim")
        case PredictionSetFormed():
            size = len(event.members)
            line.append(f"prediction set of {size} (1-q̄ {threshold_text(event.threshold)})")
        case HelpRequested():
            line.append(f"help requested: {event.reason.value} set", "bold yellow")
        case HelpAnswered():
            answer = "halt" if event.decision is None else _decision_text(event.decision, before)
            line.append(f"{event.who} answered {answer} after {event.seconds:.1f} s", "yellow")
        case ActionExecuted():
            done = f" completes {', '.join(sorted(event.completed))}" if event.completed else ""
            step = subtask_step(event.k, before)
            line.append(f"{step}: {event.text}{done}", "green" if done else "")
        case ActionBlocked():
            step = subtask_step(event.k, before)
            line.append(f"{step}: {event.text} BLOCKED: {event.reason}", "bold red")
        case DfaTransition() if event.source == event.target:
            line.append(f"DFA stays in {event.target}", "dim")
        case DfaTransition():
            line.append(f"DFA {event.source} -> {event.target}", "cyan")
        case UncChanged():
            verb = "enters" if event.added else "leaves"
            line.append(f"{event.atom} {verb} Σ_unc ({event.reason.value})", "yellow")
        case MissionEnded():
            style = "bold green" if event.success else "bold red"
            verdict, _, why = outcome_text(event).partition(": ")
            line.append(f"{verdict.lower()}: ", style)
            line.append(why)
        case _:
            line.append(event.type)
    return line if first_unsafe(line.plain) is None else Text(printable(line.plain))


def subtask_step(k: int, before: RunView | None) -> str:
    """``pi1 step 2``: step ``k`` (from 0) of the sub-task under way; ``step 2`` when there
    is none (the whole-mission planners, whose steps are the mission's)."""
    subtask = before.subtask if before is not None else None
    return f"step {k + 1}" if subtask is None else f"{subtask.next} step {k + 1}"


def counted(number: int, noun: str) -> str:
    """``1 step``, ``7 steps``."""
    return f"{number} {noun}{'' if number == 1 else 's'}"


def outcome_text(end: MissionEnded) -> str:
    """How the mission ended, in one sentence: accomplished (the DFA accepted), or failed
    and why."""
    if end.success:
        return "Mission accomplished: the DFA accepted."
    return f"Mission failed: {on_screen(end.reason)}"


def on_screen(text: str) -> str:
    """A core sentence as the screen spells it: the sets with Σ, as the panes name them."""
    return text.replace("Sigma_unsafe", "Σ_unsafe").replace("Sigma_unc", "Σ_unc")


def ending_text(padded: bool) -> str:
    """How the run's sub-tasks end, as the console and the headless run say it."""
    if padded:
        return "each sub-task runs its T steps, idling after its goal (--pad-to-horizon)"
    return "a sub-task ends at its goal, the mission when the DFA accepts"


def _decision_text(index: int, before: RunView | None) -> str:
    """The decision's text, quoted, from the step's scores; its index when they are unknown."""
    options = before.decisions.options if before is not None and before.decisions else ()
    return f'"{options[index]}"' if index < len(options) else f"decision {index}"
