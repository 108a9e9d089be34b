"""Which of a mission's sub-tasks a calibration covers: the kinds of predicate its draws hold.

Conformal prediction's guarantee holds for missions drawn like the calibration missions. A
calibration on the paper's distribution holds single deliveries only, so a grouped delivery,
"be at" or "hold" sub-task lies outside it: the threshold says nothing about how sure the model
must be there, and a run can be confidently wrong without asking (a grouped mission idled
after its first delivery this way). This module says which sub-tasks are outside, so a front
end can tell the operator before the run starts instead of letting the guarantee be assumed.
"""

from __future__ import annotations

from dataclasses import dataclass

from core.choices import DEFAULT_DISTRIBUTION
from core.scenario.model import Goal, Mission
from core.truth.distributions import GRANULARITY, KIND_MIXES
from core.truth.predicate_kinds import DELIVERIES, Kind

KIND_NAMES = {
    Kind.DELIVER: "a single delivery",
    Kind.GROUP: "a group of goals",
    Kind.OPEN: "an opening",
    Kind.AT: "being at a place",
    Kind.HOLDING: "holding an object",
}
"""Each kind as the messages name it."""


def kind_of(goal: Goal) -> Kind:
    """The kind of predicate ``goal`` is."""
    if goal.all is not None:
        return Kind.GROUP
    if goal.open is not None:
        return Kind.OPEN
    if goal.at is not None:
        return Kind.AT
    if goal.holding is not None:
        return Kind.HOLDING
    return Kind.DELIVER


def drawn_kinds(distribution: str) -> frozenset[Kind]:
    """The kinds of predicate the missions of ``distribution`` hold: the granularity formulas
    deliver one object a predicate (``phi_1``) or groups of them; the others draw their
    :data:`~core.truth.distributions.KIND_MIXES`, else single deliveries."""
    if distribution in GRANULARITY:
        sizes = GRANULARITY[distribution]
        return frozenset(Kind.GROUP if size > 1 else Kind.DELIVER for size in sizes)
    mix = KIND_MIXES.get(distribution, DELIVERIES)
    return frozenset(kind for kind, weight in mix if weight > 0)


@dataclass(frozen=True, slots=True)
class Uncovered:
    """A sub-task whose kind the calibration's draws do not hold."""

    atom: str
    text: str
    kind: Kind


def uncovered(mission: Mission, distribution: str) -> tuple[Uncovered, ...]:
    """The mission's sub-tasks, in the order the mission lists them, whose kind
    ``distribution`` does not draw. Sub-tasks without a goal are left out: only an operator
    judges them, and no calibration holds them."""
    held = drawn_kinds(distribution)
    return tuple(
        Uncovered(atom, predicate.text, kind_of(predicate.goal))
        for atom, predicate in mission.predicates.items()
        if predicate.goal is not None and kind_of(predicate.goal) not in held
    )


EVERY_KIND = "mixed"
"""The distribution whose missions hold every kind of predicate."""


def covering_distribution(mission: Mission) -> str:
    """The distribution a run of ``mission`` calibrates on unless told otherwise: the paper's
    when its draws hold every kind the mission's sub-tasks are of (single deliveries), else
    :data:`EVERY_KIND`, so that the guarantee covers the mission as it is."""
    return EVERY_KIND if uncovered(mission, DEFAULT_DISTRIBUTION) else DEFAULT_DISTRIBUTION


def coverage_warning(found: tuple[Uncovered, ...], distribution: str, alpha: float) -> str:
    """One sentence for ``found`` (non-empty): which sub-tasks lie outside the calibration's
    draws, and that the 1 - alpha guarantee does not reach them."""
    held = " and ".join(sorted(KIND_NAMES[k] for k in drawn_kinds(distribution)))
    listed = "; ".join(f"{u.atom} ({KIND_NAMES[u.kind]}: {u.text!r})" for u in found)
    subject = "this sub-task" if len(found) == 1 else "these sub-tasks"
    return (
        f"The calibration's {distribution!r} missions hold only {held}, so the "
        f"{1 - alpha:.0%} guarantee does not cover {subject}: {listed}. A calibration on "
        f"the {EVERY_KIND!r} missions, which hold every kind, does."
    )
