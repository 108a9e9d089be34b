"""The generative baselines on the kitchen, with a scripted writer in place of a model."""

from __future__ import annotations

from collections.abc import Iterator

import pytest

from core.generative import cmas, progprompt
from core.generative.episode import Failure, GenerativeSetup, decision_named
from core.grounding import ground_mission
from core.prompt.builder import PromptBuilder, load_templates
from core.scenario.loader import load
from core.scenario.model import Deliver, Goal, Predicate, Scenario
from core.truth.executor import SymbolicExecutor
from core.world.decisions import by_text, decisions
from core.world.state import initial_state
from core.world.symbolic import attempt
from tests.llm.scripted_writer import ScriptedWriter


@pytest.fixture(scope="module")
def kitchen() -> Scenario:
    return load("kitchen")


def _setup(kitchen: Scenario, writer: ScriptedWriter, obj: str = "apple") -> GenerativeSetup:
    name = kitchen.object(obj).name
    predicates = {
        "pi1": Predicate(
            text=f"Deliver {name} to location A",
            goal=Goal(deliver=Deliver(object=obj, to="location_A")),
        )
    }
    options = decisions(kitchen)
    writer.load()
    return GenerativeSetup(
        scenario=kitchen,
        mission=ground_mission(kitchen, "F pi1", predicates),
        decisions=options,
        executor=SymbolicExecutor(kitchen),
        builder=PromptBuilder(kitchen, options, load_templates()),
        backend=writer,
    )


def _lines(*texts: str) -> ScriptedWriter:
    answers: Iterator[str] = iter(texts)
    return ScriptedWriter(lambda prompt: next(answers))


@pytest.mark.parametrize(
    "text", ["go to the fridge", " Go  to the Fridge ", "go to the fridge.", "GO TO THE FRIDGE"]
)
def test_the_cmas_parse_maps_a_decision_named_exactly(kitchen: Scenario, text: str) -> None:
    assert decision_named(text, decisions(kitchen)) == by_text(kitchen, "go to the fridge")


@pytest.mark.parametrize(
    "text",
    [
        "go to fridge",
        "go to the fridge now",
        "Step 2: go to the fridge",
        "go to the fridge..",
        "goto the fridge",
        "pick up apple",
        "- go to the fridge",
        "",
    ],
)
def test_the_cmas_parse_refuses_near_misses(kitchen: Scenario, text: str) -> None:
    assert decision_named(text, decisions(kitchen)) is None


def test_cmas_writes_after_saycans_prompt_and_extends_it_as_saycan_does(
    kitchen: Scenario,
) -> None:
    writer = _lines(" go to the table", " pick up the apple", " go to location A", " put down")
    setup = _setup(kitchen, writer)
    outcome = cmas.plan(setup)
    assert (outcome.success, outcome.failure, outcome.actions, outcome.generations) == (
        True,
        None,
        4,
        4,
    )
    start = initial_state(kitchen)
    first = setup.builder.mission_prompt(start, setup.mission.english)
    assert writer.written[0] == first
    table = by_text(kitchen, "go to the table")
    after = attempt(kitchen, start, table)
    step = setup.builder.step_text(0, table, after.perception, start, after.state, goal=None)
    assert writer.written[1] == first + step


def test_cmas_fails_at_a_hallucinated_action(kitchen: Scenario) -> None:
    outcome = cmas.plan(_setup(kitchen, _lines(" go to the table", " grab the apple")))
    assert (outcome.success, outcome.failure, outcome.actions) == (False, Failure.HALLUCINATED, 1)
    assert outcome.steps[-1].written == " grab the apple"
    assert outcome.steps[-1].action is None


def test_cmas_fails_with_wrong_valid_actions_after_the_horizon(kitchen: Scenario) -> None:
    outcome = cmas.plan(_setup(kitchen, ScriptedWriter(lambda prompt: " remain idle\nStep")))
    assert (outcome.success, outcome.failure, outcome.actions) == (False, Failure.WRONG, 7)
    assert "7 steps" in outcome.reason


def test_a_failed_assertion_runs_its_recovery_and_the_program_goes_on(kitchen: Scenario) -> None:
    program = "\n".join(
        [
            "    # 1: go to the apple",
            "    go_to('the table')",
            "    assert holding('the apple'), pick_up('the apple')",
            "    assert at('the table'), go_to('the table')",
            "    go_to('location A')",
            "    put_down()",
        ]
    )
    writer = ScriptedWriter(lambda prompt: program + "\n\ndef next_one():")
    setup = _setup(kitchen, writer)
    outcome = progprompt.plan(setup)
    assert outcome.success, outcome.reason
    assert [s.action for s in outcome.steps] == [
        "go to the table",
        "pick up the apple",
        "go to location A",
        "put down",
    ]
    header = f'def do_the_mission():\n    """Mission: {setup.mission.english}"""'
    assert writer.written[0].endswith(header)


def test_a_failed_assertion_without_recovery_refuses_the_step_it_guards(kitchen: Scenario) -> None:
    program = "\n".join(
        [
            "    go_to('the fridge')",
            "    pick_up('the water bottle')",
            "    assert is_open('the fridge')",
            "    pick_up('the water bottle')",
            "    go_to('location A')",
            "    put_down()",
        ]
    )
    outcome = progprompt.plan(_setup(kitchen, ScriptedWriter(lambda p: program), "water_bottle"))
    assert (outcome.success, outcome.failure, outcome.actions) == (False, Failure.WRONG, 4)
    # As the world does it: picking up from the closed fridge is a no-op with the reason.
    start = initial_state(kitchen)
    there = attempt(kitchen, start, by_text(kitchen, "go to the fridge")).state
    grab = attempt(kitchen, there, by_text(kitchen, "pick up the water bottle"))
    assert grab.state == there
    assert outcome.steps[1].perception == grab.perception
    refused = outcome.steps[2:4]
    assert [s.action for s in refused] == [None, None]
    assert all("is_open('the fridge') failed" in s.perception for s in refused)
    assert outcome.steps[3].written == "    pick_up('the water bottle')"
    assert outcome.steps[-1].perception == "The robot holds nothing to put down."
    assert "program ended" in outcome.reason


@pytest.mark.parametrize(
    "line",
    [
        "    walk('the kitchen')",
        "    go_to(the_fridge)",
        "    go_to('the fridge'",
        "    go_to('the garden')",
        "    pick('up the apple')",
        "    go_to(place='the fridge')",
        "    put_down('the apple')",
        "    assert near('the apple')",
        "    assert holding('the apple'), grab('the apple')",
        "    for place in places: go_to(place)",
        "    go_to('the fridge'); put_down()",
        "    return",
    ],
)
def test_a_line_that_is_no_action_is_a_hallucination_where_it_stands(
    kitchen: Scenario, line: str
) -> None:
    program = "    go_to('the table')\n" + line + "\n    pick_up('the apple')"
    outcome = progprompt.plan(_setup(kitchen, ScriptedWriter(lambda prompt: program)))
    assert (outcome.failure, outcome.actions) == (Failure.HALLUCINATED, 1)
    assert outcome.steps[-1].written == line


def test_the_program_prompt_lists_actions_values_and_examples(kitchen: Scenario) -> None:
    text = progprompt.prompt(kitchen, initial_state(kitchen), "Deliver the pen to location B.")
    assert text.startswith(
        "from actions import go_to <place>, pick_up <object>, put_down, open <container>, "
        "remain_idle\n"
    )
    assert "places = ['the counter', 'the table'," in text
    assert "# The pen is in the drawer." in text
    assert text.count("\ndef ") == 3
    assert "$" not in text
