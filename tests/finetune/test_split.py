"""Training data never holds a mission that an evaluation draw scores."""

from __future__ import annotations

import re
from dataclasses import asdict

import pytest

import scenarios
from core import seeds
from core.errors import UserError
from core.finetune import rooms, split
from core.finetune.data import Walk, training_walks
from core.finetune.recipe import Recipe
from core.llm import adapter
from core.prompt.builder import load_templates
from core.scenario.loader import load
from core.scenario.model import Mission, Scenario
from core.truth.distributions import DISTRIBUTIONS, draw
from core.truth.vocabulary import phrasings
from heracles_bench.paper.experiment import FULL
from heracles_bench.paper.protocol import feasible_missions, kitchen_missions


def test_the_seed_ranges_are_disjoint_and_hold_their_defaults() -> None:
    assert seeds.disjoint()
    assert all(r.default in r for r in seeds.ALL)
    assert set(seeds.GROUNDINGS) <= set(seeds.ALL) and not set(seeds.GROUNDINGS) & set(
        seeds.EVALUATION
    )
    assert not seeds.disjoint((seeds.CALIBRATION, seeds.SeedRange("x", 999, 1001, 1000)))


def test_training_and_the_wall_cover_every_shipped_scenario() -> None:
    """Training keeps its own order of the shipped rooms (a recipe's walks depend on it), but
    a scenario shipped later must not be left out of it nor out of the evaluation draws."""
    assert sorted(split.SHIPPED) == sorted(scenarios.names())
    assert {key[0] for key in split.evaluation_keys()} == set(scenarios.names())


@pytest.fixture(scope="module")
def evaluated() -> list[tuple[str, Mission]]:
    """The missions the project's commands really score, at their largest default sizes
    (drawn once: two tests check them, and drawing them with unique plans takes a minute)."""
    kitchen, city = load("kitchen"), load("city")
    found: list[tuple[str, Mission]] = []
    for scenario in (kitchen, city):
        found += [(scenario.name, m) for m in scenario.missions]
        for distribution in DISTRIBUTIONS:
            try:
                drawn = draw(
                    scenario, distribution, seeds.CALIBRATION.default, 20, unique_only=True
                )
            except UserError:
                continue
            found += [(scenario.name, d.sample.mission) for d in drawn]
    for difficulty in ("easy", "medium", "hard"):
        for seed, n in ((seeds.ACCURACY.default, 50), (seeds.TUNING.default, 3)):
            drawn = draw(kitchen, difficulty, seed, n, unique_only=True)
            found += [("kitchen", d.sample.mission) for d in drawn]
    for difficulty, n in (("easy", 40), ("medium", 5), ("hard", 5)):
        drawn = draw(city, difficulty, seeds.ACCURACY.default, n, unique_only=True)
        found += [("city", d.sample.mission) for d in drawn]
    found += [("kitchen", m) for _, m in kitchen_missions(kitchen, FULL.counts, FULL.seed)]
    found += [("city", m) for _, m in feasible_missions(city, FULL.city_scenarios, FULL.seed)]
    return found


@pytest.fixture(scope="module")
def walks() -> tuple[Walk, ...]:
    templates = load_templates(adapter.shipped() / adapter.TEMPLATES)
    return training_walks(Recipe(walks=150, rooms=8, shipped_share=0.6), templates)


def test_every_evaluated_draw_lies_inside_the_excluded_draws(
    evaluated: list[tuple[str, Mission]],
) -> None:
    excluded = split.evaluation_keys()
    for name, mission in evaluated:
        assert split.mission_key(name, mission) in excluded, (name, mission.id)


def test_no_evaluated_mission_occurs_in_the_training_data(
    walks: tuple[Walk, ...], evaluated: list[tuple[str, Mission]]
) -> None:
    keys = {split.mission_key(name, m) for name, m in evaluated}
    trained = {w.mission for w in walks}
    assert any(key[0] in scenarios.names() for key in trained), "the shipped rooms train too"
    assert not trained & keys


_PATTERNS: dict[tuple[str, str], re.Pattern[str]] = {}
"""Compiled patterns by scenario name and phrasing: the walks ask for the same few hundred
again and again, more than the ``re`` module's own cache holds."""


