"""Training groundings: the grounder's own prompt and sentence, training words only, no
calibration pair, and spread among the walks without reordering them."""

from __future__ import annotations

import pytest
from hypothesis import given
from hypothesis import strategies as st

from core.errors import UserError
from core.finetune import split
from core.finetune.groundings import (
    TrainingGrounding,
    excluded_pairs,
    interleaved,
    training_groundings,
)
from core.finetune.recipe import Recipe
from core.finetune.recipe import templates as recipe_templates
from core.goal_grounding.calibration import GROUNDING_M, draw_pairs
from core.goal_grounding.candidates import candidates_of, same_goal
from core.goal_grounding.grounder import grounding_prompt, load_grounding_template
from core.scenario.loader import load
from core.scenario.model import Scenario
from core.seeds import GROUNDING
from core.truth.vocabulary import phrasings
from tests.finetune.test_split import _written_by

TEMPLATE = load_grounding_template(recipe_templates())
RECIPE = Recipe(walks=1, rooms=6, groundings=60, shipped_share=0.5)


@pytest.fixture(scope="module")
def made() -> tuple[TrainingGrounding, ...]:
    return training_groundings(RECIPE, TEMPLATE)


@pytest.fixture(scope="module")
def scenarios() -> dict[str, Scenario]:
    from core.finetune import rooms

    found = {name: load(name) for name in split.SHIPPED}
    for index in range(RECIPE.rooms):
        room = rooms.room(RECIPE.seed + index)
        found[room.name] = room
    return found


def test_the_recipe_templates_have_a_grounding_prompt_of_their_own() -> None:
    assert TEMPLATE.text == (recipe_templates() / "grounding.txt").read_text(encoding="utf-8")
    assert TEMPLATE.text != load_grounding_template(None).text


def test_each_grounding_is_the_grounders_prompt_then_its_goals_sentence(
    made: tuple[TrainingGrounding, ...], scenarios: dict[str, Scenario]
) -> None:
    assert len(made) == RECIPE.groundings
    assert len({(g.scenario, g.request) for g in made}) == len(made)
    for grounding in made:
        scenario = scenarios[grounding.scenario]
        ((start, end),) = grounding.targets
        assert end == len(grounding.text)
        assert grounding.text[:start] == grounding_prompt(scenario, grounding.request, TEMPLATE)
        found = candidates_of(scenario, grounding.request)
        assert len(found) >= 2, "a text with one candidate teaches nothing"
        (true,) = [c for c in found if same_goal(c.goal, grounding.goal)]
        assert grounding.text[start:end] == " " + true.sentence


def test_both_shipped_rooms_and_generated_ones_give_groundings(
    made: tuple[TrainingGrounding, ...],
) -> None:
    where = {g.scenario for g in made}
    assert where & set(split.SHIPPED) and where - set(split.SHIPPED)


def test_requests_are_written_in_training_phrasings_only(
    made: tuple[TrainingGrounding, ...], scenarios: dict[str, Scenario]
) -> None:
    training = phrasings(held_out=False)
    every = [p for kind in training.__dataclass_fields__ for p in getattr(training, kind)]
    for grounding in made:
        assert _written_by(scenarios[grounding.scenario], grounding.request, tuple(every))


def test_no_pair_of_a_shipped_grounding_calibration_is_trained_on() -> None:
    recipe = Recipe(walks=1, rooms=1, groundings=300, shipped_share=1.0)
    trained = {(g.scenario, g.request) for g in training_groundings(recipe, TEMPLATE)}
    calibrated = {
        (name, pair.text)
        for name in split.SHIPPED
        for pair in draw_pairs(load(name), GROUNDING.default, GROUNDING_M)
    }
    assert calibrated <= excluded_pairs()
    assert len(trained) == 300 and not trained & calibrated


def test_no_groundings_are_made_when_the_recipe_asks_for_none() -> None:
    assert training_groundings(Recipe(walks=1, rooms=1, groundings=0), TEMPLATE) == ()
    with pytest.raises(UserError, match="cannot be negative"):
        Recipe(groundings=-1)


@given(
    walks=st.lists(st.integers(), max_size=30),
    groundings=st.lists(st.text(max_size=3), max_size=30),
    seed=st.integers(0, 10**6),
)
def test_interleaving_keeps_the_walks_order_and_every_grounding(
    walks: list[int], groundings: list[str], seed: int
) -> None:
    mixed = interleaved(walks, groundings, seed)
    assert [x for x in mixed if isinstance(x, int)] == walks
    assert [x for x in mixed if isinstance(x, str)] == groundings
    assert mixed == interleaved(walks, groundings, seed)
