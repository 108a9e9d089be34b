"""Counting the sub-task sequences that complete a mission (the paper's uniqueness)."""

from core.scenario.loader import load
from core.scenario.model import Deliver, Goal, Holding, Mission, Predicate
from core.truth.sequences import count_sequences

KITCHEN = load("kitchen")
CITY = load("city")


def _mission(formula: str, **goals: tuple[str, str]) -> Mission:
    predicates = {
        name: Predicate(text=name, goal=Goal(deliver=Deliver(object=obj, to=to)))
        for name, (obj, to) in goals.items()
    }
    return Mission(id="m", formula=formula, predicates=predicates)


def test_eventually_and_strict_order_are_unique() -> None:
    easy = _mission("F pi1", pi1=("apple", "location_A"))
    assert count_sequences(KITCHEN, easy, unreachable=frozenset()).unique
    before = _mission("F pi1 & (!pi1 U pi2)", pi1=("apple", "location_A"), pi2=("pen", "table"))
    count = count_sequences(KITCHEN, before, unreachable=frozenset())
    assert count.count == 1 and count.first == ("pi2", "pi1") and count.unique


def test_unordered_predicates_have_several_sequences() -> None:
    both = _mission("F pi1 & F pi2", pi1=("apple", "location_A"), pi2=("pen", "table"))
    count = count_sequences(KITCHEN, both, unreachable=frozenset())
    assert count.count == 2 and not count.unique
    assert count.first == ("pi1", "pi2")


def test_city_example_1_has_one_sequence_on_the_true_map_and_three_without_cars() -> None:
    mission = CITY.mission("example_1")
    blocked = count_sequences(CITY, mission, unreachable=frozenset({"location_C"}))
    assert blocked.count == 1 and blocked.first == ("pi3", "pi4") and blocked.unique
    open_map = count_sequences(CITY, mission, unreachable=frozenset(), cap=10)
    assert open_map.count == 3


def test_an_infeasible_mission_has_none() -> None:
    cone_1 = _mission("F pi1", pi1=("cone_1", "location_A"))
    count = count_sequences(CITY, cone_1, unreachable=frozenset({"location_C"}))
    assert count.count == 0 and count.first is None and not count.unique


def test_a_sub_task_that_would_redo_an_earlier_one_does_not_count() -> None:
    # pi3 returns Coke can 2 to the table, which means picking it up: pi2 would happen again.
    redo = Mission(
        id="m",
        formula="F pi3 & (!pi3 U pi1) & (!pi1 U pi2)",
        predicates={
            "pi1": Predicate(text="a", goal=Goal(deliver=Deliver(object="apple", to="location_A"))),
            "pi2": Predicate(text="h", goal=Goal(holding=Holding(object="coke_2"))),
            "pi3": Predicate(text="c", goal=Goal(deliver=Deliver(object="coke_2", to="table"))),
        },
    )
    count = count_sequences(KITCHEN, redo, unreachable=frozenset())
    assert count.count == 0 and not count.unique