def _pattern(scenario: Scenario, phrasing: str) -> re.Pattern[str]:
    """What ``phrasing`` can write in ``scenario``: each placeholder any of its names."""
    key = (scenario.name, phrasing)
    if key not in _PATTERNS:
        _PATTERNS[key] = _compiled(scenario, phrasing)
    return _PATTERNS[key]


def _compiled(scenario: Scenario, phrasing: str) -> re.Pattern[str]:

    def anyof(names: set[str]) -> str:
        return "(?:" + "|".join(re.escape(n) for n in sorted(names, key=len, reverse=True)) + ")"

    obj = anyof({o.name for o in scenario.objects})
    place = anyof({loc.name for loc in scenario.locations})
    one = f"{obj} to {place}"
    fills = {
        "object": obj,
        "place": place,
        "source": anyof(
            {loc.name for loc in scenario.locations} | {c.name for c in scenario.containers}
        ),
        "container": anyof({c.name for c in scenario.containers} or {"-"}),
        "objects": f"{obj}(?:, {obj})* and {obj}",
        "deliveries": f"{one}(?:, {one})* and {one}",
    }
    parts = re.split(r"\{(\w+)\}", phrasing)
    return re.compile(
        "".join(re.escape(part) if i % 2 == 0 else fills[part] for i, part in enumerate(parts))
    )


def _written_by(scenario: Scenario, text: str, phrasings: tuple[str, ...]) -> bool:
    """Whether ``text`` is one of ``phrasings`` filled in (its first letter as written)."""
    candidates = {text, text[:1].lower() + text[1:]}
    return any(_pattern(scenario, p).fullmatch(t) for p in phrasings for t in candidates)


def test_training_texts_use_training_phrasings_only(walks: tuple[Walk, ...]) -> None:
    """Every predicate text of every kind is written by a training phrasing, and by no
    held-out phrasing that a training one does not also write."""
    scenarios = {"kitchen": load("kitchen"), "city": load("city")}
    by_kind = asdict(phrasings(held_out=False))
    training = tuple(t for texts in by_kind.values() for t in texts)
    held_out = tuple(t for texts in asdict(phrasings(held_out=True)).values() for t in texts)
    kinds: set[str] = set()
    for walk in walks:
        name = walk.mission[0]
        if name not in scenarios:
            scenarios[name] = rooms.room(int(name.removeprefix("room_")))
        scenario = scenarios[name]
        for _, text in walk.mission[2]:
            assert _written_by(scenario, text, training), text
            assert not _written_by(scenario, text, held_out), text
            kinds |= {kind for kind, texts in by_kind.items() if _written_by(scenario, text, texts)}
    assert kinds == {"deliver", "group", "group_one_place", "open", "at", "holding"}


def test_a_training_seed_outside_its_range_is_refused() -> None:
    with pytest.raises(UserError, match="training range"):
        Recipe(seed=seeds.CALIBRATION.default)


def test_each_shipped_room_gets_its_share_of_the_walks(walks: tuple[Walk, ...]) -> None:
    """Most city draws have no plan; the stream redraws in the room instead of moving on, so
    the city is not starved (a share of 0.6 over two rooms names about 45 of 150 walks each)."""
    for name in scenarios.names():
        assert sum(w.scenario == name for w in walks) >= 0.2 * len(walks), name


def test_grounding_pairs_are_drawn_with_seeds_of_their_own() -> None:
    """The grounding calibration draws with a seed no mission draw (evaluation or training)
    uses, reproducibly; training holds no grounding pairs yet (issue 27, item 3)."""
    from core.goal_grounding.calibration import draw_pairs

    kitchen = load("kitchen")
    assert seeds.GROUNDING.default not in seeds.TRAINING
    assert all(seeds.GROUNDING.default not in r for r in seeds.EVALUATION)
    pairs = draw_pairs(kitchen, seeds.GROUNDING.default, 20)
    texts = {p.text for p in pairs}
    assert len(texts) > 10  # varied phrasings, not one text again and again
    assert draw_pairs(kitchen, seeds.GROUNDING.default, 20) == pairs  # reproducible
