"""The prompt builder: parts A-E from templates, a prompt that only grows, options at a boundary."""

from hypothesis import given
from hypothesis import strategies as st

from core.llm import prompts
from core.llm.prompts import Step, TaskDescription, build_prompt, option_texts, step_text
from core.scenario.loader import load
from core.scenario.model import Skill
from core.world.decisions import decisions

KITCHEN = load("kitchen")
TASK = TaskDescription("deliver the water bottle to the table", ("open the drawer",))

feedback = st.sampled_from(["", "The fridge is closed.", "The drawer is open and empty."])
steps = st.lists(
    st.builds(Step, st.sampled_from([d.text for d in decisions(KITCHEN)]), feedback), max_size=7
)


def test_the_prompt_has_the_five_parts_with_the_history_last() -> None:
    prompt = build_prompt(KITCHEN, TASK)
    positions = [prompt.index(f"({part})") for part in "ABCED"]
    assert positions == sorted(positions)
    assert prompt.endswith("Actions taken:\n1.")
    assert "$" not in prompt


def test_part_a_lists_every_skill_of_the_scenario() -> None:
    described = prompts._skill_lines()
    assert set(described) == {skill.value for skill in Skill}
    system = prompts.system_part(KITCHEN)
    for skill in KITCHEN.skills:
        assert described[skill.value] in system


def test_part_b_says_where_every_object_starts() -> None:
    environment = prompts.environment_part(KITCHEN)
    assert len(environment.splitlines()) == len(KITCHEN.objects)
    for obj in KITCHEN.objects:
        assert obj.name.lower() in environment.lower()


def test_part_c_states_the_task_and_the_constraints() -> None:
    assert prompts.task_part(TASK) == (
        "Task: deliver the water bottle to the table.\nConstraints: do not open the drawer."
    )
    assert prompts.task_part(TaskDescription("go to the table.")).endswith("Constraints: none.")


@given(steps, st.builds(Step, st.sampled_from(["go to the fridge", "put down"]), feedback))
def test_the_prompt_only_grows_by_the_step_text(history: list[Step], step: Step) -> None:
    before = build_prompt(KITCHEN, TASK, history)
    after = build_prompt(KITCHEN, TASK, [*history, step])
    assert after == before + step_text(len(history) + 1, step)
    assert after.endswith(f"\n{len(history) + 2}.")


def test_options_are_the_decisions_each_after_a_space() -> None:
    options = option_texts(KITCHEN)
    assert len(options) == len(decisions(KITCHEN))
    assert all(option.startswith(" ") and not option.startswith("  ") for option in options)
    assert step_text(1, Step("go to the fridge", "The fridge is closed.")) == (
        " go to the fridge\nThe fridge is closed.\n2."
    )
