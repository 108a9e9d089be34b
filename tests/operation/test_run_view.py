"""Folding a run's events into what the screen shows, checked on every prefix of real runs."""

from __future__ import annotations

from functools import reduce
from pathlib import Path

import pytest
from hypothesis import given
from hypothesis import strategies as st

from core.calibration import CalibrationFile
from core.events import (
    ActionBlocked,
    ActionExecuted,
    DfaTransition,
    Event,
    HelpRequested,
    SubtaskAssigned,
    UncReason,
)
from core.help import HelpAnswer, HelpProvider, HelpRequest, NoHelp
from core.operation.run_view import RunView, advance, mission_step
from core.runner import Run
from core.session import build_setup
from tests.tui.console import APPLE, APPLE_TASK, LOST, TORN, session

COKE_TASK = "Deliver Coke can 2 to location A"
COKE = [["go to the table"], ["pick up Coke can 2"], ["go to location A"], ["put down"]]


class Halts(HelpProvider):
    """Halts at every help request."""

    name = "halts"

    def answer(self, request: HelpRequest) -> HelpAnswer:
        return HelpAnswer(None, self.name, 0.0)


def _events(
    folder: Path, script: dict[str, list[list[str]]], mission: str, helper: HelpProvider
) -> list[Event]:
    folder.mkdir()
    made = session(folder, script, mission)
    assert made.config.calibration is not None
    calibration = CalibrationFile.read(made.config.calibration)
    setup = build_setup(made.config, made.scorer, helper, calibration)
    return list(Run(setup).heracles())


@pytest.fixture(scope="module")
def runs(tmp_path_factory: pytest.TempPathFactory) -> list[list[Event]]:
    folder = tmp_path_factory.mktemp("runs")
    return [
        _events(folder / "a", {APPLE_TASK: TORN + APPLE[1:]}, "apple_to_A", NoHelp()),
        _events(folder / "b", {COKE_TASK: LOST + COKE}, "coke_before_apple", Halts()),
    ]


def _fold(events: list[Event]) -> RunView:
    return reduce(advance, events, RunView(dfa_state="0"))


def test_a_whole_run_folds_to_its_plan_and_end(runs: list[list[Event]]) -> None:
    view = _fold(runs[0])
    assert view.end is not None and view.end == runs[0][-1]
    assert [s.text for s in view.plan][:4] == ["go to the counter", *[s[0] for s in APPLE[1:]]]
    assert view.help is None and view.events == len(runs[0])


@given(data=st.data())
def test_every_prefix_shows_what_happened_so_far(
    runs: list[list[Event]], data: st.DataObject
) -> None:
    events = data.draw(st.sampled_from(runs))
    prefix = events[: data.draw(st.integers(0, len(events)))]
    view = _fold(prefix)
    steps = [e for e in prefix if isinstance(e, ActionExecuted | ActionBlocked)]
    assert [s.text for s in view.plan] == [e.text for e in steps]
    moves = [e for e in prefix if isinstance(e, DfaTransition)]
    assigned = [e for e in prefix if isinstance(e, SubtaskAssigned)]
    if moves and (not assigned or prefix.index(moves[-1]) > prefix.index(assigned[-1])):
        assert view.dfa_state == moves[-1].target
    elif assigned:
        assert view.dfa_state == assigned[-1].dfa_state
    completed = frozenset().union(*(e.completed for e in steps if isinstance(e, ActionExecuted)))
    assert view.completed == completed
    assert set(view.done_order) == completed and len(view.done_order) == len(completed)
    executed = [e for e in steps if isinstance(e, ActionExecuted)]
    # One step counter: the plan numbers its steps as the events of each step name it.
    assert [s.t for s in view.plan] == [mission_step(e) for e in steps]
    if prefix and view.end is None:
        assert view.step_under_way == len(executed) + 1
        deciding = [e for e in prefix if not isinstance(e, ActionExecuted | DfaTransition)]
        if deciding and prefix[-1] is deciding[-1]:
            assert mission_step(prefix[-1]) == view.step_under_way
    waiting = bool(prefix) and isinstance(prefix[-1], HelpRequested)
    assert (view.help is not None) == waiting


def test_a_halt_shows_in_sigma_unc_until_it_leaves(runs: list[list[Event]]) -> None:
    view = _fold(runs[1])
    assert view.unc == (("pi2", UncReason.HALT),)
    assert view.end is not None and not view.end.success


def test_done_lists_the_predicates_in_the_order_they_were_made_true() -> None:
    view = RunView(dfa_state="0")
    for t, done in enumerate(({"pi1"}, set(), {"pi4", "pi2"}, {"pi1"}), start=1):
        view = advance(view, ActionExecuted(t, 0, 0, "put down", "", frozenset(done)))
    assert view.done_order == ("pi1", "pi2", "pi4")
