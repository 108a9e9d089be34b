"""The good-prefix DFA: hand-checked automata, structural invariants, semantics, bounds."""

from __future__ import annotations

import networkx as nx
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from core.ltl.ast import Atom, Binary, BinaryOp, Formula, Unary, UnaryOp
from core.ltl.cosafe import NotCoSafeError, to_nnf
from core.ltl.dfa import AutomatonTooLargeError, Dfa, atom_order, build_dfa
from core.ltl.examples import EXAMPLE_1, SHAPES
from core.ltl.parser import parse as formula
from core.ltl.printer import to_string
from core.ltl.progression import from_formula, progress, to_formula
from tests.ltl.automata import classes, dfa_machine, equivalent, guard_holds, letters
from tests.ltl.semantics import Letter, holds, lassos
from tests.ltl.strategies import DEFAULT_ATOMS, cosafe_formulas

COSAFE = cosafe_formulas(max_depth=3)


def edges(dfa: Dfa) -> set[tuple[str, str, str]]:
    return {(s, t, to_string(data["guard"])) for s, t, data in dfa.graph.edges(data=True)}


def test_eventually() -> None:
    dfa = build_dfa(formula("F a"))
    assert (dfa.aps, dfa.initial, dfa.accepting) == (("a",), "0", frozenset({"1"}))
    assert edges(dfa) == {("0", "0", "!a"), ("0", "1", "a"), ("1", "1", "true")}


def test_until() -> None:
    dfa = build_dfa(formula("a U b"))
    assert dfa.accepting == {"2"}
    assert edges(dfa) == {
        ("0", "0", to_string(formula("a & !b"))),
        ("0", "1", to_string(formula("!a & !b"))),
        ("0", "2", "b"),
        ("1", "1", "true"),
        ("2", "2", "true"),
    }
    assert dfa.graph.nodes["1"]["formula"] == "false"


def test_next_waits_one_step_whatever_happens() -> None:
    dfa = build_dfa(formula("X a"))
    assert len(dfa.states) == 4
    assert dfa.is_accepting(dfa.run([frozenset(), frozenset({"a"})]))
    assert not dfa.is_accepting(dfa.run([frozenset({"a"})]))
    assert not dfa.is_accepting(dfa.run([frozenset({"a"}), frozenset(), frozenset({"a"})]))


def test_two_eventualities_in_any_order() -> None:
    dfa = build_dfa(formula("F a & F b"))
    assert len(dfa.states) == 4
    for trace in ([{"a"}, {"b"}], [{"b"}, {"a"}], [{"a", "b"}], [set(), {"b"}, set(), {"a"}]):
        assert dfa.is_accepting(dfa.run(frozenset(letter) for letter in trace))
    assert not dfa.is_accepting(dfa.run([frozenset({"a"})] * 5))


def test_the_papers_example() -> None:
    dfa = build_dfa(formula(EXAMPLE_1))
    assert dfa.aps == ("pi4", "pi1", "pi2", "pi3")
    assert len(dfa.states) == 4
    cone, hydrant = frozenset({"pi2"}), frozenset({"pi4"})
    assert dfa.is_accepting(dfa.run([frozenset(), cone, frozenset(), hydrant]))
    assert dfa.is_accepting(dfa.run([cone | hydrant]))
    assert not dfa.is_accepting(dfa.run([hydrant, cone, hydrant]))
    assert dfa.graph.nodes[dfa.step("0", cone)]["formula"] == "F pi4"


@pytest.mark.parametrize(("text", "accepting"), [("true", True), ("false", False)])
def test_constants_have_one_state(text: str, accepting: bool) -> None:
    dfa = build_dfa(formula(text))
    assert dfa.states == ("0",)
    assert dfa.is_accepting("0") is accepting
    assert edges(dfa) == {("0", "0", "true")}


def test_atoms_come_in_order_of_first_appearance() -> None:
    assert atom_order(formula("(c U a) & F (b | c)")) == ("c", "a", "b")


def test_a_residual_that_is_valid_without_being_true_is_accepting() -> None:
    valid = Binary(BinaryOp.OR, Unary(UnaryOp.NEXT, Atom("a")), Unary(UnaryOp.NEXT, _not("a")))
    dfa = build_dfa(Binary(BinaryOp.AND, Atom("b"), valid))
    assert dfa.is_accepting(dfa.step("0", frozenset({"b"})))


def _not(name: str) -> Formula:
    return Unary(UnaryOp.NOT, Atom(name))


