"""Algorithm 1 end to end on the symbolic world, with a scripted LLM and the oracle."""

from __future__ import annotations

from pathlib import Path

import pytest

from core.conformal import Calibration
from core.events import (
    ActionBlocked,
    ActionExecuted,
    DfaTransition,
    Event,
    HelpAnswered,
    HelpReason,
    HelpRequested,
    MissionEnded,
    PromptBuilt,
    SubtaskAssigned,
    UncChanged,
    UncReason,
)
from core.grounding import ground_mission
from core.help import ExpertHelp, HelpAnswer, HelpProvider, HelpRequest, NoHelp, OracleHelp
from core.ltl.natural import to_english
from core.ltl.parser import parse
from core.prompt.builder import PromptBuilder, load_templates, option_text
from core.runner import Run, Setup
from core.scenario.loader import load
from core.scenario.model import Predicate, Scenario
from core.truth.executor import SymbolicExecutor
from core.world.decisions import by_text, decisions
from tests.planner.scripted import Script, ScriptedBackend

SCENARIOS = Path(__file__).parents[2] / "scenarios"
CALIBRATED = Calibration(alpha=0.1, nonconformity=(0.7,), q_bar=0.7)
"""Threshold 0.3: a confident option (p ~ 0.97) stands alone, two torn ones both enter."""


@pytest.fixture(scope="module")
def city() -> Scenario:
    return load(SCENARIOS / "city.yaml")


@pytest.fixture(scope="module")
def kitchen() -> Scenario:
    return load(SCENARIOS / "kitchen.yaml")


def _run(
    scenario: Scenario,
    formula: str,
    predicates: dict[str, Predicate],
    script: Script,
    *,
    helper: HelpProvider | None = None,
    calibration: Calibration | None = CALIBRATED,
    whole: bool = False,
    padded: bool = True,
) -> list[Event]:
    options = decisions(scenario)
    executor = SymbolicExecutor(scenario)
    setup = Setup(
        mission=ground_mission(scenario, formula, predicates),
        options=options,
        option_texts=tuple(option_text(d) for d in options),
        executor=executor,
        prompter=PromptBuilder(scenario, options, load_templates()),
        scorer=ScriptedBackend(script),
        helper=helper or OracleHelp(scenario, predicates, options, executor.unreachable),
        calibration=calibration,
        padded=padded,
    )
    run = Run(setup)
    return list(run.whole_mission() if whole else run.heracles())


def _of(events: list[Event], kind: type) -> list:
    return [e for e in events if isinstance(e, kind)]


CONE_3 = [["go to location B"], ["pick up traffic cone 3"], ["go to location A"], ["put down"]]
HYDRANT_1 = [["go to location D"], ["pick up fire hydrant 1"], ["go to location B"], ["put down"]]


def test_paper_example_blocked_cones_go_to_sigma_unc_and_cone_3_rescues(city: Scenario) -> None:
    mission = city.mission("example_1")
    script = {
        "Deliver traffic cone 1 to location A": [["go to location C"]],
        "Deliver traffic cone 2 to location A": [["go to location C"]],
        "Deliver traffic cone 3 to location A": CONE_3,
        "Deliver fire hydrant 1 to location B": HYDRANT_1,
    }
    events = _run(city, mission.formula, dict(mission.predicates), script)
    assert [e.next for e in _of(events, SubtaskAssigned)] == ["pi1", "pi2", "pi3", "pi4"]
    assert _of(events, SubtaskAssigned)[0].unsafe == frozenset({"pi4"})
    assert [e.text for e in _of(events, ActionBlocked)] == ["go to location C"] * 2
    assert [(e.atom, e.reason, e.added) for e in _of(events, UncChanged)] == [
        ("pi1", UncReason.BLOCKED, True),
        ("pi2", UncReason.BLOCKED, True),
    ]
    executed = [e.text for e in _of(events, ActionExecuted)]
    assert (
        executed
        == [s[0] for s in CONE_3]
        + ["remain idle"] * 3
        + [s[0] for s in HYDRANT_1]
        + ["remain idle"] * 3
    )
    assert _of(events, HelpRequested) == []
    end = events[-1]
    assert isinstance(end, MissionEnded) and end.success and end.steps == 14


