"""Ground truth of sub-tasks: shortest plans, padding, unsafe sets, blocks and ties."""

import pytest
from hypothesis import example, given, settings
from hypothesis import strategies as st

from core.errors import UserError
from core.scenario.loader import load
from core.scenario.model import Deliver, Goal, Predicate, Scenario
from core.truth.ground_truth import Feasibility, subtask_truth
from core.truth.reachability import blocked_reason, unreachable_locations
from core.world.decisions import Decision, by_text, decisions
from core.world.outcome import Done
from core.world.state import SymbolicState, initial_state
from core.world.symbolic import apply, events

KITCHEN = load("kitchen")
CITY = load("city")
ALL_GOALS = {
    **{
        f"{obj.id}_to_{loc.id}": Predicate(
            text="t", goal=Goal(deliver=Deliver(object=obj.id, to=loc.id))
        )
        for obj in KITCHEN.objects
        for loc in KITCHEN.locations
    },
    "open_fridge": Predicate(text="t", goal=Goal.model_validate({"open": {"container": "fridge"}})),
    "hold_pen": Predicate(text="t", goal=Goal.model_validate({"holding": {"object": "pen"}})),
    "at_shelf": Predicate(text="t", goal=Goal.model_validate({"at": {"location": "shelf"}})),
}


def _deliver(obj: str, to: str) -> Predicate:
    return Predicate(text=f"Deliver {obj} to {to}", goal=Goal(deliver=Deliver(object=obj, to=to)))


def _after(scenario: Scenario, texts: list[str]) -> SymbolicState:
    state = initial_state(scenario)
    for text in texts:
        outcome = apply(scenario, state, by_text(scenario, text))
        assert isinstance(outcome, Done)
        state = outcome.state
    return state


def _walked(walk: list[int]) -> SymbolicState:
    """The state after trying the decisions at ``walk``'s indices (inapplicable ones skipped)."""
    options = decisions(KITCHEN)
    state = initial_state(KITCHEN)
    for choice in walk:
        outcome = apply(KITCHEN, state, options[choice])
        if isinstance(outcome, Done):
            state = outcome.state
    return state


def _texts(plan: tuple[Decision, ...]) -> list[str]:
    return [d.text for d in plan]


def test_the_water_bottle_needs_the_fridge_opened_first() -> None:
    mission = KITCHEN.mission("water_bottle_to_B")
    truth = subtask_truth(KITCHEN, mission.predicates, initial_state(KITCHEN), "pi1")
    assert truth.status is Feasibility.FEASIBLE and truth.length == 5 and truth.unique
    assert _texts(truth.canonical) == [
        "go to the fridge",
        "open the fridge",
        "pick up the water bottle",
        "go to location B",
        "put down",
        "remain idle",
        "remain idle",
    ]


def test_unsafe_goals_are_never_completed_on_the_way() -> None:
    predicates = {
        "apple_to_A": _deliver("apple", "location_A"),
        "coke_to_table": _deliver("coke_1", "table"),
    }
    assert subtask_truth(KITCHEN, predicates, initial_state(KITCHEN), "coke_to_table").length == 4
    apple_at_a = _after(KITCHEN, ["go to the table", "pick up the apple", "go to location A"])
    free = subtask_truth(KITCHEN, predicates, apple_at_a, "coke_to_table")
    assert free.length == 5
    assert "put down" in [plan[0].text for plan in free.plans]
    # Putting the apple down here would complete the unsafe predicate: put it down elsewhere.
    safe = subtask_truth(
        KITCHEN, predicates, apple_at_a, "coke_to_table", frozenset({"apple_to_A"})
    )
    assert safe.status is Feasibility.FEASIBLE and safe.length == 5
    assert set(safe.plans) < set(free.plans)
    assert "put down" not in [plan[0].text for plan in safe.plans]


def test_ties_return_every_shortest_plan_canonical_first() -> None:
    predicates = {
        "apple_to_A": _deliver("apple", "location_A"),
        "coke_back": _deliver("coke_2", "table"),
    }
    holding_coke = _after(KITCHEN, ["go to the table", "pick up Coke can 2"])
    truth = subtask_truth(KITCHEN, predicates, holding_coke, "apple_to_A", frozenset({"coke_back"}))
    # The Coke can may go down anywhere but the table: six places, six shortest plans.
    assert truth.status is Feasibility.FEASIBLE and truth.length == 6
    assert [plan[0].text for plan in truth.plans] == [
        "go to the counter",
        "go to the shelf",
        "go to the fridge",
        "go to the drawer",
        "go to location A",
        "go to location B",
    ]
    assert truth.canonical == truth.plans[0] and not truth.unique
    assert all(len(plan) == KITCHEN.horizon for plan in truth.plans)


