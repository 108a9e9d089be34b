"""Training groundings: a sub-task text, the grounding prompt, and the sentence of its goal.

Goal grounding (:mod:`core.goal_grounding`) scores each candidate goal's canonical sentence
after the grounding prompt. A training grounding is that prompt followed by the true goal's
sentence, the loss taken on the sentence only, as a walk's is on its decisions; the adapter
learns it beside planning (one adapter). The texts are single predicates of every kind drawn
as the ``mixed`` distribution draws them, in the training phrasings, over the same generated
rooms and shipped scenarios as the walks. Texts with a single candidate teach nothing (their
one goal scores 1) and are skipped, as are texts whose true goal is not among their
candidates, goals that hold at the start, and every pair a grounding calibration of a shipped
scenario draws (the first :data:`EXCLUDED_PAIRS` of :data:`core.seeds.GROUNDING`'s default
seed). The evaluation pairs of ``heracles bench grounding`` are written in the held-out
phrasings, which training never uses.
"""

from __future__ import annotations

import random
from collections.abc import Sequence
from dataclasses import dataclass
from functools import cache
from typing import TypeVar

from core.errors import UserError
from core.finetune import rooms, split
from core.finetune.data import TRAINING_PHRASINGS
from core.finetune.recipe import Recipe
from core.goal_grounding.calibration import draw_pairs, drawn_pair
from core.goal_grounding.candidates import candidates_of, same_goal
from core.goal_grounding.grounder import GroundingTemplate, grounding_prompt
from core.scenario.loader import load
from core.scenario.model import Goal, Scenario
from core.seeds import GROUNDING

EXCLUDED_PAIRS = 1000
"""Pairs of each shipped scenario's default grounding draw kept out of training: ten times
what a grounding is calibrated on by default."""

W = TypeVar("W")
G = TypeVar("G")

_DRAWS_PER_GROUNDING = 20
"""Draws a room gets to give one training grounding before the stream moves on."""


@dataclass(frozen=True, slots=True)
class TrainingGrounding:
    """The text of one grounding to learn: the prompt and the true goal's sentence.

    ``targets`` holds the one ``(start, end)`` character span of ``text`` the loss is taken
    on: the sentence with its leading space, as the grounder scores it.
    """

    scenario: str
    request: str
    """The sub-task text being grounded."""
    goal: Goal
    text: str
    targets: tuple[tuple[int, int], ...]


@cache
def excluded_pairs() -> frozenset[tuple[str, str]]:
    """(scenario, text) of every pair a shipped scenario's grounding calibration draws."""
    keys: set[tuple[str, str]] = set()
    for name in split.SHIPPED:
        scenario = load(name)
        keys.update(
            (name, pair.text) for pair in draw_pairs(scenario, GROUNDING.default, EXCLUDED_PAIRS)
        )
    return frozenset(keys)


def training_groundings(
    recipe: Recipe, template: GroundingTemplate
) -> tuple[TrainingGrounding, ...]:
    """``recipe.groundings`` groundings over the recipe's rooms, in an order fixed by its
    seed; none when the recipe asks for none."""
    if recipe.groundings == 0:
        return ()
    rng = random.Random(f"heracles-groundings/{recipe.seed}")
    shipped = [load(name) for name in split.SHIPPED]
    generated = [rooms.room(recipe.seed + index) for index in range(recipe.rooms)]
    skipped = set(excluded_pairs())
    made: list[TrainingGrounding] = []
    for _ in range(4 * recipe.groundings):
        room = rng.choice(shipped) if rng.random() < recipe.shipped_share else rng.choice(generated)
        found = _grounding(rng, room, template, skipped)
        if found is not None:
            skipped.add((found.scenario, found.request))
            made.append(found)
            if len(made) == recipe.groundings:
                break
    return tuple(made)


def _grounding(
    rng: random.Random, room: Scenario, template: GroundingTemplate, skipped: set[tuple[str, str]]
) -> TrainingGrounding | None:
    """One grounding drawn in ``room`` whose (scenario, text) is not ``skipped``, or None when
    :data:`_DRAWS_PER_GROUNDING` draws gave none worth learning."""
    for _ in range(_DRAWS_PER_GROUNDING):
        pair = drawn_pair(room, rng, TRAINING_PHRASINGS)
        if pair is None or (room.name, pair.text) in skipped:
            continue
        try:
            found = candidates_of(room, pair.text)
        except UserError:
            continue
        sentence = next((c.sentence for c in found if same_goal(c.goal, pair.goal)), None)
        if sentence is None or len(found) < 2:
            continue
        prompt = grounding_prompt(room, pair.text, template)
        option = " " + sentence
        return TrainingGrounding(
            room.name,
            pair.text,
            pair.goal,
            prompt + option,
            ((len(prompt), len(prompt) + len(option)),),
        )
    return None


def interleaved(walks: Sequence[W], groundings: Sequence[G], seed: int) -> list[W | G]:
    """``walks`` in their order with ``groundings`` spread among them at places fixed by
    ``seed``, so that adding groundings leaves the walks' own order as it was."""
    rng = random.Random(f"heracles-interleave/{seed}")
    places = sorted(rng.randrange(len(walks) + 1) for _ in groundings)
    mixed: list[W | G] = []
    start = 0
    for place, grounding in zip(places, groundings, strict=True):
        mixed.extend(walks[start:place])
        mixed.append(grounding)
        start = place
    mixed.extend(walks[start:])
    return mixed
