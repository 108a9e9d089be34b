"""Training walks: the prompts along ground-truth plans, in the exact text the scorer scores.

A walk is one scoring session of a run, built with the same builder and walk as calibration
(:func:`core.prompt.walk.ground_truth_prompts`): the first prompt, then for every decision
the option text the scorer scores after "Step k:" and what the step appends, so one forward
and backward pass over the whole text covers all of the walk's decisions. The loss is taken
on the option texts only (:attr:`Walk.targets`).

The recipe draws missions from the easy / medium / hard distributions over generated rooms
(:mod:`core.finetune.rooms`) and over the shipped kitchen and city, with predicates of every
kind (:data:`core.finetune.recipe.KIND_MIX`: deliveries, groups of them, openings, being at a
place, holding) in the training phrasings, and walks them in both prompt styles: HERACLEs'
sub-task prompts (padded to T as the paper's runs go, and cut at the goal as the console's
runs go) and the whole-mission
prompts of KnowNo and SayCan. Some sub-task walks also enter as a twin with a slip: one
decision the world refuses (its preconditions fail, so it is a no-op whose perception says
why), untrained, and the ground-truth plan after it, so the adapter learns to recover from a
refusal, which no ground-truth plan contains. Missions that an evaluation draw contains are dropped
(:mod:`core.finetune.split`).
"""

from __future__ import annotations

import random
from collections.abc import Iterator, Sequence
from dataclasses import dataclass

from core.errors import UserError
from core.finetune import rooms, split
from core.finetune.recipe import DIFFICULTY_MIX, Recipe
from core.prompt.builder import PromptBuilder, PromptTemplates, option_text
from core.prompt.style import PromptStyle
from core.prompt.walk import PromptedPlan, ground_truth_prompts, walk_plan
from core.scenario.loader import load
from core.scenario.model import Scenario, Skill
from core.truth.distributions import sample
from core.truth.ground_truth import mission_truth
from core.truth.reachability import unreachable_locations
from core.truth.vocabulary import phrasings
from core.world.decisions import Decision, decisions
from core.world.outcome import Blocked
from core.world.state import SymbolicState
from core.world.symbolic import apply


@dataclass(frozen=True, slots=True)
class Walk:
    """The text of one scoring session along a ground-truth plan, and where its decisions are.

    ``targets`` are ``(start, end)`` character spans of ``text``: each decision's option text
    (with its leading space), which is what the scorer scores and the loss is taken on.
    """

    scenario: str
    mission: split.MissionKey
    method: PromptStyle
    padded: bool
    text: str
    targets: tuple[tuple[int, int], ...]


def walk_of(
    scenario: str,
    mission: split.MissionKey,
    method: PromptStyle,
    padded: bool,
    plan: PromptedPlan,
    *,
    untrained: int | None = None,
) -> Walk:
    """The walk of one prompted plan: prompt, then each option and what it appends; the loss
    is taken on every decision but ``untrained`` (a slip's index)."""
    text, targets = plan.prompt, []
    for k, decision in enumerate(plan.plan):
        option = option_text(decision)
        if k != untrained:
            targets.append((len(text), len(text) + len(option)))
        text += plan.appended[k] if k < len(plan.appended) else option
    return Walk(scenario, mission, method, padded, text, tuple(targets))


def slipped(
    scenario: Scenario,
    builder: PromptBuilder,
    options: Sequence[Decision],
    padded: PromptedPlan,
    cut: PromptedPlan,
    *,
    rng: random.Random,
    keep_padding: bool,
    slip_share: float,
    grab_share: float,
) -> tuple[PromptedPlan, int] | None:
    """A sub-task's plan with a slip inserted before one of its steps, and the slip's index;
    None when no slip is drawn, the horizon leaves no step to spare or nothing is refused.

    ``padded`` and ``cut`` are the same sub-task's plan padded to T and cut at its goal. The
    slip takes one of the padding's idle steps, so the sub-task still ends within T. Where
    the plan opens a container, the slip is (in ``grab_share`` of the walks) picking up what
    lies in it, the error the adapter made on hard missions (docs/finetune.md); otherwise (in
    ``slip_share`` of the walks) any decision refused on the way.
    """
    horizon, length = len(padded.plan), len(cut.plan)
    if length >= horizon:
        return None
    candidates: list[tuple[int, Decision]] = []
    grabs: list[tuple[int, Decision]] = []
    state = cut.start
    for k, step in enumerate(cut.plan):
        refused = [d for d in options if isinstance(apply(scenario, state, d), Blocked)]
        candidates.extend((k, d) for d in refused)
        if step.skill is Skill.OPEN:
            grabs.extend((k, d) for d in refused if _lies_in(state, d, step.argument))
        outcome = apply(scenario, state, step)
        assert not isinstance(outcome, Blocked), "ground-truth plans only use applicable decisions"
        state = outcome.state
    if grabs and rng.random() < grab_share:
        k, slip = rng.choice(grabs)
    elif candidates and rng.random() < slip_share:
        k, slip = rng.choice(candidates)
    else:
        return None
    plan = padded.plan if keep_padding else cut.plan
    inserted = (*plan[:k], slip, *plan[k:])[: horizon if keep_padding else length + 1]
    prompted, _ = walk_plan(scenario, builder, cut.prompt, inserted, cut.start, goal=cut.goal)
    return prompted, k


