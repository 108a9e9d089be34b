"""Missions with predicates of every kind: valid, independent of each other, and the paper's
delivery-only distributions left exactly as they were."""

from __future__ import annotations

from collections import Counter

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from core.errors import UserError
from core.finetune import rooms
from core.finetune.data import TRAINING_PHRASINGS
from core.finetune.recipe import KIND_MIX
from core.scenario.loader import load
from core.scenario.model import Mission, Scenario
from core.seeds import TRAINING
from core.truth import predicate_kinds
from core.truth.distributions import GRANULARITY, KIND_MIXES, sample
from core.truth.predicate_kinds import DELIVERIES, Kind
from core.world.goals import achieved
from core.world.state import initial_state


def _kind(mission: Mission, atom: str) -> Kind:
    goal = mission.predicates[atom].goal
    assert goal is not None
    if goal.all is not None:
        return Kind.GROUP
    for kind in (Kind.DELIVER, Kind.OPEN, Kind.AT, Kind.HOLDING):
        if getattr(goal, kind.value) is not None:
            return kind
    raise AssertionError(goal)


def _named(mission: Mission) -> list[str]:
    """Every object, container and place for ``at`` that the mission's goals name."""
    names = []
    for predicate in mission.predicates.values():
        assert predicate.goal is not None
        for condition in predicate.goal.conditions:
            names.append(
                getattr(condition, "object", None)
                or getattr(condition, "container", None)
                or f"at {getattr(condition, 'location', '')}"
            )
    return names


@settings(max_examples=60, deadline=None)
@given(
    st.integers(TRAINING.start, TRAINING.start + 400),
    st.integers(0, 10_000),
    st.sampled_from(["mixed", "training"]),
)
def test_every_mixed_draw_is_a_valid_mission_of_independent_predicates(
    room_seed: int, index: int, mix: str
) -> None:
    """Over generated rooms, with the ``mixed`` distribution and with the training recipe's
    mix and phrasings (what ``heracles finetune`` draws)."""
    scenario = rooms.room(room_seed)
    try:
        if mix == "mixed":
            drawn = sample(scenario, "mixed", 0, index).mission
        else:
            drawn = sample(
                scenario,
                "hard",
                TRAINING.default,
                index,
                phrasings=TRAINING_PHRASINGS,
                kinds=KIND_MIX,
            ).mission
    except UserError:
        return
    Scenario.model_validate({**scenario.model_dump(), "missions": [drawn.model_dump()]})
    assert len(_named(drawn)) == len(set(_named(drawn))), "no two goals name the same thing"
    for atom, predicate in drawn.predicates.items():
        assert predicate.goal is not None
        if _kind(drawn, atom) is Kind.GROUP:
            size = len(predicate.goal.all or ())
            assert 2 <= size <= 4
            assert predicate.horizon == scenario.horizon * size
        else:
            assert predicate.horizon is None


def test_the_mixed_distribution_draws_every_kind_over_the_kitchen() -> None:
    kitchen = load("kitchen")
    kinds = Counter(
        _kind(m, atom)
        for m in (sample(kitchen, "mixed", 0, i).mission for i in range(200))
        for atom in m.predicates
    )
    assert set(kinds) == set(Kind)
    assert kinds[Kind.DELIVER] > kinds[Kind.GROUP] > kinds[Kind.AT]


def test_a_group_to_one_place_says_the_place_once() -> None:
    kitchen = load("kitchen")
    texts = [
        p.text
        for m in (sample(kitchen, "mixed", 0, i).mission for i in range(300))
        for p in m.predicates.values()
        if p.goal is not None and p.goal.all is not None
    ]
    one_place = [t for t in texts if not t.endswith(", in any order")]
    several = [t for t in texts if t.endswith(", in any order")]
    assert one_place and several
    assert all(t.count(" to ") == 1 for t in one_place)
    assert all(t.count(" to ") >= 2 for t in several)


@pytest.mark.parametrize("distribution", ["paper", "easy", "medium", "hard"])
def test_the_papers_distributions_draw_deliveries_only(distribution: str) -> None:
    assert distribution not in KIND_MIXES
    kitchen = load("kitchen")
    for index in range(30):
        mission = sample(kitchen, distribution, 0, index).mission
        assert {_kind(mission, atom) for atom in mission.predicates} == {Kind.DELIVER}
        assert mission == sample(kitchen, distribution, 0, index, kinds=DELIVERIES).mission


def test_the_granularity_formulas_cut_the_same_four_deliveries() -> None:
    kitchen = load("kitchen")
    for index in range(5):
        goals = []
        for name, grouping in GRANULARITY.items():
            mission = sample(kitchen, name, 2000, index).mission
            assert [len(p.goal.conditions) for p in mission.predicates.values() if p.goal] == list(
                grouping
            )
            assert [p.horizon for p in mission.predicates.values()] == [
                kitchen.horizon * size for size in grouping
            ]
            goals.append(
                sorted(
                    (c.object, c.to)
                    for p in mission.predicates.values()
                    if p.goal
                    for c in p.goal.conditions
                    if hasattr(c, "to")
                )
            )
        assert all(g == goals[0] for g in goals) and len(goals[0]) == 4


def test_no_goal_holds_at_the_start_but_at_where_the_robot_may_stand() -> None:
    """Deliveries go elsewhere than their object starts, openings to closed containers."""
    kitchen = load("kitchen")
    start = initial_state(kitchen)
    for index in range(100):
        mission = sample(kitchen, "mixed", 0, index).mission
        for atom, predicate in mission.predicates.items():
            if predicate.goal is not None and _kind(mission, atom) is not Kind.AT:
                assert not achieved(predicate.goal, start), predicate.text


def test_listing_reads_as_english() -> None:
    assert predicate_kinds.listed(["a"]) == "a"
    assert predicate_kinds.listed(["a", "b"]) == "a and b"
    assert predicate_kinds.listed(["a", "b", "c"]) == "a, b and c"
    assert predicate_kinds.sentence("{object} goes", object="the pen") == "The pen goes"
