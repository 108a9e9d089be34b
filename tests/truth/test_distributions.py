"""Mission distributions: reproducible samples that validate, in the paper's proportions."""

from collections import Counter

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from core.errors import UserError
from core.ltl.ast import atoms
from core.ltl.parser import parse
from core.scenario.loader import load
from core.scenario.model import Scenario
from core.truth.distributions import DISTRIBUTIONS, Category, draw, sample

KITCHEN = load("kitchen")
CITY = load("city")


def _with_missions(scenario: Scenario, missions: list[object]) -> Scenario:
    """Re-validate the scenario with these missions, cross-references included."""
    data = scenario.model_dump()
    data["missions"] = [m.model_dump() for m in missions]  # type: ignore[attr-defined]
    return Scenario.model_validate(data)


@pytest.mark.parametrize("distribution", sorted(DISTRIBUTIONS))
@pytest.mark.parametrize("scenario", [KITCHEN, CITY], ids=["kitchen", "city"])
def test_a_sample_of_every_distribution_validates(scenario: Scenario, distribution: str) -> None:
    missions = [sample(scenario, distribution, 7, i).mission for i in range(25)]
    validated = _with_missions(scenario, missions)
    assert len(validated.missions) == 25
    assert len({m.id for m in validated.missions}) == 25


@settings(max_examples=40, deadline=None)
@given(seed=st.integers(0, 2**32), index=st.integers(0, 10_000))
def test_a_sample_depends_only_on_scenario_distribution_seed_and_index(
    seed: int, index: int
) -> None:
    first = sample(KITCHEN, "paper", seed, index)
    sample(KITCHEN, "paper", seed, index + 1)
    assert sample(KITCHEN, "paper", seed, index) == first


def test_samples_are_stable_across_runs() -> None:
    # A fixed draw, so that a change to the generator is noticed (and is deliberate).
    drawn = sample(KITCHEN, "paper", 0, 2)
    assert (drawn.category, drawn.template, drawn.mission.formula) == (
        Category.EASY,
        "eventually",
        "F pi1",
    )
    assert drawn.mission.predicates["pi1"].text == "Move Coke can 2 to the fridge"


def test_the_paper_mix_is_easy_medium_hard_02_01_07() -> None:
    counts = Counter(sample(KITCHEN, "paper", 1, i).category for i in range(600))
    assert abs(counts[Category.EASY] / 600 - 0.2) < 0.05
    assert abs(counts[Category.MEDIUM] / 600 - 0.1) < 0.04
    assert abs(counts[Category.HARD] / 600 - 0.7) < 0.05


def test_templates_and_sizes_per_category() -> None:
    drawn = [sample(KITCHEN, "paper", 3, i) for i in range(300)]
    shapes = {(d.category, d.template) for d in drawn}
    assert shapes == {
        (Category.EASY, "eventually"),
        (Category.MEDIUM, "both"),
        (Category.MEDIUM, "before"),
        (Category.HARD, "sequence"),
        (Category.HARD, "chain"),
        (Category.HARD, "partial"),
    }
    for d in drawn:
        size = len(d.mission.predicates)
        assert size == {Category.EASY: 1, Category.MEDIUM: 2, Category.HARD: size}[d.category]
        assert d.category is not Category.HARD or 4 <= size <= 6
        assert atoms(parse(d.mission.formula)) == set(d.mission.predicates)


def test_hundreds_of_distinct_formulas_per_category() -> None:
    for category in ("easy", "medium", "hard"):
        missions = {
            (m.formula, tuple(p.text for p in m.predicates.values()))
            for m in (sample(KITCHEN, category, 0, i).mission for i in range(300))
        }
        assert len(missions) >= 100, category


def test_predicates_deliver_distinct_objects_somewhere_new() -> None:
    for i in range(100):
        mission = sample(CITY, "hard", 5, i).mission
        goals = [p.goal.deliver for p in mission.predicates.values() if p.goal and p.goal.deliver]
        assert len(goals) == len(mission.predicates)
        assert len({g.object for g in goals}) == len(goals)
        assert all(CITY.object(g.object).location != g.to for g in goals)


def test_the_sequence_template_is_the_papers_formula() -> None:
    drawn = next(
        d
        for d in (sample(KITCHEN, "hard", 0, i) for i in range(100))
        if d.template == "sequence" and len(d.mission.predicates) == 4
    )
    assert drawn.mission.formula == (
        "!(pi1 | pi2 | pi3 | pi4) U (pi1 & !pi2 & !pi3 & !pi4 & X (!(pi1 | pi2 | pi3 | pi4) U "
        "(pi2 & !pi1 & !pi3 & !pi4 & X (!(pi1 | pi2 | pi3 | pi4) U (pi3 & !pi1 & !pi2 & !pi4 & "
        "X (!(pi1 | pi2 | pi3 | pi4) U (pi4 & !pi1 & !pi2 & !pi3)))))))"
    )


def test_unknown_distribution_lists_the_known_ones() -> None:
    with pytest.raises(
        UserError, match="no mission distribution 'tricky'; choose one of paper, easy"
    ):
        sample(KITCHEN, "tricky", 0, 0)


def test_draw_reports_sequences_and_can_keep_only_unique_missions() -> None:
    everything = draw(KITCHEN, "medium", 2, 6)
    assert [d.sample.index for d in everything] == list(range(6))
    for d in everything:
        expected = 1 if d.sample.template == "before" else 2
        assert d.sequences.count == expected, d.sample.mission.formula
    unique = draw(KITCHEN, "medium", 2, 3, unique_only=True)
    assert all(d.sequences.unique and d.sample.template == "before" for d in unique)
    assert unique[0].sample == sample(KITCHEN, "medium", 2, unique[0].sample.index)


def test_draw_says_when_too_few_samples_are_unique() -> None:
    with pytest.raises(UserError, match=r"Only 0 of 3 samples of 'hard' over 'city'"):
        draw(CITY, "hard", 0, 1, unique_only=True, max_tries=3)
