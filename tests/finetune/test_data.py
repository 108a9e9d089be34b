"""Training walks with a slip: a refused decision, untrained, then the ground-truth plan; each
beside its clean twin."""

from __future__ import annotations

import random
from pathlib import Path

import pytest

from core import seeds
from core.finetune.data import TRAINING_PHRASINGS, Walk, slipped, training_walks, walk_of, walked
from core.finetune.recipe import Recipe
from core.finetune.split import mission_key
from core.prompt.builder import PromptBuilder, load_templates
from core.prompt.walk import PromptedPlan, ground_truth_prompts
from core.scenario.loader import load
from core.scenario.model import Scenario
from core.truth.distributions import sample
from core.world.decisions import decisions

SCENARIOS = Path(__file__).parents[2] / "scenarios"


@pytest.fixture(scope="module")
def kitchen() -> Scenario:
    return load(SCENARIOS / "kitchen.yaml")


def _plans(kitchen: Scenario, mission: str) -> tuple[PromptBuilder, PromptedPlan, PromptedPlan]:
    builder = PromptBuilder(kitchen, decisions(kitchen), load_templates())
    (padded,) = ground_truth_prompts(kitchen, kitchen.mission(mission), builder)
    (cut,) = ground_truth_prompts(kitchen, kitchen.mission(mission), builder, padded=False)
    return builder, padded, cut


def _slip(
    kitchen: Scenario,
    plans: tuple[PromptBuilder, PromptedPlan, PromptedPlan],
    *,
    seed: int,
    keep_padding: bool,
    slip_share: float,
    grab_share: float,
) -> tuple[PromptedPlan, int] | None:
    builder, padded, cut = plans
    return slipped(
        kitchen,
        builder,
        decisions(kitchen),
        padded,
        cut,
        rng=random.Random(seed),
        keep_padding=keep_padding,
        slip_share=slip_share,
        grab_share=grab_share,
    )


@pytest.mark.parametrize("keep_padding", [True, False])
def test_the_grab_slip_is_refused_untrained_and_the_plan_goes_on_after_it(
    kitchen: Scenario, keep_padding: bool
) -> None:
    plans = _plans(kitchen, "water_bottle_to_B")
    _, padded, cut = plans
    found = _slip(kitchen, plans, seed=0, keep_padding=keep_padding, slip_share=0.0, grab_share=1.0)
    assert found is not None
    plan, k = found
    texts = [d.text for d in plan.plan]
    truth = [d.text for d in cut.plan]
    assert texts[k] == "pick up the water bottle"
    assert texts[k + 1] == truth[k] == "open the fridge"
    assert texts[:k] + texts[k + 1 : len(truth) + 1] == truth
    assert len(texts) == (len(padded.plan) if keep_padding else len(cut.plan) + 1)
    assert plan.appended[k].startswith(
        " pick up the water bottle\n"
        "The water bottle is inside the fridge, which is closed; open it first.\n"
    )
    walk = walk_of(
        "kitchen",
        mission_key("kitchen", kitchen.mission("water_bottle_to_B")),
        "heracles",
        keep_padding,
        plan,
        untrained=k,
    )
    trained = [walk.text[start:end] for start, end in walk.targets]
    assert trained == [" " + t for i, t in enumerate(texts) if i != k]


def test_no_slip_is_drawn_at_zero_shares_or_without_a_step_to_spare(kitchen: Scenario) -> None:
    plans = _plans(kitchen, "water_bottle_to_B")
    builder, _, cut = plans
    assert _slip(kitchen, plans, seed=0, keep_padding=True, slip_share=0.0, grab_share=0.0) is None
    no_spare = (builder, cut, cut)
    tight = _slip(kitchen, no_spare, seed=0, keep_padding=True, slip_share=1.0, grab_share=1.0)
    assert tight is None


def test_any_slip_is_a_decision_the_world_refuses(kitchen: Scenario) -> None:
    plans = _plans(kitchen, "apple_to_A")
    _, _, cut = plans
    for seed in range(20):
        found = _slip(kitchen, plans, seed=seed, keep_padding=False, slip_share=1.0, grab_share=0.0)
        assert found is not None
        plan, k = found
        before = plan.appended[k - 1] if k else plan.prompt
        feedback = plan.appended[k].split("\n")[1]
        assert before.endswith(f"Step {k + 1}:")
        assert feedback.endswith(("first.", "down.", "at.")), feedback
        assert [d.text for i, d in enumerate(plan.plan) if i != k] == [d.text for d in cut.plan]


def test_every_slipped_walk_enters_beside_its_clean_walk() -> None:
    templates = load_templates(Path(__file__).parents[2] / "core" / "llm" / "adapted" / "templates")
    walks = training_walks(
        Recipe(walks=60, rooms=4, mission_share=0.0, slip_share=1.0, grab_share=1.0), templates
    )

    def prompt(walk: Walk) -> str:
        return walk.text[: walk.text.index("\nStep 1:")]

    def decisions_of(walk: Walk) -> int:
        return walk.text.count("\nStep ")

    slipped_walks = [w for w in walks if decisions_of(w) > len(w.targets)]
    clean = {(w.mission, prompt(w)) for w in walks if decisions_of(w) == len(w.targets)}
    assert len(slipped_walks) >= 10
    assert all(decisions_of(w) == len(w.targets) + 1 for w in slipped_walks)
    assert all((w.mission, prompt(w)) in clean for w in slipped_walks)


def test_sub_tasks_that_start_where_the_robot_stands_are_drawn_with_their_weight(
    kitchen: Scenario,
) -> None:
    builder = PromptBuilder(kitchen, decisions(kitchen), load_templates())
    mission = sample(
        kitchen, "hard", seeds.TRAINING.default, 0, phrasings=TRAINING_PHRASINGS
    ).mission
    both = [ground_truth_prompts(kitchen, mission, builder, padded=p) for p in (True, False)]
    pairs = list(zip(*both, strict=True))

    def stands(pair: tuple[PromptedPlan, PromptedPlan]) -> bool:
        return not pair[1].plan[0].text.startswith("go to ")

    assert any(stands(p) for p in pairs) and not all(stands(p) for p in pairs)
    heavy = [walked(random.Random(seed), pairs, 1e9) for seed in range(30)]
    even = [walked(random.Random(seed), pairs, 1.0) for seed in range(30)]
    assert all(stands(p) for p in heavy)
    assert not all(stands(p) for p in even)
