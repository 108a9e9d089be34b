"""English renderings of LTL-NL missions for the whole-mission baselines."""

from core.ltl.ast import Atom, Binary, BinaryOp, Formula, Unary, UnaryOp
from core.ltl.natural import to_english

A, B, C, D = (Atom(n) for n in ("pi1", "pi2", "pi3", "pi4"))
TEXTS = {
    "pi1": "Deliver traffic cone 1 to location A",
    "pi2": "Deliver traffic cone 2 to location A",
    "pi3": "Deliver traffic cone 3 to location A.",
    "pi4": "Deliver fire hydrant 1 to location B",
}


def F(f: Formula) -> Formula:  # noqa: N802 - the operator's name
    return Unary(UnaryOp.FINALLY, f)


def neg(f: Formula) -> Formula:
    return Unary(UnaryOp.NOT, f)


def b(op: BinaryOp, left: Formula, right: Formula) -> Formula:
    return Binary(op, left, right)


def test_eventually_one_predicate() -> None:
    assert to_english(F(A), TEXTS) == (
        "Eventually complete the task 'deliver traffic cone 1 to location A'."
    )


def test_medium_ordering_mission_reads_as_the_paper_translates_it() -> None:
    mission = b(BinaryOp.AND, F(A), b(BinaryOp.UNTIL, neg(A), B))
    assert to_english(mission, TEXTS) == (
        "Eventually complete the task 'deliver traffic cone 1 to location A'. "
        "Do not complete the task 'deliver traffic cone 1 to location A' until "
        "the task 'deliver traffic cone 2 to location A' is completed."
    )


def test_paper_example_one_lists_the_alternatives() -> None:
    alternatives = b(BinaryOp.OR, b(BinaryOp.OR, A, B), C)
    mission = b(BinaryOp.AND, F(D), b(BinaryOp.UNTIL, neg(D), alternatives))
    assert to_english(mission, TEXTS) == (
        "Eventually complete the task 'deliver fire hydrant 1 to location B'. "
        "Do not complete the task 'deliver fire hydrant 1 to location B' until one of the "
        "tasks 'deliver traffic cone 1 to location A', 'deliver traffic cone 2 to location "
        "A' or 'deliver traffic cone 3 to location A' is completed."
    )


def test_negated_disjunction_forbids_each_task() -> None:
    text = to_english(b(BinaryOp.UNTIL, neg(b(BinaryOp.OR, A, B)), C), TEXTS)
    assert text.startswith(
        "Do not complete any of the tasks 'deliver traffic cone 1 to location A' or "
        "'deliver traffic cone 2 to location A' until the task"
    )


def test_every_operator_renders_and_unknown_atoms_fall_back_to_their_name() -> None:
    for op in BinaryOp:
        assert to_english(b(op, Atom("x"), Atom("y")), {}).endswith(".")
    for uop in UnaryOp:
        assert "'x'" in to_english(Unary(uop, Atom("x")), {})