def test_finishing_at_the_goal_ends_each_subtask_and_the_mission_without_idling(
    city: Scenario,
) -> None:
    mission = city.mission("example_1")
    script = {
        "Deliver traffic cone 1 to location A": [["go to location C"]],
        "Deliver traffic cone 2 to location A": [["go to location C"]],
        "Deliver traffic cone 3 to location A": CONE_3,
        "Deliver fire hydrant 1 to location B": HYDRANT_1,
    }
    events = _run(city, mission.formula, dict(mission.predicates), script, padded=False)
    executed = [e.text for e in _of(events, ActionExecuted)]
    assert executed == [s[0] for s in CONE_3] + [s[0] for s in HYDRANT_1]
    assert [e.next for e in _of(events, SubtaskAssigned)] == ["pi1", "pi2", "pi3", "pi4"]
    end = events[-1]
    assert isinstance(end, MissionEnded) and end.success and end.steps == 8


def test_halted_subtask_leaves_sigma_unc_after_another_completes(kitchen: Scenario) -> None:
    predicates = dict(kitchen.mission("coke_before_apple").predicates)
    apple = [["go to the table"], ["pick up the apple"], ["go to location A"], ["put down"]]
    coke = [["go to the table"], ["pick up Coke can 2"], ["go to location A"], ["put down"]]
    torn = [["go to the shelf", "go to the counter"]]  # the ground truth is not among them
    script = {
        "Deliver the apple to location A": torn + apple,
        "Deliver Coke can 2 to location A": coke,
    }
    events = _run(kitchen, "F pi1 & F pi2", predicates, script)
    assert [e.next for e in _of(events, SubtaskAssigned)] == ["pi1", "pi2", "pi1"]
    assert [e.decision for e in _of(events, HelpAnswered)] == [None]
    assert [(e.atom, e.reason, e.added) for e in _of(events, UncChanged)] == [
        ("pi1", UncReason.HALT, True),
        ("pi1", UncReason.HALT, False),
    ]
    end = events[-1]
    assert isinstance(end, MissionEnded) and end.success and end.help_requests == 1


class _Halting(HelpProvider):
    """Halts every request, keeping the requests."""

    name = "operator"

    def __init__(self) -> None:
        self.requests: list[HelpRequest] = []

    def answer(self, request: HelpRequest) -> HelpAnswer:
        self.requests.append(request)
        return HelpAnswer(None, self.name, 0.0)


def test_a_request_says_whether_a_halt_leaves_another_subtask(kitchen: Scenario) -> None:
    predicates = dict(kitchen.mission("coke_before_apple").predicates)
    torn = [["go to the shelf", "go to the counter"]]
    script = {"Deliver the apple to location A": torn, "Deliver Coke can 2 to location A": torn}
    either = _Halting()
    _run(kitchen, "F pi1 & F pi2", predicates, script, helper=either)
    # Halting pi1 leaves pi2; with both halted, halting pi2 leaves nothing.
    assert [(r.subtask, r.halt_ends_mission) for r in either.requests] == [
        ("pi1", False),
        ("pi2", True),
    ]
    ordered = _Halting()
    _run(kitchen, "F pi1 & (!pi1 U pi2)", predicates, script, helper=ordered)
    assert [(r.subtask, r.halt_ends_mission) for r in ordered.requests] == [("pi2", True)]
    formula, predicates, english = _knowno_mission(kitchen)
    whole = _Halting()
    _run(kitchen, formula, predicates, {english: torn}, helper=whole, whole=True)
    assert [r.halt_ends_mission for r in whole.requests] == [True]


def test_oracle_help_picks_the_ground_truth_from_a_torn_set(kitchen: Scenario) -> None:
    mission = kitchen.mission("water_bottle_to_B")
    script = {
        "Deliver the water bottle to location B": [
            ["go to the fridge", "go to location B"],
            ["open the fridge"],
            ["pick up the water bottle"],
            ["go to location B"],
            ["put down"],
        ]
    }
    events = _run(kitchen, mission.formula, dict(mission.predicates), script)
    answers = _of(events, HelpAnswered)
    assert len(answers) == 1 and answers[0].who == "oracle"
    assert _of(events, ActionExecuted)[0].text == "go to the fridge"
    assert events[-1].success  # type: ignore[attr-defined]


