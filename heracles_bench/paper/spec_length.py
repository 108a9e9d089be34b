"""Specification length: an LTL-NL formula against the same mission over robot-state atoms.

Length is the paper's: atomic predicates plus temporal and logical operators. The
state-level formula is built, not written by hand: every occurrence of an NL predicate is
replaced by the sequence of robot-state atoms its ground-truth plan passes through, nested
as ``a1 & F(a2 & ... F an)``, so that ``F pi`` becomes ``F(a1 & F(a2 & ... F an))``, the
way the paper expands "deliver the bottle to A" into "near the bottle", "holding it", "near
A", "put down". The atoms come from
the plan's decisions: "go to x" gives "robot at x", "open c" gives "c is open", "pick up o"
gives "holding o" and "put down" gives "o rests at x".
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from functools import reduce

from core.ltl.ast import Atom, Binary, BinaryOp, Formula, Unary, UnaryOp, atoms
from core.ltl.parser import parse
from core.ltl.printer import to_string
from core.scenario.model import Mission, Scenario, Skill
from core.truth.ground_truth import Feasibility, subtask_truth
from core.truth.reachability import unreachable_locations
from core.world.decisions import Decision
from core.world.state import initial_state


@dataclass(frozen=True, slots=True)
class Length:
    """How long a formula is: distinct atoms, atom occurrences and operators."""

    atoms: int
    occurrences: int
    operators: int


@dataclass(frozen=True, slots=True)
class Comparison:
    """One mission's LTL-NL formula and its state-level expansion, with their lengths."""

    difficulty: str
    natural: str
    state_level: str
    natural_length: Length
    state_length: Length


def length(formula: Formula) -> Length:
    """Count the formula's distinct atoms, atom occurrences and operators."""
    return Length(len(atoms(formula)), _occurrences(formula), _operators(formula))


def _occurrences(formula: Formula) -> int:
    match formula:
        case Atom():
            return 1
        case Unary(operand=operand):
            return _occurrences(operand)
        case Binary(left=left, right=right):
            return _occurrences(left) + _occurrences(right)
    return 0


def _operators(formula: Formula) -> int:
    match formula:
        case Unary(operand=operand):
            return 1 + _operators(operand)
        case Binary(left=left, right=right):
            return 1 + _operators(left) + _operators(right)
    return 0


def state_atoms(scenario: Scenario, plan: tuple[Decision, ...]) -> list[str]:
    """The robot-state atoms a plan passes through, one per effective decision."""
    found: list[str] = []
    at: str | None = scenario.start_location
    held: str | None = None
    for decision in plan:
        match decision.skill:
            case Skill.GO_TO:
                at = decision.argument
                found.append(f"at_{at}")
            case Skill.OPEN:
                found.append(f"open_{decision.argument}")
            case Skill.PICK_UP:
                held = decision.argument
                found.append(f"holding_{held}")
            case Skill.PUT_DOWN:
                found.append(f"{held}_rests_at_{at}")
                held = None
    return found


def in_order(names: list[str]) -> Formula:
    """``a1 & F(a2 & ... F an)``: the atoms become true in this order, starting now."""
    last: Formula = Atom(names[-1])

    def before(inner: Formula, name: str) -> Formula:
        return Binary(BinaryOp.AND, Atom(name), Unary(UnaryOp.FINALLY, inner))

    return reduce(before, reversed(names[:-1]), last)


def expand(formula: Formula, expansions: Mapping[str, Formula]) -> Formula:
    """Replace every NL atom by its state-level formula."""
    match formula:
        case Atom(name=name):
            return expansions[name]
        case Unary(op=op, operand=operand):
            return Unary(op, expand(operand, expansions))
        case Binary(op=op, left=left, right=right):
            return Binary(op, expand(left, expansions), expand(right, expansions))
    return formula


def compare(scenario: Scenario, difficulty: str, mission: Mission) -> Comparison:
    """The mission's formula next to its expansion over robot-state atoms.

    Each predicate is expanded by its ground-truth plan from the start state, alone (what
    the predicate means, not where in the mission it is done).
    """
    unreachable = unreachable_locations(scenario)
    start = initial_state(scenario)
    expansions: dict[str, Formula] = {}
    for name in mission.predicates:
        truth = subtask_truth(scenario, mission.predicates, start, name, unreachable=unreachable)
        if truth.status is not Feasibility.FEASIBLE:
            raise ValueError(f"{mission.id}: predicate {name} has no ground-truth plan")
        expansions[name] = in_order(state_atoms(scenario, truth.canonical))
    natural = parse(mission.formula)
    state_level = expand(natural, expansions)
    return Comparison(
        difficulty,
        to_string(natural),
        to_string(state_level),
        length(natural),
        length(state_level),
    )
