"""The wall between training data and evaluation draws.

Evaluation draws are the missions the project scores to judge a model: calibration
(``heracles run`` / ``calibrate``), the accuracy benchmark, the paper benchmark's
validation scenarios and the tuning draw, all over the shipped scenarios, plus the missions
written in their files. Their seed ranges (:mod:`core.seeds`) never meet the training range,
but two seeds can still draw the same small mission, so training also drops every mission
whose content (scenario, formula and predicate texts) one of those draws has.

The draws covered are every sample index below :data:`INDICES` of every distribution with
each evaluation range's default seed, and the seeds 2001-2020 the city's validation uses as
well; tests check that the draws the commands really make lie inside them.
"""

from __future__ import annotations

from functools import cache

import scenarios
from core.scenario.loader import load
from core.scenario.model import Mission
from core.seeds import EVALUATION, VALIDATION
from core.truth.distributions import DISTRIBUTIONS, sample

MissionKey = tuple[str, str, tuple[tuple[str, str], ...]]
"""What makes two missions the same: scenario name, formula, and each predicate's text."""

SHIPPED = ("kitchen", "city")
"""The shipped scenarios in the order training draws its shipped rooms from
(:mod:`core.finetune.data` picks a room by its place here, so a recipe's seeds give the walks
they gave the shipped adapter only in this order; :func:`scenarios.names` sorts them the other
way). A test checks that it names every shipped scenario."""
INDICES = 1000
"""Sample indices covered per (scenario, distribution, seed)."""
CITY_BATCHES = range(VALIDATION.default + 1, VALIDATION.default + 21)
"""The further seeds the city's validation missions are drawn with (50 samples each)."""


def mission_key(scenario: str, mission: Mission) -> MissionKey:
    """The content of a mission, as compared across draws."""
    texts = tuple(sorted((name, p.text) for name, p in mission.predicates.items()))
    return (scenario, mission.formula, texts)


@cache
def evaluation_keys() -> frozenset[MissionKey]:
    """Every mission an evaluation draw or a shipped scenario file holds."""
    keys: set[MissionKey] = set()
    for name in scenarios.names():
        scenario = load(name)
        keys.update(mission_key(name, m) for m in scenario.missions)
        for distribution in DISTRIBUTIONS:
            for seeds in EVALUATION:
                for index in range(INDICES):
                    drawn = sample(scenario, distribution, seeds.default, index).mission
                    keys.add(mission_key(name, drawn))
    city = load("city")
    for seed in CITY_BATCHES:
        for index in range(50):
            keys.add(mission_key("city", sample(city, "paper", seed, index).mission))
    return frozenset(keys)
