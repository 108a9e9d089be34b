"""The held-out scenario files (``heracles_bench/heldout``) judge the adapted model only if
training never saw their words or phrasings, and only if their ground truth is sound.

For every file: it loads; every predicate has a goal; every mission's ground truth completes
it (unless its description says it is meant to fail); no object label, place name or
container name is in a training part of :mod:`core.truth.vocabulary`; no predicate text is
a training phrasing of any kind filled in with the file's names; every group's horizon is the
scenario's horizon per delivery. The newer files together cover every kind of predicate.
"""

from __future__ import annotations

import re
import string
from collections.abc import Iterable, Sequence
from dataclasses import fields
from functools import cache
from pathlib import Path

import pytest

from core.scenario.loader import load
from core.scenario.model import Goal, Mission, Scenario
from core.truth.ground_truth import mission_truth
from core.truth.predicate_kinds import DEFAULT
from core.truth.vocabulary import CONTAINERS, LETTERED, OBJECTS, PLACES, phrasings

HELDOUT = Path(__file__).parents[2] / "heracles_bench" / "heldout"
FILES = sorted(HELDOUT.glob("*.yaml"))
NEW_FILES = ("depot", "clinic", "quarry")
"""The files written to cover every kind of predicate (the workshop and floodplain came
before kinds existed and hold single deliveries only)."""
MEANT_TO_FAIL = "meant to fail"
"""A mission whose description says this is expected not to be completed."""

KINDS = frozenset(
    {
        "deliver",
        "group_one_place",
        "group_several",
        "open",
        "at",
        "holding",
        "mixed",
    }
)


@cache
def scenario(stem: str) -> Scenario:
    return load(HELDOUT / f"{stem}.yaml")


def missions() -> list[tuple[str, str]]:
    return [(path.stem, mission.id) for path in FILES for mission in scenario(path.stem).missions]


def test_the_new_files_are_there() -> None:
    assert {path.stem for path in FILES} >= {*NEW_FILES, "workshop", "floodplain"}


@pytest.mark.parametrize("stem", [path.stem for path in FILES])
def test_every_predicate_has_a_goal(stem: str) -> None:
    loaded = scenario(stem)
    assert loaded.missions
    for mission in loaded.missions:
        for name, predicate in mission.predicates.items():
            assert predicate.goal is not None, f"{stem}/{mission.id}/{name} has no goal"


@pytest.mark.parametrize(("stem", "mission_id"), missions())
def test_the_ground_truth_completes_every_mission(stem: str, mission_id: str) -> None:
    loaded = scenario(stem)
    mission = loaded.mission(mission_id)
    truth = mission_truth(loaded, mission)
    expected = MEANT_TO_FAIL not in mission.description.lower()
    assert truth.accepted is expected, f"{stem}/{mission_id}: accepted is {truth.accepted}"


def _bare_label(name: str) -> str:
    """An object's name as training would have made it from a label: "the X", "X 2"."""
    words = name.casefold().removeprefix("the ")
    return re.sub(r" \d+$", "", words)


@pytest.mark.parametrize("stem", [path.stem for path in FILES])
def test_no_word_is_a_training_word(stem: str) -> None:
    loaded = scenario(stem)
    objects = {word.casefold() for word in OBJECTS.training}
    places = {word.casefold() for word in (*PLACES.training, *LETTERED.training)}
    containers = {word.casefold() for word in CONTAINERS.training}
    # Generated rooms name a container's place after the container, so either may be either.
    room_words = places | containers
    found = [obj.label for obj in loaded.objects if obj.label.casefold() in objects] + [
        obj.name for obj in loaded.objects if _bare_label(obj.name) in objects
    ]
    found += [loc.name for loc in loaded.locations if loc.name.casefold() in room_words]
    found += [box.name for box in loaded.containers if box.name.casefold() in room_words]
    assert not found, f"{stem} uses training words: {found}"


def _alternation(names: Iterable[str]) -> str:
    ordered = sorted(set(names), key=len, reverse=True)
    return f"(?:{'|'.join(re.escape(name) for name in ordered)})" if ordered else "(?!)"


def _listing(item: str) -> str:
    """Two or more items as :func:`core.truth.predicate_kinds.listed` writes them."""
    return f"{item}(?:, {item})* and {item}"