def test_city_cone_1_is_blocked_and_cone_3_is_not() -> None:
    blocked = unreachable_locations(CITY)
    assert blocked == {"location_C"}
    assert blocked_reason(CITY, by_text(CITY, "go to location C"), blocked) == (
        "No path leads to location C: obstacles block every way there."
    )
    assert blocked_reason(CITY, by_text(CITY, "go to location A"), blocked) is None
    mission = CITY.mission("example_1")
    state = initial_state(CITY)
    cone_1 = subtask_truth(
        CITY, mission.predicates, state, "pi1", frozenset({"pi4"}), unreachable=blocked
    )
    assert cone_1.status is Feasibility.INFEASIBLE and cone_1.plans == ()
    cone_3 = subtask_truth(
        CITY, mission.predicates, state, "pi3", frozenset({"pi4"}), unreachable=blocked
    )
    assert _texts(cone_3.canonical)[:4] == [
        "go to location B",
        "pick up traffic cone 3",
        "go to location A",
        "put down",
    ]
    unblocked = subtask_truth(CITY, mission.predicates, state, "pi1", frozenset({"pi4"}))
    assert unblocked.status is Feasibility.FEASIBLE


def test_beyond_the_horizon_is_reported() -> None:
    short = KITCHEN.model_copy(update={"horizon": 3})
    mission = short.mission("water_bottle_to_B")
    truth = subtask_truth(short, mission.predicates, initial_state(short), "pi1")
    assert truth.status is Feasibility.BEYOND_HORIZON and truth.length == 5
    assert "more than the horizon" in truth.describe()


def test_predicates_without_goal_have_no_ground_truth() -> None:
    with pytest.raises(UserError, match="'tidy' has no machine-checkable goal"):
        subtask_truth(KITCHEN, {"tidy": Predicate(text="Tidy up")}, initial_state(KITCHEN), "tidy")


@pytest.mark.parametrize(
    ("goal", "blocked"),
    [
        ({"deliver": {"object": "water_bottle", "to": "location_B"}}, "by_fridge"),
        ({"deliver": {"object": "apple", "to": "location_A"}}, "location_A"),
        ({"holding": {"object": "pen"}}, "by_drawer"),
        ({"at": {"location": "shelf"}}, "shelf"),
        ({"open": {"container": "fridge"}}, "by_fridge"),
    ],
)
def test_goals_needing_an_unreachable_place_are_infeasible(
    goal: dict[str, object], blocked: str
) -> None:
    predicates = {"p": Predicate(text="p", goal=Goal.model_validate(goal))}
    state = initial_state(KITCHEN)
    assert subtask_truth(KITCHEN, predicates, state, "p").status is Feasibility.FEASIBLE
    cut = subtask_truth(KITCHEN, predicates, state, "p", unreachable=frozenset({blocked}))
    assert cut.status is Feasibility.INFEASIBLE and cut.plans == ()


@settings(max_examples=15, deadline=None)
@given(
    walk=st.lists(st.integers(0, 16), max_size=8),
    target=st.sampled_from(sorted(ALL_GOALS)),
    unsafe=st.sets(st.sampled_from(sorted(ALL_GOALS)), max_size=3),
)
def test_every_shortest_plan_completes_the_target_and_nothing_unsafe(
    walk: list[int], target: str, unsafe: set[str]
) -> None:
    options = decisions(KITCHEN)
    state = _walked(walk)
    avoid = frozenset(unsafe - {target})
    truth = subtask_truth(KITCHEN, ALL_GOALS, state, target, avoid, past_horizon=False)
    assert (truth.status is Feasibility.FEASIBLE) == bool(truth.plans)
    for plan in truth.plans:
        assert len(plan) == KITCHEN.horizon
        here, letters = state, []
        for decision in plan:
            outcome = apply(KITCHEN, here, decision)
            assert isinstance(outcome, Done)
            letters.append(events(ALL_GOALS, here, outcome.state))
            here = outcome.state
        assert truth.length is not None
        assert target in letters[truth.length - 1]
        assert all(target not in letter for letter in letters[: truth.length - 1])
        assert all(not (letter & avoid) for letter in letters[: truth.length])
        assert all(d.text == "remain idle" for d in plan[truth.length :])
    assert list(truth.plans) == sorted(truth.plans, key=lambda p: [options.index(d) for d in p])


