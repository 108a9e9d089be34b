"""Training walks: the prompts along ground-truth plans, in the exact text the scorer scores.

A walk is one scoring session of a run, built with the same builder and walk as calibration
(:func:`core.prompt.walk.ground_truth_prompts`): the first prompt, then for every decision
the option text the scorer scores after "Step k:" and what the step appends, so one forward
and backward pass over the whole text covers all of the walk's decisions. The loss is taken
on the option texts only (:attr:`Walk.targets`).

The recipe draws missions from the easy / medium / hard distributions over generated rooms
(:mod:`core.finetune.rooms`) and over the shipped kitchen and city, with the training
phrasings, and walks them in both prompt styles: HERACLEs' sub-task prompts (padded to T as
the paper's runs go, and cut at the goal as the console's runs go) and the whole-mission
prompts of KnowNo and SayCan. Missions that an evaluation draw contains are dropped
(:mod:`core.finetune.split`).
"""

from __future__ import annotations

import random
from collections.abc import Iterator, Sequence
from dataclasses import dataclass

from core.errors import UserError
from core.finetune import rooms, split
from core.finetune.vocabulary import DELIVERY_PHRASINGS, OPENING_PHRASINGS
from core.prompt.builder import PromptBuilder, PromptTemplates, option_text
from core.prompt.walk import Method, PromptedPlan, ground_truth_prompts
from core.scenario.loader import load
from core.scenario.model import ContainerStatus, Goal, Mission, Open, Predicate, Scenario
from core.seeds import TRAINING
from core.truth.distributions import sample
from core.truth.ground_truth import mission_truth
from core.truth.reachability import unreachable_locations
from core.world.decisions import decisions

DIFFICULTY_MIX = (("easy", 0.25), ("medium", 0.3), ("hard", 0.45))
OPENING_SHARE = 0.3
"""Share of drawn missions with one delivery replaced by opening a closed container."""


@dataclass(frozen=True, slots=True)
class Walk:
    """The text of one scoring session along a ground-truth plan, and where its decisions are.

    ``targets`` are ``(start, end)`` character spans of ``text``: each decision's option text
    (with its leading space), which is what the scorer scores and the loss is taken on.
    """

    scenario: str
    mission: split.MissionKey
    method: Method
    padded: bool
    text: str
    targets: tuple[tuple[int, int], ...]


def walk_of(
    scenario: str, mission: split.MissionKey, method: Method, padded: bool, plan: PromptedPlan
) -> Walk:
    """The walk of one prompted plan: prompt, then each option and what it appends."""
    text, targets = plan.prompt, []
    for k, decision in enumerate(plan.plan):
        option = option_text(decision)
        targets.append((len(text), len(text) + len(option)))
        text += plan.appended[k] if k < len(plan.appended) else option
    return Walk(scenario, mission, method, padded, text, tuple(targets))


def mission_walks(
    scenario: Scenario,
    mission: Mission,
    builder: PromptBuilder,
    *,
    method: Method,
    padded: bool,
    unreachable: frozenset[str],
) -> tuple[Walk, ...]:
    """The walks of one mission in one prompt style; none when it has no ground-truth plan."""
    truth = mission_truth(scenario, mission, unreachable=unreachable)
    if not truth.accepted:
        return ()
    plans = ground_truth_prompts(
        scenario, mission, builder, method=method, truth=truth, padded=padded
    )
    key = split.mission_key(scenario.name, mission)
    return tuple(walk_of(scenario.name, key, method, padded, p) for p in plans if p.plan)


@dataclass(frozen=True, slots=True)
class Recipe:
    """What training data to make: how many walks, from how many rooms, in which styles.

    ``mission_share`` is the share of walks in the whole-mission style; the sub-task walks
    are split evenly between padded and cut at the goal. ``shipped_share`` is the share of
    missions drawn over the kitchen and the city rather than generated rooms.
    """

    walks: int = 1200
    rooms: int = 150
    seed: int = TRAINING.default
    mission_share: float = 0.25
    shipped_share: float = 0.3
    opening_share: float = OPENING_SHARE

    def __post_init__(self) -> None:
        if self.seed not in TRAINING:
            raise UserError(
                f"The training seed {self.seed} lies outside the training range "
                f"[{TRAINING.start}, {TRAINING.stop}) (core/seeds.py); pick one inside it."
            )
        if self.walks < 1 or self.rooms < 1:
            raise UserError("Training needs at least one walk and one room.")

    def as_json(self) -> dict[str, object]:
        """The recipe as recorded in the adapter's manifest."""
        return {
            "walks": self.walks,
            "rooms": self.rooms,
            "seed": self.seed,
            "mission_share": self.mission_share,
            "shipped_share": self.shipped_share,
            "opening_share": self.opening_share,
            "difficulty_mix": dict(DIFFICULTY_MIX),
            "phrasings": len(DELIVERY_PHRASINGS.training),
            "opening_phrasings": len(OPENING_PHRASINGS.training),
        }


