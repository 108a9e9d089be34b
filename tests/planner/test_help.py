"""Help providers: the oracle and the expert know the ground truth, none takes the top,
replay repeats."""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path

import pytest

from core.errors import UserError
from core.events import HelpReason
from core.help import ExpertHelp, HelpAnswer, HelpRequest, NoHelp, OracleHelp, ReplayHelp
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


def _oracle(scenario: Scenario, mission: str, kind: type[OracleHelp] = OracleHelp) -> OracleHelp:
    return kind(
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


@pytest.mark.parametrize("members", [[], ["go to the table"], ["go to the table", "put down"]])
def test_the_expert_answers_the_truth_from_outside_a_set_that_misses_it(
    kitchen: Scenario, members: list[str]
) -> None:
    """Where the oracle halts (an empty set, or one without the truth), the expert, who sees
    every decision, answers with the ground truth."""
    request = _request(kitchen, initial_state(kitchen), members)
    assert _oracle(kitchen, "water_bottle_to_B").answer(request).halted
    answer = _oracle(kitchen, "water_bottle_to_B", ExpertHelp).answer(request)
    assert request.options[answer.decision or 0] == "go to the fridge"
    assert answer.who == "expert"


def test_the_expert_answers_as_the_oracle_when_the_set_holds_the_truth(kitchen: Scenario) -> None:
    request = _request(
        kitchen, initial_state(kitchen), ["go to the table", "remain idle"], completed=True
    )
    oracle = _oracle(kitchen, "apple_to_A")
    expert = _oracle(kitchen, "apple_to_A", ExpertHelp)
    assert expert.answer(request).decision == oracle.answer(request).decision is not None


def test_the_expert_halts_only_when_no_decision_is_correct(
    kitchen: Scenario, city: Scenario
) -> None:
    expert = _oracle(kitchen, "water_bottle_to_B", ExpertHelp)
    too_late = _request(kitchen, initial_state(kitchen), [], remaining=3)
    assert expert.answer(too_late).halted
    boxed_in = _request(city, initial_state(city), [])  # pi1: cone 1 is boxed in by the cars
    assert _oracle(city, "example_1", ExpertHelp).answer(boxed_in).halted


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


def test_replay_accepts_an_expert_answer_from_outside_the_set(kitchen: Scenario) -> None:
    """The expert sees every decision, so its recorded answer need not be in the set."""
    request = _request(kitchen, initial_state(kitchen), ["go to the table", "go to the shelf"])
    fridge = request.options.index("go to the fridge")
    expert = HelpAnswer(fridge, "expert", 0.0)
    assert ReplayHelp([expert]).answer(request) == expert
    with pytest.raises(UserError, match="not in this run's prediction set"):
        ReplayHelp([HelpAnswer(fridge, "oracle", 0.0)]).answer(request)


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
