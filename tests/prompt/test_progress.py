"""What is left of a sub-task's goal: said after each step that changes it, and only then;
the containers' places; the adapter's optional ``progress`` template."""

from __future__ import annotations

import shutil
from pathlib import Path

from hypothesis import given
from hypothesis import strategies as st

from core.prompt.builder import PromptBuilder, load_templates
from core.prompt.progress import progress
from core.scenario.loader import load
from core.scenario.model import Deliver, Goal, Open, Scenario
from core.world.decisions import by_text, decisions
from core.world.goals import achieved
from core.world.state import SymbolicState, initial_state
from core.world.symbolic import attempt, where_is

ROOT = Path(__file__).parents[2]
KITCHEN = load(ROOT / "scenarios" / "kitchen.yaml")
DEPOT = load(ROOT / "heracles_bench" / "heldout" / "depot.yaml")
APPLE = Goal(deliver=Deliver(object="apple", to="location_A"))
WATER = Goal(deliver=Deliver(object="water_bottle", to="location_A"))
GROUP = Goal(all=(APPLE, WATER))


def _walk(scenario: Scenario, texts: list[str]) -> list[tuple[SymbolicState, SymbolicState]]:
    state, steps = initial_state(scenario), []
    for text in texts:
        after = attempt(scenario, state, by_text(scenario, text)).state
        steps.append((state, after))
        state = after
    return steps


def test_a_group_says_what_is_left_after_each_delivery_and_when_it_is_done() -> None:
    plan = ["go to the table", "pick up the apple", "go to location A", "put down"]
    plan += ["go to the fridge", "open the fridge", "pick up the water bottle"]
    plan += ["go to location A", "put down"]
    said = [progress(KITCHEN, GROUP, before, after) for before, after in _walk(KITCHEN, plan)]
    assert said[3] == "Still to do: the water bottle to location A."
    assert said[8] == "The task is done."
    assert [s for k, s in enumerate(said) if k not in (3, 8)] == [None] * 7


def test_undoing_a_part_says_it_is_to_do_again() -> None:
    plan = ["go to the table", "pick up the apple", "go to location A", "put down"]
    plan += ["pick up the apple"]
    said = [progress(KITCHEN, GROUP, b, a) for b, a in _walk(KITCHEN, plan)]
    assert said[-1] == "Still to do: the apple to location A; the water bottle to location A."


def test_every_kind_of_part_is_named() -> None:
    goal = Goal(all=(Goal(open=Open(container="fridge")), APPLE))
    before, after = _walk(KITCHEN, ["go to the fridge", "open the fridge"])[1]
    assert progress(KITCHEN, goal, before, after) == "Still to do: the apple to location A."
    assert progress(KITCHEN, goal, after, before) == (
        "Still to do: open the fridge; the apple to location A."
    )


@given(st.lists(st.sampled_from([d.text for d in decisions(KITCHEN)]), max_size=14))
def test_it_speaks_exactly_when_the_parts_change_and_done_means_achieved(
    texts: list[str],
) -> None:
    for before, after in _walk(KITCHEN, texts):
        said = progress(KITCHEN, GROUP, before, after)
        changed = [achieved(p, before) for p in (APPLE, WATER)] != [
            achieved(p, after) for p in (APPLE, WATER)
        ]
        assert (said is not None) == changed
        assert (said == "The task is done.") == (changed and achieved(GROUP, after))


def test_a_container_at_a_place_of_another_name_says_where_it_stands() -> None:
    start = initial_state(DEPOT)
    assert where_is(DEPOT, start, "ledger") == "The ledger is in the mailbox at the mailroom."
    assert where_is(KITCHEN, initial_state(KITCHEN), "water_bottle") == (
        "The water bottle is in the fridge."
    )


def test_only_templates_with_a_progress_part_report_it(tmp_path: Path) -> None:
    shipped = load_templates()
    assert "progress" not in shipped.texts
    with_progress = tmp_path / "templates"
    shutil.copytree(ROOT / "core" / "prompt" / "templates", with_progress)
    (with_progress / "progress.txt").write_text("$progress\n", encoding="utf-8")
    extended = load_templates(with_progress)
    assert extended.digest != shipped.digest
    plan = ["go to the table", "pick up the apple", "go to location A", "put down"]
    walked = _walk(KITCHEN, plan)
    builders = [PromptBuilder(KITCHEN, decisions(KITCHEN), t) for t in (shipped, extended)]
    for k in range(3):
        step = by_text(KITCHEN, plan[k])
        plain, told = (b.step_text(k, step, "", *walked[k], goal=GROUP) for b in builders)
        assert plain == told
    down = by_text(KITCHEN, "put down")
    plain, told = (b.step_text(3, down, "", *walked[3], goal=GROUP) for b in builders)
    assert plain == " put down\nThe apple is at location A.\nStep 5:"
    assert told == plain.replace("Step 5:", "Still to do: the water bottle to location A.\nStep 5:")
