"""Prompts: the paper's parts in order, growth by s + p, constraints, and template errors."""

from __future__ import annotations

import shutil
from pathlib import Path

import pytest

from core.errors import UserError
from core.prompt.builder import PromptBuilder, load_templates, option_text
from core.scenario.loader import load
from core.scenario.model import Scenario
from core.world.decisions import by_text, decisions
from core.world.outcome import Done
from core.world.state import SymbolicState, initial_state
from core.world.symbolic import apply

SCENARIOS = Path(__file__).parents[2] / "scenarios"


@pytest.fixture(scope="module")
def kitchen() -> Scenario:
    return load(SCENARIOS / "kitchen.yaml")


def _builder(scenario: Scenario) -> PromptBuilder:
    return PromptBuilder(scenario, decisions(scenario), load_templates())


WATER = "Deliver the water bottle to location B"


def test_parts_come_in_the_papers_order_and_end_at_the_first_cue(kitchen: Scenario) -> None:
    prompt = _builder(kitchen).subtask_prompt(initial_state(kitchen), WATER, [])
    marks = [
        "- go to the counter",
        "The environment at the start:",
        "Two examples, in another room",
        "Task: Deliver the water bottle to location B.",
    ]
    positions = [prompt.index(m) for m in marks] + [prompt.rindex("\nNow: The robot")]
    assert positions == sorted(positions)
    assert prompt.endswith("\nStep 1:")
    assert "The water bottle is in the fridge; whether the fridge is open is unknown." in prompt
    assert all(f"- {d.text}\n" in prompt for d in decisions(kitchen))


def test_the_worked_example_has_the_form_of_a_real_subtask(kitchen: Scenario) -> None:
    prompt = _builder(kitchen).subtask_prompt(initial_state(kitchen), WATER, [])
    example = prompt[prompt.index("examples, in another room") : prompt.index(f"Task: {WATER}")]
    assert "The environment at the start:" in example
    assert "Forbidden until the task is done: " in example
    assert "Now: The robot is at its start position and holds nothing." in example
    assert "The fridge is closed." in example
    assert "The fridge is open; inside it: " in example
    assert "Step 1: go to " in example
    assert example.rstrip().endswith("Step 7: remain idle")


def test_unsafe_predicates_become_forbidden_tasks(kitchen: Scenario) -> None:
    prompt = _builder(kitchen).subtask_prompt(
        initial_state(kitchen),
        "Deliver Coke can 2 to location A",
        ["Deliver the apple to location A."],
    )
    assert "Task: Deliver Coke can 2 to location A." in prompt
    assert "Forbidden until the task is done: Deliver the apple to location A." in prompt


def _walk(scenario: Scenario, state: SymbolicState, texts: list[str]) -> list[tuple]:
    steps = []
    for text in texts:
        decision = by_text(scenario, text)
        outcome = apply(scenario, state, decision)
        assert isinstance(outcome, Done)
        steps.append((decision, outcome.perception, state, outcome.state))
        state = outcome.state
    return steps


def test_each_step_appends_decision_perception_and_next_cue(kitchen: Scenario) -> None:
    builder = _builder(kitchen)
    state = initial_state(kitchen)
    prompt = builder.subtask_prompt(state, WATER, [])
    plan = [
        "go to the fridge",
        "open the fridge",
        "pick up the water bottle",
        "go to location B",
        "put down",
    ]
    for k, (decision, perception, before, after) in enumerate(_walk(kitchen, state, plan)):
        addition = builder.step_text(k, decision, perception, before, after, goal=None)
        assert addition.startswith(option_text(decision) + "\n")
        assert addition.endswith(f"Step {k + 2}:")
        prompt += addition
    assert prompt.endswith(
        "Step 1: go to the fridge\nThe fridge is closed.\n"
        "Step 2: open the fridge\nThe fridge is open; inside it: the water bottle.\n"
        "Step 3: pick up the water bottle\nThe robot holds the water bottle.\n"
        "Step 4: go to location B\n"
        "Step 5: put down\nThe water bottle is at location B.\nStep 6:"
    )


def test_a_later_subtask_starts_from_the_current_status(kitchen: Scenario) -> None:
    builder = _builder(kitchen)
    plan = ["go to the table", "pick up Coke can 2", "go to location A", "put down"]
    *_, (_, _, _, after) = _walk(kitchen, initial_state(kitchen), plan)
    prompt = builder.subtask_prompt(after, "Deliver the apple to location A", [])
    assert prompt.endswith(
        "Now: The robot is at location A and holds nothing. Coke can 2 is at location A.\nStep 1:"
    )


def test_the_full_status_marks_what_lies_where_the_robot_stands(kitchen: Scenario) -> None:
    adapted = Path(__file__).parents[2] / "core" / "llm" / "adapted" / "templates"
    builder = PromptBuilder(kitchen, decisions(kitchen), load_templates(adapted))
    plan = ["go to the table", "pick up Coke can 2", "go to the fridge", "put down"]
    *_, (_, _, _, after) = _walk(kitchen, initial_state(kitchen), plan)
    prompt = builder.subtask_prompt(after, "Deliver the apple to location A", [])
    assert prompt.endswith(
        "Now: The robot is at the fridge and holds nothing. Coke can 1 is at the counter. "
        "Coke can 2 is at the fridge, with the robot. "
        "The water bottle is in the fridge, at the robot's place. The pen is in the drawer. "
        "The tin can is at the shelf. The apple is at the table. The fridge is closed.\nStep 1:"
    )
    start = builder.subtask_prompt(initial_state(kitchen), WATER, [])
    assert "with the robot" not in start
    assert "at the robot's place" not in start


def test_the_mission_prompt_replaces_the_task(kitchen: Scenario) -> None:
    prompt = _builder(kitchen).mission_prompt(
        initial_state(kitchen), "Eventually complete the task 'x'."
    )
    assert "Mission: Eventually complete the task 'x'.\n" in prompt
    assert "Task: Deliver the apple" not in prompt


def test_the_digest_follows_the_template_texts(tmp_path: Path) -> None:
    shipped = Path(__file__).parents[2] / "core" / "prompt" / "templates"
    copy = tmp_path / "templates"
    shutil.copytree(shipped, copy)
    assert load_templates(copy).digest == load_templates().digest
    (copy / "example.txt").write_text("No example.\n")
    assert load_templates(copy).digest != load_templates().digest


def test_missing_template_names_the_file(tmp_path: Path) -> None:
    with pytest.raises(UserError, match=r"system\.txt: prompt template missing"):
        load_templates(tmp_path)


def test_unknown_placeholder_is_a_user_error(tmp_path: Path, kitchen: Scenario) -> None:
    shipped = Path(__file__).parents[2] / "core" / "prompt" / "templates"
    copy = tmp_path / "templates"
    shutil.copytree(shipped, copy)
    (copy / "system.txt").write_text("Actions: $actions and $nonsense\n")
    with pytest.raises(UserError, match=r"system\.txt uses a placeholder that is not available"):
        PromptBuilder(kitchen, decisions(kitchen), load_templates(copy))
