"""Help providers: the oracle knows the ground truth, none takes the top, replay repeats."""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path

import pytest

from core.errors import UserError
from core.events import HelpReason
from core.help import HelpAnswer, HelpRequest, NoHelp, OracleHelp, ReplayHelp
from core.scenario.loader import load
from core.scenario.model import Scenario
from core.truth.executor import SymbolicExecutor
from core.world.decisions import by_text, decisions
from core.world.outcome import Blocked, Done
from core.world.state import SymbolicState, initial_state

SCENARIOS = Path(__file__).parents[2] / "scenarios"


@pytest.fixture(scope="module")
def kitchen() -> Scenario:
    return load(SCENARIOS / "kitchen.yaml")


@pytest.fixture(scope="module")
def city() -> Scenario:
    return load(SCENARIOS / "city.yaml")


def _request(
    scenario: Scenario,
    state: SymbolicState,
    members: list[str],
    *,
    subtask: str = "pi1",
    completed: bool = False,
    remaining: int = 7,
) -> HelpRequest:
    options = decisions(scenario)
    index = {d.text: i for i, d in enumerate(options)}
    return HelpRequest(
        subtask=subtask,
        subtask_text="",
        unsafe=frozenset(),
        k=0,
        options=tuple(d.text for d in options),
        probabilities=tuple(1 / len(options) for _ in options),
        members=tuple(index[m] for m in members),
        reason=HelpReason.AMBIGUOUS,
        state=state,
        remaining_steps=remaining,
        completed=completed,
    )


def _oracle(scenario: Scenario, mission: str) -> OracleHelp:
    return OracleHelp(
        scenario,
        dict(scenario.mission(mission).predicates),
        decisions(scenario),
        SymbolicExecutor(scenario).unreachable,
    )


def test_oracle_picks_the_ground_truth_when_it_is_in_the_set(kitchen: Scenario) -> None:
    oracle = _oracle(kitchen, "water_bottle_to_B")
    request = _request(kitchen, initial_state(kitchen), ["go to the table", "go to the fridge"])
    answer = oracle.answer(request)
    assert request.options[answer.decision or 0] == "go to the fridge"
    assert answer.who == "oracle"


def test_oracle_halts_when_the_set_misses_the_ground_truth(kitchen: Scenario) -> None:
    oracle = _oracle(kitchen, "water_bottle_to_B")
    answer = oracle.answer(_request(kitchen, initial_state(kitchen), ["go to the table"]))
    assert answer.halted


def test_oracle_halts_when_too_few_steps_are_left(kitchen: Scenario) -> None:
    oracle = _oracle(kitchen, "water_bottle_to_B")
    request = _request(kitchen, initial_state(kitchen), ["go to the fridge"], remaining=3)
    assert oracle.answer(request).halted


def test_oracle_idles_once_the_subtask_is_complete(kitchen: Scenario) -> None:
    oracle = _oracle(kitchen, "apple_to_A")
    request = _request(
        kitchen, initial_state(kitchen), ["go to the table", "remain idle"], completed=True
    )
    assert request.options[oracle.answer(request).decision or 0] == "remain idle"


def test_oracle_never_sends_the_robot_where_the_true_map_blocks(city: Scenario) -> None:
    oracle = _oracle(city, "example_1")
    request = _request(city, initial_state(city), ["go to location C", "go to location B"])
    assert oracle.correct(request) == frozenset()  # pi1: cone 1 is boxed in by the cars
    request = _request(
        city, initial_state(city), ["go to location C", "go to location B"], subtask="pi3"
    )
    assert request.options[oracle.answer(request).decision or 0] == "go to location B"


def test_no_help_takes_the_top_score_even_from_an_empty_set(kitchen: Scenario) -> None:
    request = _request(kitchen, initial_state(kitchen), [])
    probabilities = [0.01] * len(request.options)
    probabilities[3] = 1 - 0.01 * (len(probabilities) - 1)
    answer = NoHelp().answer(replace(request, probabilities=tuple(probabilities)))
    assert answer.decision == 3


def test_replay_repeats_answers_and_refuses_a_mismatch(kitchen: Scenario) -> None:
    request = _request(kitchen, initial_state(kitchen), ["go to the table", "go to the fridge"])
    recorded = [HelpAnswer(request.members[1], "operator", 2.5), HelpAnswer(None, "operator", 1.0)]
    replay = ReplayHelp(recorded)
    assert replay.answer(request) == recorded[0]
    assert replay.answer(request).halted
    with pytest.raises(UserError, match="no more recorded help answers"):
        replay.answer(request)
    wrong = ReplayHelp([HelpAnswer(0, "operator", 1.0)])
    with pytest.raises(UserError, match="not in this run's prediction set"):
        wrong.answer(request)


def test_symbolic_executor_blocks_unreachable_places_and_reports_failures(
    city: Scenario, kitchen: Scenario
) -> None:
    executor = SymbolicExecutor(city)
    assert executor.unreachable == frozenset({"location_C"})
    outcome = executor.execute(by_text(city, "go to location C"))
    assert isinstance(outcome, Blocked) and "No path leads to location C" in outcome.reason
    assert executor.state == initial_state(city)
    kitchen_executor = SymbolicExecutor(kitchen)
    tried = kitchen_executor.execute(by_text(kitchen, "pick up the pen"))
    assert isinstance(tried, Done) and tried.state == initial_state(kitchen)
    assert "go there first" in tried.perception
    moved = kitchen_executor.execute(by_text(kitchen, "go to the fridge"))
    assert isinstance(moved, Done) and moved.perception == "The fridge is closed."
    assert kitchen_executor.state.robot == "by_fridge"
