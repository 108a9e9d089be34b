"""The DFA agrees with Spot: same good prefixes, same number of states.

Spot's minimal weak DBA (``minimize_wdba``) of a co-safe formula, completed with a rejecting
sink, has one state per residual language ``u^-1 L``. For a co-safe ``L`` these are in
bijection with the residuals of its good prefixes (``L`` is its good prefixes followed by any
word), so the good-prefix quotient of Spot's automaton (good states: the complement is empty
from them) must have exactly as many states as our minimal DFA.
"""

from __future__ import annotations

from functools import cache

import pytest
import spot
from hypothesis import given, settings
from hypothesis import strategies as st

from core.ltl.cosafe import NotCoSafeError
from core.ltl.dfa import Dfa, build_dfa
from core.ltl.examples import SHAPES
from core.ltl.parser import parse
from tests.ltl.automata import classes, dfa_machine, equivalent, letters
from tests.ltl.spot_bridge import SpotGoodPrefixes
from tests.ltl.spot_convert import from_spot

PAPER = [shape.formula for shape in SHAPES]


def _random_cosafe(count: int) -> list[str]:
    """Random syntactic guarantee formulas over three atoms that our co-safe check accepts."""
    found: list[str] = []
    for f in spot.randltl(["a", "b", "c"], seed=7, tree_size=(4, 18)):
        if not f.is_syntactic_guarantee():
            continue
        try:
            build_dfa(from_spot(f))
        except NotCoSafeError:
            continue
        found.append(str(f))
        if len(found) == count:
            return found
    raise AssertionError("unreachable: randltl is unbounded")


RANDOM = _random_cosafe(150)


@cache
def _pair(text: str) -> tuple[Dfa, SpotGoodPrefixes]:
    return build_dfa(parse(text)), SpotGoodPrefixes(spot.formula(text))


def _reachable(spot_dfa: SpotGoodPrefixes, alphabet: list[frozenset[str]]) -> list[int]:
    seen = [spot_dfa.initial]
    for state in seen:
        for letter in alphabet:
            target = spot_dfa.step(state, letter)
            if target not in seen:
                seen.append(target)
    return seen


@pytest.mark.parametrize("text", PAPER + RANDOM)
def test_same_good_prefixes_and_same_size(text: str) -> None:
    dfa, spot_dfa = _pair(text)
    alphabet = letters(dfa.aps)
    spot_machine = (spot_dfa.step, spot_dfa.accepting, spot_dfa.initial)
    assert equivalent(dfa_machine(dfa), spot_machine, alphabet)
    quotient = classes(_reachable(spot_dfa, alphabet), spot_dfa.step, spot_dfa.accepting, alphabet)
    assert len(dfa.states) == quotient


@settings(max_examples=200, deadline=None)
@given(data=st.data())
def test_random_traces_end_in_the_same_verdict(data: st.DataObject) -> None:
    text = data.draw(st.sampled_from(PAPER + RANDOM))
    dfa, spot_dfa = _pair(text)
    alphabet = letters(dfa.aps)
    trace = data.draw(st.lists(st.sampled_from(alphabet), max_size=12))
    state = spot_dfa.initial
    for letter in trace:
        state = spot_dfa.step(state, letter)
    assert dfa.is_accepting(dfa.run(trace)) == spot_dfa.accepting(state)


def test_the_random_sample_is_varied() -> None:
    sizes = {len(_pair(text)[0].states) for text in RANDOM}
    assert len(RANDOM) == 150
    assert max(sizes) >= 5
