"""The planner registry: every planner is described once, and nobody else tests its name."""

from __future__ import annotations

import ast
from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path

import pytest

from core.choices import HelpPolicy
from core.conformal import Calibration
from core.errors import UserError
from core.events import HelpRequested, MissionEnded, PredictionSetFormed, Scored
from core.llm.score import Score
from core.planners import GENERATIVE, PLANNERS, calibrated_in, look, planner, register
from core.planners.registry import _SCORING, Look, ScoringPlanner, WithoutHelp
from core.prompt.style import PromptStyle
from core.scenario.loader import load
from core.session import (
    RunConfig,
    automatic_helper,
    build_setup,
    planned_events,
    session_header,
)
from core.set_rules import FormedSet
from tests.planner.scripted import ScriptedBackend

ROOT = Path(__file__).parents[2]
REGISTRY = ROOT / "core" / "planners"


def test_every_planner_is_in_the_registry_with_what_it_needs() -> None:
    assert list(PLANNERS) == ["heracles", "saycan", "knowno"]
    assert list(GENERATIVE) == ["cmas", "progprompt"]
    heracles, knowno, saycan = (planner(n) for n in ("heracles", "knowno", "saycan"))
    assert heracles.prompts == "heracles" and heracles.subtask_prompts
    assert heracles.conformal and heracles.asks
    assert knowno.prompts == "knowno" and knowno.conformal and knowno.asks
    assert saycan.prompts == "knowno" and not saycan.conformal and not saycan.asks


def test_a_calibration_s_prompt_style_names_the_planner_that_calibrated_it(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    assert calibrated_in(PromptStyle.SUBTASKS).name == "heracles"
    assert calibrated_in(PromptStyle.MISSION).name == "knowno", "SayCan needs no calibration"
    monkeypatch.delitem(_SCORING, "knowno")
    with pytest.raises(UserError, match="No registered planner calibrates with 'knowno' prompts"):
        calibrated_in(PromptStyle.MISSION)


def test_the_bench_names_every_planner_and_its_variant_without_help() -> None:
    assert look("heracles") == Look("HERACLEs", "#1f77b4")
    assert look("heracles_no_cp").label == "HERACLEs (no CP)"
    assert look("knowno_no_help") == Look("KnowNo (no help)", "#d62728", "//")
    assert look("cmas").label == "CMAS (N = 1)"
    with pytest.raises(KeyError, match="random"):
        look("random")


def test_an_unknown_planner_is_refused_with_the_known_ones() -> None:
    with pytest.raises(UserError, match="no planner called 'random'; choose one of heracles"):
        planner("random")
    with pytest.raises(UserError, match="cmas"):
        planner("cmas")  # a generative planner does not run in the step loop


def test_a_name_is_registered_once() -> None:
    with pytest.raises(ValueError, match="'saycan' is registered already"):
        register(PLANNERS["saycan"])


@dataclass(frozen=True, slots=True)
class TwoBest:
    """A toy set rule: the two top-scored decisions, so that every step is unsure."""

    @property
    def calibrated(self) -> bool:
        return False

    def form(self, score: Score, calibration: Calibration | None) -> FormedSet:
        ranked = sorted(range(len(score.options)), key=lambda i: -score.probabilities[i])
        return FormedSet(tuple(sorted(ranked[:2])), 0.0)


TOY = ScoringPlanner(
    name="toy",
    look=Look("Toy", "#000000"),
    prompts="knowno",
    loop=lambda run: run.whole_mission(),
    sets=TwoBest(),
    asks=True,
    without_help=WithoutHelp("toy", Look("Toy", "#000000"), sets=False),
)


@pytest.fixture
def toy() -> Iterator[ScoringPlanner]:
    register(TOY)
    try:
        yield TOY
    finally:
        del _SCORING[TOY.name]  # the registry has no unregistering: put it back as it was


def test_a_planner_registered_in_one_place_runs_a_mission(toy: ScoringPlanner) -> None:
    kitchen = load("kitchen")
    mission = kitchen.mission("a_can_then_the_apple")
    config = RunConfig(kitchen, mission, planner=toy.name, padded=False)
    helper = automatic_helper(HelpPolicy.EXPERT, kitchen, mission, toy.name)
    assert helper is not None
    setup = build_setup(config, ScriptedBackend({}), helper, None)
    events = list(planned_events(config, setup))
    sets = [e.members for e in events if isinstance(e, PredictionSetFormed)]
    asked = [e for e in events if isinstance(e, HelpRequested)]
    assert sets and all(len(members) == 2 for members in sets), "its own set rule"
    assert len(asked) == len(sets) == sum(isinstance(e, Scored) for e in events)
    ended = events[-1]
    assert isinstance(ended, MissionEnded) and ended.success, "the expert answered each step"
    assert ended.help_requests == len(asked)
    assert session_header(config, setup, None).planner == "toy", "its log can name it"


def _is_planner_name(node: ast.expr) -> bool:
    return isinstance(node, ast.Constant) and node.value in {*PLANNERS, *GENERATIVE}


def _planner_name_tests(source: str) -> list[str]:
    """Comparisons of something named like a planner with a planner's name in ``source``."""
    found = []
    for node in ast.walk(ast.parse(source)):
        if isinstance(node, ast.Compare):
            sides = [node.left, *node.comparators]
            named = [side for side in sides if not _is_planner_name(side)]
            if len(named) < len(sides) and any("planner" in ast.unparse(n).lower() for n in named):
                found.append(f"line {node.lineno}: {ast.unparse(node)}")
    return found


def test_the_check_finds_a_planner_name_test() -> None:
    assert _planner_name_tests('x = 1 if config.planner == "saycan" else 2') != []
    assert _planner_name_tests('ok = planner.name == "cmas"') != []
    assert _planner_name_tests('ok = method == "heracles"') == [], "a prompt style is no planner"


def test_no_code_outside_the_registry_tests_a_planner_name() -> None:
    sources = [
        p
        for package in ("core", "heracles_tui", "heracles_bench")
        for p in sorted((ROOT / package).rglob("*.py"))
        if REGISTRY not in p.parents
    ]
    assert sources, "the packages were found"
    hits = [
        f"{path.relative_to(ROOT)} {hit}"
        for path in sources
        for hit in _planner_name_tests(path.read_text(encoding="utf-8"))
    ]
    assert hits == []
