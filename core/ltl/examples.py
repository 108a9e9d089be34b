"""The paper's mission formulas, in Spot syntax: the demo, the benchmark and the tests use them.

Kantaros et al. class missions as easy (``F pi1``), medium (two predicates with an order) and
hard (four to six predicates with ordering and exclusivity constraints).
"""

from __future__ import annotations

from dataclasses import dataclass
from types import MappingProxyType

EXAMPLE_1 = "F pi4 & (!pi4 U (pi1 | pi2 | pi3))"
"""Example 1: deliver one of three traffic cones to A, and only then the fire hydrant to B."""

EXAMPLE_1_SUBTASKS = MappingProxyType(
    {
        "pi1": "deliver traffic cone 1 to location A",
        "pi2": "deliver traffic cone 2 to location A",
        "pi3": "deliver traffic cone 3 to location A",
        "pi4": "deliver fire hydrant 1 to location B",
    }
)
"""What each atom of :data:`EXAMPLE_1` means."""


def sequence(n: int) -> str:
    """``pi1`` to ``pi<n>`` each done once, in this order, one at a time (the paper's hard
    example of Section VI-A for ``n = 4``)."""
    names = [f"pi{i}" for i in range(1, n + 1)]
    idle = "!(" + " | ".join(names) + ")"
    formula = ""
    for name in reversed(names):
        alone = " & ".join([name, *(f"!{other}" for other in names if other != name)])
        formula = f"{idle} U ({alone}{f' & X({formula})' if formula else ''})"
    return formula


@dataclass(frozen=True, slots=True)
class Shape:
    """One of the paper's mission shapes: its difficulty class, a short name, the formula."""

    difficulty: str
    name: str
    formula: str


SHAPES = (
    Shape("easy", "eventually", "F pi1"),
    Shape("medium", "both", "F pi1 & F pi2"),
    Shape("medium", "ordered pair", "F pi1 & (!pi1 U pi2)"),
    Shape("hard", "Example 1", EXAMPLE_1),
    Shape("hard", "pi4 after pi1", "F pi1 & F pi2 & F pi3 & F pi4 & (!pi4 U pi1)"),
    Shape(
        "hard",
        "five chained",
        "F pi1 & F pi2 & F pi3 & (!pi3 U pi2) & F pi5 & (!pi2 U pi5) & (!pi5 U pi1) & F pi4",
    ),
    Shape("hard", "sequence of 4", sequence(4)),
    Shape("hard", "sequence of 6", sequence(6)),
)
"""The paper's formulas and shapes (Section VI-A and Appendix A), up to six predicates."""