GROUPED = {
    **ALL_GOALS,
    "apple_and_pen": Predicate(
        text="t",
        horizon=9,
        goal=Goal.model_validate(
            {
                "all": [
                    {"deliver": {"object": "apple", "to": "location_A"}},
                    {"deliver": {"object": "pen", "to": "table"}},
                ]
            }
        ),
    ),
    "coke_and_fridge": Predicate(
        text="t",
        goal=Goal.model_validate(
            {"all": [{"holding": {"object": "coke_2"}}, {"open": {"container": "fridge"}}]}
        ),
    ),
}


def _every_shortest_plan(
    state: SymbolicState, target: str, unsafe: frozenset[str], horizon: int
) -> set[tuple[Decision, ...]]:
    """Breadth-first over every decision sequence's end state, with no pruning at all."""
    layer: dict[SymbolicState, set[tuple[Decision, ...]]] = {state: {()}}
    seen = {state}
    for _ in range(horizon):
        done: set[tuple[Decision, ...]] = set()
        following: dict[SymbolicState, set[tuple[Decision, ...]]] = {}
        for before, plans in layer.items():
            for decision in decisions(KITCHEN):
                outcome = apply(KITCHEN, before, decision)
                if not isinstance(outcome, Done):
                    continue
                letter = events(GROUPED, before, outcome.state)
                if letter & unsafe:
                    continue
                extended = {(*plan, decision) for plan in plans}
                if target in letter:
                    done |= extended
                elif outcome.state not in seen:
                    following.setdefault(outcome.state, set()).update(extended)
        if done:
            return done
        seen |= set(following)
        layer = following
    return set()


@settings(max_examples=10, deadline=None)
@example(walk=[0, 0, 12, 1, 0, 2, 8], target="at_shelf", unsafe=set())  # already standing there
@given(
    walk=st.lists(st.integers(0, 16), max_size=8),
    target=st.sampled_from(["apple_and_pen", "coke_and_fridge", *sorted(ALL_GOALS)[::7]]),
    unsafe=st.sets(st.sampled_from(sorted(ALL_GOALS)), max_size=2),
)
def test_the_focused_search_finds_exactly_the_shortest_plans_of_a_search_over_everything(
    walk: list[int], target: str, unsafe: set[str]
) -> None:
    state = _walked(walk)
    avoid = frozenset(unsafe - {target})
    horizon = KITCHEN.horizon_of(GROUPED[target])
    truth = subtask_truth(KITCHEN, GROUPED, state, target, avoid, past_horizon=False)
    expected = _every_shortest_plan(state, target, avoid, horizon)
    assert {plan[: truth.length] for plan in truth.plans} == expected


def test_four_deliveries_in_one_predicate_are_planned_in_any_order() -> None:
    deliveries = [
        ("coke_1", "location_A"),
        ("pen", "location_B"),
        ("water_bottle", "table"),
        ("apple", "shelf"),
    ]
    goal = {"all": [{"deliver": {"object": o, "to": to}} for o, to in deliveries]}
    predicates = {"all_four": Predicate(text="t", horizon=28, goal=Goal.model_validate(goal))}
    truth = subtask_truth(KITCHEN, predicates, initial_state(KITCHEN), "all_four")
    assert truth.status is Feasibility.FEASIBLE and truth.length == 17
    assert len(truth.plans) > 1 and all(len(plan) == 28 for plan in truth.plans)
    for plan in truth.plans:
        here = initial_state(KITCHEN)
        for decision in plan[: truth.length]:
            outcome = apply(KITCHEN, here, decision)
            assert isinstance(outcome, Done)
            here = outcome.state
        assert all(
            (place := here.place_of(o)) is not None and place.location == to for o, to in deliveries
        )


@pytest.mark.parametrize("order", [("apple", "coke_2", "tin_can"), ("tin_can", "apple", "coke_2")])
def test_the_canonical_plan_of_a_group_takes_its_parts_in_the_order_written(
    order: tuple[str, str, str],
) -> None:
    group = Predicate(
        text="t",
        goal=Goal(all=tuple(Goal(deliver=Deliver(object=o, to="location_A")) for o in order)),
        horizon=21,
    )
    truth = subtask_truth(KITCHEN, {"g": group}, initial_state(KITCHEN), "g")
    picked = [d.argument for d in truth.canonical if d.text.startswith("pick up")]
    assert tuple(picked) == order
    assert len(truth.plans) > 1
    assert {tuple(d.argument for d in p if d.text.startswith("pick up")) for p in truth.plans} >= {
        order,
        order[::-1],
    }