def walked(
    rng: random.Random, pairs: Sequence[tuple[PromptedPlan, PromptedPlan]], standing_weight: float
) -> tuple[PromptedPlan, PromptedPlan]:
    """The sub-task (padded, cut) that becomes a mission's walk: drawn with weight
    ``standing_weight`` where its first decision acts at the robot's place, 1 where it goes
    somewhere first (:data:`core.finetune.recipe.STANDING_WEIGHT` says why)."""
    weights = [standing_weight if c.plan[0].skill is not Skill.GO_TO else 1.0 for _, c in pairs]
    return rng.choices(pairs, weights)[0]


def _lies_in(state: SymbolicState, decision: Decision, container: str | None) -> bool:
    """Whether ``decision`` picks up an object inside ``container``."""
    if decision.skill is not Skill.PICK_UP or decision.argument is None:
        return False
    place = state.place_of(decision.argument)
    return place is not None and place.container == container


TRAINING_PHRASINGS = phrasings(held_out=False)

TRUTH_SEARCH_LIMIT = 300
"""States the ground truth may visit past a sub-task's horizon. Training only needs to know
that a sub-task cannot be done within it (it joins Sigma_unc either way), not whether it could
be done later; with the kinds' unsafe sets (be at the place the delivery needs, hold the
object to deliver) that search past the horizon cost seconds a mission at the default limit."""


class _Room:
    """A scenario with its builder and blocked places, made once and drawn from many times."""

    def __init__(self, scenario: Scenario, templates: PromptTemplates) -> None:
        self.scenario = scenario
        self.options = decisions(scenario)
        self.builder = PromptBuilder(scenario, self.options, templates)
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


ROOM_DRAWS = 200
"""Draws a room gets to yield a walk before the stream moves on. Most of the city's draws have
no plan (its debris cuts location C off, and a mixed draw's "be at" goals often clash with its
order); redrawing in the same room keeps its share of the walks at what
:attr:`Recipe.shipped_share` names instead of a fraction of it (60 draws left it 29 walks of
150 at a share of 0.6, against 44 with 200; adapter ba04 was made with 60)."""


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
    """The walks of draw ``index`` in ``room``: one sub-task walk of the mission (and its twin
    with a slip, when one is drawn: the slip never takes the place of the clean walk's
    decision), or all of its whole-mission walks; none when the draw fails, has no plan or is
    an evaluation mission."""
    try:
        drawn = sample(
            room.scenario,
            difficulty,
            recipe.seed,
            index,
            phrasings=TRAINING_PHRASINGS,
            kinds=recipe.kinds,
        ).mission
    except UserError:
        return ()
    if split.mission_key(room.scenario.name, drawn) in excluded:
        return ()
    truth = mission_truth(
        room.scenario, drawn, unreachable=room.unreachable, search_limit=TRUTH_SEARCH_LIMIT
    )
    if not truth.accepted:
        return ()
    key = split.mission_key(room.scenario.name, drawn)
    if rng.random() < recipe.mission_share:
        plans = ground_truth_prompts(
            room.scenario,
            drawn,
            room.builder,
            method=PromptStyle.MISSION,
            truth=truth,
            padded=False,
        )
        return tuple(
            walk_of(room.scenario.name, key, PromptStyle.MISSION, False, p) for p in plans if p.plan
        )
    keep_padding = rng.random() < 0.5
    both = [
        ground_truth_prompts(room.scenario, drawn, room.builder, truth=truth, padded=padded)
        for padded in (True, False)
    ]
    pairs = [(padded, cut) for padded, cut in zip(*both, strict=True) if cut.plan]
    if not pairs:
        return ()
    padded, cut = walked(rng, pairs, recipe.standing_weight)
    found = slipped(
        room.scenario,
        room.builder,
        room.options,
        padded,
        cut,
        rng=rng,
        keep_padding=keep_padding,
        slip_share=recipe.slip_share,
        grab_share=recipe.grab_share,
    )
    walk = walk_of(
        room.scenario.name, key, PromptStyle.SUBTASKS, keep_padding, padded if keep_padding else cut
    )
    if found is None:
        return (walk,)
    plan, slip = found
    return (
        walk,
        walk_of(room.scenario.name, key, PromptStyle.SUBTASKS, keep_padding, plan, untrained=slip),
    )