def with_opening(
    scenario: Scenario, mission: Mission, rng: random.Random, phrasings: Sequence[str]
) -> Mission:
    """``mission`` with one of its predicates replaced by opening a closed container of the room
    (unchanged in a room without one). The distributions draw deliveries only; these missions
    teach the open skill as a sub-task of its own."""
    closed = [c for c in scenario.containers if c.status == ContainerStatus.CLOSED]
    if not closed:
        return mission
    atom = rng.choice(sorted(mission.predicates))
    container = rng.choice(closed)
    text = rng.choice(phrasings).format(container=container.name)
    opening = Predicate(
        text=text[:1].upper() + text[1:], goal=Goal(open=Open(container=container.id))
    )
    return Mission(
        id=mission.id,
        formula=mission.formula,
        predicates={**mission.predicates, atom: opening},
        description=mission.description,
    )


class _Room:
    """A scenario with its builder and blocked places, made once and drawn from many times."""

    def __init__(self, scenario: Scenario, templates: PromptTemplates) -> None:
        self.scenario = scenario
        self.builder = PromptBuilder(scenario, decisions(scenario), templates)
        self.unreachable = unreachable_locations(scenario)


def training_walks(recipe: Recipe, templates: PromptTemplates) -> tuple[Walk, ...]:
    """``recipe.walks`` walks in a shuffled order fixed by the recipe's seed."""
    rng = random.Random(f"heracles-training/{recipe.seed}")
    shipped = [_Room(load(name), templates) for name in split.SHIPPED]
    generated = [_Room(rooms.room(recipe.seed + index), templates) for index in range(recipe.rooms)]
    excluded = split.evaluation_keys()
    walks: list[Walk] = []
    seen: set[str] = set()
    for walk in _stream(rng, recipe, shipped, generated, excluded):
        if walk.text not in seen:
            seen.add(walk.text)
            walks.append(walk)
        if len(walks) == recipe.walks:
            break
    rng.shuffle(walks)
    return tuple(walks)


ROOM_DRAWS = 60
"""Draws a room gets to yield a walk before the stream moves on. Most of the city's draws have
no plan (its debris cuts location C off); redrawing in the same room keeps its share of the
walks at what :attr:`Recipe.shipped_share` names instead of a third of it."""


def _stream(
    rng: random.Random,
    recipe: Recipe,
    shipped: Sequence[_Room],
    generated: Sequence[_Room],
    excluded: frozenset[split.MissionKey],
) -> Iterator[Walk]:
    """Walks of random missions: a room and a difficulty, then draws in that room until one
    yields a walk (at most :data:`ROOM_DRAWS`); missions an evaluation draw holds are skipped."""
    difficulties = [d for d, _ in DIFFICULTY_MIX]
    weights = [w for _, w in DIFFICULTY_MIX]
    index = 0
    for _ in range(4 * recipe.walks):
        room = rng.choice(shipped) if rng.random() < recipe.shipped_share else rng.choice(generated)
        difficulty = rng.choices(difficulties, weights)[0]
        for _ in range(ROOM_DRAWS):
            index += 1
            walks = _drawn_walks(
                rng, recipe, room, difficulty=difficulty, index=index, excluded=excluded
            )
            if walks:
                yield from walks
                break


def _drawn_walks(
    rng: random.Random,
    recipe: Recipe,
    room: _Room,
    *,
    difficulty: str,
    index: int,
    excluded: frozenset[split.MissionKey],
) -> tuple[Walk, ...]:
    """The walks of draw ``index`` in ``room``: one sub-task walk of the mission, or all of its
    whole-mission walks; none when the draw fails, has no plan or is an evaluation mission."""
    try:
        drawn = sample(
            room.scenario, difficulty, recipe.seed, index, phrasings=DELIVERY_PHRASINGS.training
        ).mission
    except UserError:
        return ()
    if split.mission_key(room.scenario.name, drawn) in excluded:
        return ()
    if rng.random() < recipe.opening_share:
        drawn = with_opening(room.scenario, drawn, rng, OPENING_PHRASINGS.training)
    method: Method = "knowno" if rng.random() < recipe.mission_share else "heracles"
    padded = method == "heracles" and rng.random() < 0.5
    walks = mission_walks(
        room.scenario,
        drawn,
        room.builder,
        method=method,
        padded=padded,
        unreachable=room.unreachable,
    )
    if method == "heracles" and walks:
        return (rng.choice(walks),)
    return walks
