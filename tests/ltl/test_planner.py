"""The symbolic planner: the paper's example, Sigma_unc, dead ends, and its defining properties."""

from __future__ import annotations

import networkx as nx
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from core.ltl.ast import Formula
from core.ltl.dfa import Dfa, build_dfa
from core.ltl.examples import EXAMPLE_1, sequence
from core.ltl.parser import parse as formula
from core.ltl.planner import SubTask, SymbolicPlanner
from tests.ltl.strategies import cosafe_formulas

COSAFE = cosafe_formulas(max_depth=3)

CONES = ("pi1", "pi2", "pi3")


@pytest.fixture(scope="module")
def example() -> tuple[Dfa, SymbolicPlanner]:
    dfa = build_dfa(formula(EXAMPLE_1))
    return dfa, SymbolicPlanner(dfa)


def test_at_the_start_a_cone_comes_first_and_the_hydrant_is_unsafe(
    example: tuple[Dfa, SymbolicPlanner],
) -> None:
    dfa, planner = example
    assert planner.plan(dfa.initial) == SubTask(
        next="pi1", unsafe=frozenset({"pi4"}), candidates=CONES, distance=2
    )


def test_an_uncertain_cone_is_replaced_by_another(example: tuple[Dfa, SymbolicPlanner]) -> None:
    dfa, planner = example
    task = planner.plan(dfa.initial, frozenset({"pi1"}))
    assert (task.next, task.candidates, task.unsafe) == ("pi2", ("pi2", "pi3"), {"pi4"})


def test_with_every_cone_uncertain_there_is_nothing_to_propose(
    example: tuple[Dfa, SymbolicPlanner],
) -> None:
    dfa, planner = example
    task = planner.plan(dfa.initial, frozenset(CONES))
    assert (task.next, task.candidates, task.distance) == (None, (), None)


def test_after_a_cone_the_hydrant_is_next(example: tuple[Dfa, SymbolicPlanner]) -> None:
    dfa, planner = example
    after = dfa.step(dfa.initial, frozenset({"pi2"}))
    assert planner.plan(after) == SubTask("pi4", frozenset(), ("pi4",), 1)
    done = dfa.step(after, frozenset({"pi4"}))
    assert dfa.is_accepting(done)
    assert planner.plan(done) == SubTask(None, frozenset(), (), 0)


def test_in_a_dead_end_every_atom_is_unsafe_and_nothing_is_proposed(
    example: tuple[Dfa, SymbolicPlanner],
) -> None:
    dfa, planner = example
    dead = dfa.step(dfa.initial, frozenset({"pi4"}))
    assert planner.plan(dead) == SubTask(None, frozenset(dfa.aps), (), None)


def test_a_strict_sequence_forbids_the_later_steps() -> None:
    dfa = build_dfa(formula(sequence(3)))
    task = SymbolicPlanner(dfa).plan(dfa.initial)
    assert (task.next, task.unsafe, task.distance) == ("pi1", {"pi2", "pi3"}, 3)


def test_waiting_is_not_progress() -> None:
    """In ``a U b`` the empty letter kills the mission, but only atoms can be unsafe."""
    dfa = build_dfa(formula("a U b"))
    assert SymbolicPlanner(dfa).plan(dfa.initial) == SubTask("b", frozenset(), ("b",), 1)


def test_answers_are_computed_once_per_unc_set(example: tuple[Dfa, SymbolicPlanner]) -> None:
    dfa, planner = example
    assert planner.plan(dfa.initial, frozenset({"pi3"})) is planner.plan(
        dfa.initial, frozenset({"pi3"})
    )


def test_an_unknown_state_is_a_key_error(example: tuple[Dfa, SymbolicPlanner]) -> None:
    _, planner = example
    with pytest.raises(KeyError):
        planner.plan("99")


@settings(max_examples=150, deadline=None)
@given(COSAFE, st.data())
def test_the_answer_is_the_shortest_single_atom_path(f: Formula, data: st.DataObject) -> None:
    dfa = build_dfa(f)
    planner = SymbolicPlanner(dfa)
    unc = frozenset(data.draw(st.sets(st.sampled_from(dfa.aps))) if dfa.aps else ())
    single = nx.DiGraph()
    single.add_nodes_from(dfa.states)
    for state in dfa.states:
        for atom in set(dfa.aps) - unc:
            single.add_edge(state, dfa.step(state, frozenset({atom})))
    for state in dfa.states:
        task = planner.plan(state, unc)
        lengths = [
            nx.shortest_path_length(single, state, goal)
            for goal in dfa.accepting
            if nx.has_path(single, state, goal)
        ]
        assert task.distance == (min(lengths) if lengths else None)
        after = {atom: dfa.step(state, frozenset({atom})) for atom in dfa.aps}
        if task.distance:
            assert task.candidates == tuple(
                atom
                for atom in dfa.aps
                if atom not in unc and planner.plan(after[atom], unc).distance == task.distance - 1
            )
        assert task.next == (task.candidates[0] if task.candidates else None)
        assert task.unsafe == {
            atom
            for atom in dfa.aps
            if not any(nx.has_path(dfa.graph, after[atom], goal) for goal in dfa.accepting)
        }