def _template_pattern(template: str, loaded: Scenario) -> re.Pattern[str]:
    """``template`` as a regex whose placeholders match the scenario's names."""
    obj = _alternation(o.name for o in loaded.objects)
    place = _alternation(loc.name for loc in loaded.locations)
    fillers = {
        "object": obj,
        "place": place,
        "source": _alternation(
            [
                *(loc.name for loc in loaded.locations),
                *(box.name for box in loaded.containers),
            ]
        ),
        "container": _alternation(box.name for box in loaded.containers),
        "objects": _listing(obj),
        "deliveries": _listing(f"{obj} to {place}"),
    }
    parts: list[str] = []
    for literal, field, _, _ in string.Formatter().parse(template):
        parts.append(re.escape(literal))
        if field is not None:
            parts.append(fillers[field])
    return re.compile("".join(parts))


def _training_templates() -> list[tuple[str, str]]:
    """(kind, template) for every training phrasing, and the default ones (trained on in the
    shipped kitchen and city)."""
    found: list[tuple[str, str]] = []
    for part in (phrasings(held_out=False), DEFAULT):
        for field in fields(part):
            templates: Sequence[str] = getattr(part, field.name)
            found += [(field.name, template) for template in templates]
    return found


def _either_first_letter(text: str) -> tuple[str, str]:
    return text, text[:1].swapcase() + text[1:]


def test_the_template_match_catches_a_filled_in_training_phrasing() -> None:
    loaded = scenario("workshop")
    pattern = _template_pattern("{object} goes to {place}", loaded)
    assert any(pattern.fullmatch(t) for t in _either_first_letter("The kettle goes to bay P"))
    group = _template_pattern("Get {deliveries}", loaded)
    assert group.fullmatch("Get the kettle to bay P, the pear to the kiosk and the radio to bay Q")
    assert not group.fullmatch("Get the kettle to bay Q")


@pytest.mark.parametrize("stem", [path.stem for path in FILES])
def test_no_text_is_a_training_phrasing(stem: str) -> None:
    loaded = scenario(stem)
    patterns = [
        (kind, template, _template_pattern(template, loaded))
        for kind, template in _training_templates()
    ]
    found = [
        f"{mission.id}/{name} {predicate.text!r} is {kind} phrasing {template!r}"
        for mission in loaded.missions
        for name, predicate in mission.predicates.items()
        for kind, template, pattern in patterns
        if any(pattern.fullmatch(text) for text in _either_first_letter(predicate.text))
    ]
    assert not found, "\n".join(found)


def _kind(goal: Goal) -> str:
    if goal.all is None:
        for kind in ("deliver", "open", "at", "holding"):
            if getattr(goal, kind) is not None:
                return kind
        raise AssertionError(f"a goal of no kind: {goal}")
    deliveries = [part.deliver for part in goal.all if part.deliver is not None]
    if len(deliveries) < len(goal.all):
        return "mixed"
    return "group_one_place" if len({d.to for d in deliveries}) == 1 else "group_several"


def _kinds(mission: Mission) -> set[str]:
    return {_kind(p.goal) for p in mission.predicates.values() if p.goal is not None}


@pytest.mark.parametrize("stem", NEW_FILES)
def test_every_kind_occurs_in_each_new_file(stem: str) -> None:
    kinds = set[str]().union(*(_kinds(mission) for mission in scenario(stem).missions))
    assert kinds == KINDS, f"{stem} lacks {sorted(KINDS - kinds)}"


def test_the_new_files_group_two_three_and_four_deliveries() -> None:
    sizes: dict[str, set[int]] = {"group_one_place": set(), "group_several": set()}
    for stem in NEW_FILES:
        for mission in scenario(stem).missions:
            for predicate in mission.predicates.values():
                goal = predicate.goal
                if goal is not None and goal.all is not None and _kind(goal) in sizes:
                    sizes[_kind(goal)].add(len(goal.all))
    assert sizes == {"group_one_place": {2, 3, 4}, "group_several": {2, 3, 4}}


@pytest.mark.parametrize("stem", [path.stem for path in FILES])
def test_a_group_gets_the_horizon_per_delivery(stem: str) -> None:
    loaded = scenario(stem)
    for mission in loaded.missions:
        for name, predicate in mission.predicates.items():
            goal = predicate.goal
            if goal is None or goal.all is None:
                continue
            deliveries = sum(part.deliver is not None for part in goal.all)
            assert predicate.horizon == loaded.horizon * deliveries, f"{mission.id}/{name}"