def test_no_subtask_left_is_a_failure_that_says_why(city: Scenario) -> None:
    mission = city.mission("example_1")
    script = {f"Deliver traffic cone {i} to location A": [["go to location C"]] for i in (1, 2)} | {
        "Deliver traffic cone 3 to location A": [["go to the depot", "go to location D"]]
    }
    events = _run(city, mission.formula, dict(mission.predicates), script)
    end = events[-1]
    assert isinstance(end, MissionEnded) and not end.success
    assert "Sigma_unc holds pi1 (blocked), pi2 (blocked), pi3 (halt)" in end.reason


def test_completing_an_unsafe_predicate_fails_at_once(kitchen: Scenario) -> None:
    predicates = dict(kitchen.mission("coke_before_apple").predicates)
    apple = [["go to the table"], ["pick up the apple"], ["go to location A"], ["put down"]]
    events = _run(
        kitchen,
        "F pi1 & (!pi1 U pi2)",
        predicates,
        {"Deliver Coke can 2 to location A": apple},
        helper=NoHelp(),
        calibration=None,
    )
    end = events[-1]
    assert isinstance(end, MissionEnded) and not end.success
    assert "made the mission impossible" in end.reason and end.steps == 4


def test_a_subtask_without_progress_in_t_steps_fails(kitchen: Scenario) -> None:
    mission = kitchen.mission("apple_to_A")
    events = _run(
        kitchen, mission.formula, dict(mission.predicates), {}, helper=NoHelp(), calibration=None
    )
    end = events[-1]
    assert isinstance(end, MissionEnded) and not end.success and end.steps == 7
    assert "not accomplished in 7 steps" in end.reason


def test_whole_mission_baseline_runs_on_the_english_mission(kitchen: Scenario) -> None:
    predicates = dict(kitchen.mission("coke_before_apple").predicates)
    english = to_english(parse("F pi1 & (!pi1 U pi2)"), {n: p.text for n, p in predicates.items()})
    coke = [["go to the table"], ["pick up Coke can 2"], ["go to location A"], ["put down"]]
    apple = [["go to the table"], ["pick up the apple"], ["go to location A"], ["put down"]]
    events = _run(
        kitchen,
        "F pi1 & (!pi1 U pi2)",
        predicates,
        {english.rstrip("."): coke + apple},
        helper=NoHelp(),
        calibration=None,
        whole=True,
    )
    assert _of(events, SubtaskAssigned) == []
    end = events[-1]
    assert isinstance(end, MissionEnded) and end.success and end.steps == 8


def _knowno_mission(kitchen: Scenario) -> tuple[str, dict[str, Predicate], str]:
    predicates = dict(kitchen.mission("coke_before_apple").predicates)
    formula = "F pi1 & (!pi1 U pi2)"
    english = to_english(parse(formula), {n: p.text for n, p in predicates.items()})
    return formula, predicates, english.rstrip(".")


COKE = [["go to the table"], ["pick up Coke can 2"], ["go to location A"], ["put down"]]
APPLE = [["go to the table"], ["pick up the apple"], ["go to location A"], ["put down"]]


def test_knowno_asks_when_the_set_is_not_one_decision_and_the_dfa_grades_the_plan(
    kitchen: Scenario,
) -> None:
    formula, predicates, english = _knowno_mission(kitchen)
    torn = [["go to the table", "go to the shelf"]]
    script = {english: torn + COKE[1:] + APPLE}
    events = _run(kitchen, formula, predicates, script, whole=True)
    assert _of(events, SubtaskAssigned) == []
    prompts = _of(events, PromptBuilt)
    tasks = [f"Task: {p.text}" for p in predicates.values()]
    assert all(f"Mission: {english}" in p.prompt for p in prompts)
    assert not any(task in p.prompt for p in prompts for task in tasks)
    asked = _of(events, HelpRequested)
    assert [(e.t, e.reason, len(e.members)) for e in asked] == [(0, HelpReason.AMBIGUOUS, 2)]
    assert [(e.who, e.decision) for e in _of(events, HelpAnswered)] == [
        ("oracle", _of(events, ActionExecuted)[0].decision)
    ]
    assert _of(events, ActionExecuted)[0].text == "go to the table"
    end = events[-1]
    assert isinstance(end, MissionEnded) and end.success and end.help_requests == 1
    assert end.steps == 8 and _of(events, DfaTransition)[-1].letter == frozenset({"pi1"})