@settings(max_examples=200, deadline=None)
@given(COSAFE)
def test_structure(f: Formula) -> None:
    """Names, reachability, complete disjoint guards agreeing with step, sinks, minimality."""
    dfa = build_dfa(f)
    alphabet = letters(dfa.aps)
    assert dfa.states == tuple(str(i) for i in range(len(dfa.states)))
    assert set(dfa.graph.nodes) == set(dfa.states)
    for state in dfa.states:
        for letter in alphabet:
            taken = [
                t for _, t, g in dfa.graph.out_edges(state, data="guard") if guard_holds(g, letter)
            ]
            assert taken == [dfa.step(state, letter)]
    for state in dfa.accepting:
        assert {t for _, t in dfa.graph.out_edges(state)} == {state}
    assert len(dfa.accepting) <= 1
    assert all(dfa.graph.nodes[s]["accepting"] == dfa.is_accepting(s) for s in dfa.states)
    assert {dfa.initial} | nx.descendants(dfa.graph, dfa.initial) == set(dfa.states)
    reaching = {q for q in dfa.states if any(nx.has_path(dfa.graph, q, a) for a in dfa.accepting)}
    assert dfa.live == reaching
    assert len(set(dfa.states) - dfa.live) <= 1, "minimal: at most one dead sink"
    step, accepting, _ = dfa_machine(dfa)
    assert classes(dfa.states, step, accepting, alphabet) == len(dfa.states)


@settings(max_examples=300, deadline=None)
@given(COSAFE, lassos(DEFAULT_ATOMS))
def test_a_word_satisfies_the_formula_iff_the_dfa_accepts_a_prefix(
    f: Formula, word: tuple[list[Letter], list[Letter]]
) -> None:
    """A co-safe formula holds exactly on the words with a good prefix; after the stem and
    ``|states| + 1`` turns of the loop every (state, loop position) pair has been seen."""
    dfa = build_dfa(f)
    stem, loop = word
    state = dfa.run(stem)
    visited = [state]
    for _ in range(len(dfa.states) + 1):
        for letter in loop:
            state = dfa.step(state, letter)
            visited.append(state)
    assert any(dfa.is_accepting(s) for s in visited) == holds(f, stem, loop)


@settings(max_examples=200, deadline=None)
@given(COSAFE, st.lists(st.frozensets(st.sampled_from(DEFAULT_ATOMS)), max_size=6))
def test_the_state_after_a_trace_is_the_dfa_of_the_progressed_formula(
    f: Formula, trace: list[frozenset[str]]
) -> None:
    dfa = build_dfa(f)
    residual = from_formula(to_nnf(f))
    for letter in trace:
        residual = progress(residual, letter)
    state = dfa.run(trace)
    assert equivalent(
        dfa_machine(dfa, state),
        dfa_machine(build_dfa(to_formula(residual))),
        letters(DEFAULT_ATOMS),
    )
    if residual is True:
        assert dfa.is_accepting(state)


@pytest.mark.parametrize("text", [shape.formula for shape in SHAPES])
def test_the_papers_shapes_build_small_automata(text: str) -> None:
    dfa = build_dfa(formula(text))
    assert 2 <= len(dfa.states) <= 2 ** len(dfa.aps) + 2


def test_formulas_outside_the_cosafe_fragment_are_refused() -> None:
    with pytest.raises(NotCoSafeError):
        build_dfa(formula("G a"))


def test_the_state_bound_stops_the_construction_with_advice() -> None:
    with pytest.raises(
        AutomatonTooLargeError, match=r"more than 5 states.*raise the bound max_states\.$"
    ):
        build_dfa(formula("F a & F b & F c & F d"), max_states=5)


def test_the_atom_bound_names_the_count_and_the_option() -> None:
    text = " & ".join(f"F p{i}" for i in range(4))
    with pytest.raises(
        AutomatonTooLargeError, match=r"4 distinct atoms.*raise the limit max_aps\.$"
    ):
        build_dfa(formula(text), max_aps=3)


@pytest.mark.timeout(20)
def test_the_state_bound_holds_while_the_first_states_transitions_are_built() -> None:
    """``F p0 & ... & F p19``'s initial state alone has 2^20 successors, all numbered before
    any becomes a state: the bound must stop the construction inside that state, in
    milliseconds, not after seconds and gigabytes."""
    text = " & ".join(f"F p{i}" for i in range(20))
    with pytest.raises(
        AutomatonTooLargeError, match=r"within max_states = 100:.*raise the bound max_states\.$"
    ):
        build_dfa(formula(text), max_states=100, max_aps=20)


@settings(max_examples=100)
@given(cosafe_formulas(("a", "b", "c", "d"), 5))
def test_the_construction_budget_never_refuses_a_small_formula(f: Formula) -> None:
    assert build_dfa(f).initial == "0"


@pytest.mark.parametrize("bound", [0, 1])
def test_a_bound_below_two_states_refuses_even_eventually(bound: int) -> None:
    with pytest.raises(AutomatonTooLargeError, match=f"more than {bound} states"):
        build_dfa(formula("F a"), max_states=bound)
