"""The decision set S: the paper's sizes, a stable order, and the texts the LLM scores."""

import pytest

from core.errors import UserError
from core.scenario.loader import load
from core.scenario.model import Skill
from core.world.decisions import Decision, by_text, decisions, idle


def test_kitchen_has_the_papers_17_decisions() -> None:
    kitchen = decisions(load("kitchen"))
    assert len(kitchen) == 17
    counts = {skill: sum(d.skill is skill for d in kitchen) for skill in Skill}
    assert counts == {
        Skill.GO_TO: 7,
        Skill.PICK_UP: 6,
        Skill.PUT_DOWN: 1,
        Skill.OPEN: 2,
        Skill.REMAIN_IDLE: 1,
    }


def test_city_has_the_papers_13_decisions() -> None:
    city = decisions(load("city"))
    assert len(city) == 13
    assert not any(d.skill is Skill.OPEN for d in city)


def test_order_is_skills_then_file_order_with_texts() -> None:
    kitchen = decisions(load("kitchen"))
    assert kitchen[0] == Decision(Skill.GO_TO, "counter", "go to the counter")
    assert kitchen[3].text == "go to the fridge"
    assert kitchen[10] == Decision(Skill.PICK_UP, "pen", "pick up the pen")
    assert [d.text for d in kitchen[-4:]] == [
        "put down",
        "open the fridge",
        "open the drawer",
        "remain idle",
    ]
    assert decisions(load("kitchen")) == kitchen
    assert len({d.text for d in kitchen}) == len(kitchen)


def test_lookup_by_text_and_idle() -> None:
    kitchen = load("kitchen")
    assert by_text(kitchen, "  Go To The Fridge ") == Decision(
        Skill.GO_TO, "by_fridge", "go to the fridge"
    )
    assert idle(kitchen).text == "remain idle"
    with pytest.raises(UserError, match="'fly away' is not a decision of scenario 'kitchen'"):
        by_text(kitchen, "fly away")


def test_idle_requires_the_skill() -> None:
    kitchen = load("kitchen")
    no_idle = kitchen.model_copy(update={"skills": (Skill.GO_TO,)})
    with pytest.raises(UserError, match="no remain_idle skill"):
        idle(no_idle)
