"""What a help request offers the operator, row by row, for the console and the terminal.

The decisions that may be picked are numbered from 1: the set C, best first, or every
decision when C is empty; the rest of the decisions follow, unnumbered. Each row carries
the reason to doubt it (:func:`core.world.cautions.caution`), and "put down" says what
would be put down. Numbers beyond 9 are typed digit by digit (:func:`typed_pick`).
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass

from core.events import HelpReason
from core.help import HelpRequest
from core.scenario.model import Predicate, Scenario, Skill
from core.terminal_text import printable
from core.world.cautions import caution
from core.world.decisions import Decision


@dataclass(frozen=True, slots=True)
class Row:
    """One decision as the help request shows it."""

    number: int | None
    """What the operator types to pick it; None when it cannot be picked (outside C)."""
    index: int
    """The decision's index among all decisions."""
    text: str
    score: float
    member: bool
    caution: str | None = None


def offered(request: HelpRequest) -> tuple[int, ...]:
    """The decisions the operator may pick, in the order they are numbered."""
    if request.members:
        return request.members
    return _by_score(request, range(len(request.options)))


def rows(
    request: HelpRequest,
    scenario: Scenario | None = None,
    predicates: Mapping[str, Predicate] | None = None,
    options: Sequence[Decision] = (),
) -> tuple[Row, ...]:
    """The numbered rows, then the rest; with the scenario, each with its caution."""
    numbered = offered(request)
    rest = _by_score(request, (i for i in range(len(request.options)) if i not in numbered))
    found = []
    for position, index in enumerate((*numbered, *rest)):
        doubt = None
        text = request.options[index]
        if scenario is not None and index < len(options):
            decision = options[index]
            doubt = caution(scenario, predicates or {}, request.state, decision, request.unsafe)
            held = request.state.holding
            if decision.skill is Skill.PUT_DOWN and held is not None:
                text = f"{text} ({scenario.object(held).name})"
        found.append(
            Row(
                position + 1 if position < len(numbered) else None,
                index,
                printable(text),
                request.probabilities[index],
                index in request.members,
                doubt,
            )
        )
    return tuple(found)


def _by_score(request: HelpRequest, indices: Iterable[int]) -> tuple[int, ...]:
    return tuple(sorted(indices, key=lambda i: (-request.probabilities[i], i)))


def typed_pick(typed: str, count: int) -> int | None:
    """The number picked once ``typed`` digits are in, or None while more may follow.

    A number is picked as soon as no further digit could make another valid number: with
    16 decisions, ``2`` picks 2 at once, ``1`` waits for a second digit or Enter.
    Raises ValueError for digits that number no decision.
    """
    value = int(typed)
    if not 1 <= value <= count:
        raise ValueError(f"no decision is numbered {typed}")
    return value if value * 10 > count else None


def question(request: HelpRequest) -> str:
    """Why the robot asks, in one or two sentences, and, once the sub-task is accomplished
    (a sub-task padded to T), what is left to do."""
    if request.reason is HelpReason.EMPTY:
        why = "No decision is confident enough to enter the prediction set: choose any."
    else:
        why = f"The prediction set holds {len(request.members)} decisions: the LLM is unsure."
    if request.completed:
        left = request.remaining_steps
        why += (
            f" {request.subtask} is accomplished already; for this sub-task's last {left} "
            f"step{'' if left == 1 else 's'}, remain idle."
        )
    return why


def halt_text(request: HelpRequest, whole_mission: bool = False) -> str:
    """What a halt does for this request; ``whole_mission``: under a planner that plans
    the whole mission with one prompt (KnowNo), which has no other sub-task to propose."""
    if whole_mission:
        return "halt, which ends the mission: this planner does not replan (asks first)"
    if request.halt_ends_mission:
        return "halt, which ends the mission: no other sub-task is left (asks first)"
    return f"halt: {request.subtask} goes to Σ_unc, the planner proposes another sub-task"
