"""Ground-truth prompts: padded to T as the paper's runs go, or cut at each sub-task's goal."""

from __future__ import annotations

from pathlib import Path

import pytest

from core.prompt.builder import PromptBuilder, load_templates
from core.prompt.walk import ground_truth_prompts
from core.scenario.loader import load
from core.scenario.model import Scenario
from core.world.decisions import decisions, idle

SCENARIOS = Path(__file__).parents[2] / "scenarios"


@pytest.fixture(scope="module")
def kitchen() -> Scenario:
    return load(SCENARIOS / "kitchen.yaml")


def _builder(scenario: Scenario) -> PromptBuilder:
    return PromptBuilder(scenario, decisions(scenario), load_templates())


def test_unpadded_subtask_plans_end_with_the_decision_that_completes_them(
    kitchen: Scenario,
) -> None:
    mission = kitchen.mission("coke_before_apple")
    padded = ground_truth_prompts(kitchen, mission, _builder(kitchen))
    cut = ground_truth_prompts(kitchen, mission, _builder(kitchen), padded=False)
    assert len(cut) == len(padded) == 2
    for long, short in zip(padded, cut, strict=True):
        assert short.prompt == long.prompt
        assert short.plan == long.plan[: len(short.plan)]
        assert short.plan[-1] != idle(kitchen)
        assert set(long.plan[len(short.plan) :]) == {idle(kitchen)}
        assert len(long.plan) > len(short.plan)
        assert short.appended == long.appended[: len(short.plan) - 1]
        assert len(short.appended) == len(short.plan) - 1


def test_the_whole_mission_prompt_is_the_same_either_way(kitchen: Scenario) -> None:
    mission = kitchen.mission("coke_before_apple")
    builder = _builder(kitchen)
    padded = ground_truth_prompts(kitchen, mission, builder, method="knowno")
    cut = ground_truth_prompts(kitchen, mission, builder, method="knowno", padded=False)
    assert cut == padded
    assert idle(kitchen) not in cut[0].plan
