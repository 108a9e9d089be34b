"""What the screen shows about a run, folded from its events by a pure function.

:func:`advance` takes the view so far and one event and returns the next view; the app keeps
the result in a reactive attribute and hands it to the widgets. A recorded session folds the
same way, so the screen can be rebuilt at any event.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

from core.events import (
    ActionBlocked,
    ActionExecuted,
    DfaTransition,
    Event,
    HelpAnswered,
    HelpRequested,
    MissionEnded,
    PredictionSetFormed,
    Scored,
    SubtaskAssigned,
    UncChanged,
    UncReason,
    mission_step,
)


@dataclass(frozen=True, slots=True)
class PlanStep:
    """One executed or blocked decision of the plan so far."""

    t: int
    """The mission's step number (1 for the first decision; a blocked one keeps its number)."""
    text: str
    perception: str
    completed: frozenset[str]
    blocked: str | None = None
    """Why the world refused the decision, or None when it was carried out."""
    helped: str | None = None
    """Who picked the decision when the robot asked for help."""


@dataclass(frozen=True, slots=True)
class Transition:
    """A DFA move the executed plan made (self-loops are not kept)."""

    source: str
    target: str
    letter: frozenset[str]


@dataclass(frozen=True, slots=True)
class Decisions:
    """The current step's scores and prediction set: indices into ``options``."""

    k: int
    options: tuple[str, ...]
    scores: tuple[float, ...]
    members: tuple[int, ...] | None = None
    """The set C, best first; None until it is formed."""
    threshold: float | None = None
    seconds: float | None = None
    """How long the scoring took."""
    step: int = 0
    """The mission step these decisions are for (:func:`mission_step`)."""

    def ranked(self) -> tuple[int, ...]:
        """Every decision's index, highest score first (ties keep decision order)."""
        return tuple(sorted(range(len(self.options)), key=lambda i: (-self.scores[i], i)))


@dataclass(frozen=True, slots=True)
class RunView:
    """The run as the operator sees it after some prefix of its events."""

    dfa_state: str
    subtask: SubtaskAssigned | None = None
    unc: tuple[tuple[str, UncReason], ...] = ()
    """Sigma_unc with why each sub-task is there, in the order they entered."""
    decisions: Decisions | None = None
    help: HelpRequested | None = None
    """The help request waiting for an answer, if any."""
    answered_by: str | None = None
    """Who answered the help request of the decision being carried out."""
    plan: tuple[PlanStep, ...] = ()
    transitions: tuple[Transition, ...] = ()
    completed: frozenset[str] = frozenset()
    """Predicates some executed step made true."""
    done_order: tuple[str, ...] = ()
    """The same predicates, in the order they were first made true."""
    end: MissionEnded | None = None
    events: int = 0

    @property
    def steps(self) -> int:
        """The step number of the last decision carried out or blocked; 0 before any."""
        return self.plan[-1].t if self.plan else 0

    @property
    def step_under_way(self) -> int:
        """The mission step being decided now (the plan's numbering: 1 for the first
        decision, a blocked one's number again for the decision after it); at the end, the
        last step's."""
        executed = sum(1 for step in self.plan if step.blocked is None)
        return executed if self.end is not None else executed + 1


def advance(view: RunView, event: Event) -> RunView:
    """The view after ``event``."""
    view = replace(view, events=view.events + 1)
    match event:
        case SubtaskAssigned():
            return replace(view, subtask=event, decisions=None, dfa_state=event.dfa_state)
        case Scored():
            decisions = Decisions(
                event.k,
                event.options,
                event.probabilities,
                seconds=event.seconds,
                step=mission_step(event),
            )
            return replace(view, decisions=decisions, help=None)
        case PredictionSetFormed() if view.decisions is not None:
            formed = replace(view.decisions, members=event.members, threshold=event.threshold)
            return replace(view, decisions=formed)
        case HelpRequested():
            return replace(view, help=event)
        case HelpAnswered():
            return replace(view, help=None, answered_by=event.who)
        case ActionExecuted():
            step = PlanStep(
                event.t, event.text, event.perception, event.completed, helped=view.answered_by
            )
            new = tuple(sorted(event.completed - view.completed))
            return replace(
                view,
                plan=(*view.plan, step),
                completed=view.completed | event.completed,
                done_order=(*view.done_order, *new),
                answered_by=None,
            )
        case ActionBlocked():
            step = PlanStep(
                event.t + 1, event.text, "", frozenset(), event.reason, view.answered_by
            )
            return replace(view, plan=(*view.plan, step), answered_by=None)
        case DfaTransition():
            moved = view.transitions
            if event.source != event.target:
                moved = (*moved, Transition(event.source, event.target, event.letter))
            return replace(view, dfa_state=event.target, transitions=moved)
        case UncChanged():
            return replace(view, unc=unc_after(view.unc, event))
        case MissionEnded():
            # The last sub-task, and the Sigma_unsafe it came with, no longer apply.
            return replace(view, end=event, help=None, subtask=None)
        case _:
            return view


def unc_after(
    unc: tuple[tuple[str, UncReason], ...], event: UncChanged
) -> tuple[tuple[str, UncReason], ...]:
    """Sigma_unc (each sub-task with why it is there, in the order they entered) after
    ``event``: a sub-task added goes last, one removed leaves."""
    kept = tuple((a, r) for a, r in unc if a != event.atom)
    return (*kept, (event.atom, event.reason)) if event.added else kept