def test_knowno_that_breaks_the_order_fails_by_the_dfa(kitchen: Scenario) -> None:
    formula, predicates, english = _knowno_mission(kitchen)
    events = _run(kitchen, formula, predicates, {english: APPLE + COKE}, whole=True)
    end = events[-1]
    assert isinstance(end, MissionEnded) and not end.success and end.steps == 4
    assert "made the mission impossible" in end.reason


def test_knowno_with_an_empty_set_asks_and_a_halt_ends_the_mission(kitchen: Scenario) -> None:
    formula, predicates, english = _knowno_mission(kitchen)
    events = _run(kitchen, formula, predicates, {english: [[]]}, whole=True)
    assert [(e.reason, e.members) for e in _of(events, HelpRequested)] == [(HelpReason.EMPTY, ())]
    assert [e.decision for e in _of(events, HelpAnswered)] == [None]
    assert _of(events, UncChanged) == []
    end = events[-1]
    assert isinstance(end, MissionEnded) and not end.success and end.steps == 0
    assert "halted and cannot go on" in end.reason


@pytest.mark.parametrize("unsure", [[], ["go to the shelf", "go to the counter"]])
def test_the_expert_rescues_a_mission_whose_set_misses_the_truth(
    kitchen: Scenario, unsure: list[str]
) -> None:
    """An empty set (or one of two wrong decisions) at the first step: the oracle halts and
    the one-sub-task mission fails; the expert answers "go to the table" from outside the
    set and the mission succeeds."""
    mission = kitchen.mission("apple_to_A")
    predicates = dict(mission.predicates)
    script = {"Deliver the apple to location A": [unsure, *APPLE[1:]]}
    options = decisions(kitchen)
    unreachable = SymbolicExecutor(kitchen).unreachable
    halted = _run(kitchen, mission.formula, predicates, script)
    end = halted[-1]
    assert isinstance(end, MissionEnded) and not end.success
    expert = ExpertHelp(kitchen, predicates, options, unreachable)
    events = _run(kitchen, mission.formula, predicates, script, helper=expert)
    (asked,) = _of(events, HelpRequested)
    assert set(asked.members) == {options.index(by_text(kitchen, t)) for t in unsure}
    (answered,) = _of(events, HelpAnswered)
    assert answered.who == "expert" and answered.decision not in asked.members
    assert [e.text for e in _of(events, ActionExecuted)][:4] == [a[0] for a in APPLE]
    end = events[-1]
    assert isinstance(end, MissionEnded) and end.success and end.help_requests == 1


def test_sigma_unc_drops_halts_but_keeps_blocks_once_a_subtask_completes(city: Scenario) -> None:
    mission = city.mission("example_1")
    script = {
        "Deliver traffic cone 1 to location A": [["go to location C"]],
        "Deliver traffic cone 2 to location A": [["go to the depot", "go to location D"]],
        "Deliver traffic cone 3 to location A": CONE_3,
        "Deliver fire hydrant 1 to location B": HYDRANT_1,
    }
    events = _run(city, mission.formula, dict(mission.predicates), script)
    assert [(e.atom, e.reason, e.added) for e in _of(events, UncChanged)] == [
        ("pi1", UncReason.BLOCKED, True),
        ("pi2", UncReason.HALT, True),
        ("pi2", UncReason.HALT, False),
    ]
    assert [e.next for e in _of(events, SubtaskAssigned)] == ["pi1", "pi2", "pi3", "pi4"]
    end = events[-1]
    assert isinstance(end, MissionEnded) and end.success
