"""Seeded mission distributions D over a scenario: easy, medium and hard LTL-NL formulas.

Following the paper's numerical experiments, a sample first draws a difficulty (the paper's
mix is easy / medium / hard with probabilities 0.2 / 0.1 / 0.7), then a formula template of
that difficulty, then distinct objects and the places to deliver them to, with one of a few
phrasings for each predicate ("Deliver the apple to location A"). Every sample is
reproducible from (scenario, distribution, seed, index) alone: each index gets its own
random generator, seeded by a SHA-256 of those four, so samples neither depend on one
another nor on Python's salted ``hash``.

Templates (``p1`` ... ``pn`` are the predicates):

* easy ``eventually``: ``F p1``;
* medium ``both``: ``F p1 & F p2``; ``before``: ``F p1 & (!p1 U p2)`` (p2 strictly first);
* hard, over four to six predicates: ``sequence``, the paper's nested formula, each done
  once, exclusively, in order; ``chain``, every predicate eventually, in a random total
  order; ``partial``, the paper's Case III shape, a chain with one predicate left free.

:func:`draw` adds to each sample how many sub-task sequences complete it in the world
(:mod:`core.truth.sequences`), and can keep only the samples with a unique feasible plan,
as the paper's theorem assumes. ``both`` and ``partial`` missions have several by design.
"""

from __future__ import annotations

import hashlib
import itertools
import random
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from enum import StrEnum
from functools import reduce

from core.errors import UserError
from core.ltl.ast import Atom, Binary, BinaryOp, Formula, Unary, UnaryOp
from core.ltl.printer import to_string
from core.scenario.model import Deliver, Goal, Mission, Predicate, Scenario
from core.truth import predicate_kinds
from core.truth.predicate_kinds import DELIVERIES, Kind, Mix, Phrasings
from core.truth.reachability import unreachable_locations
from core.truth.sequences import SequenceCount, count_sequences


class Category(StrEnum):
    """Difficulty of a sampled mission."""

    EASY = "easy"
    MEDIUM = "medium"
    HARD = "hard"


DISTRIBUTIONS: dict[str, tuple[tuple[Category, float], ...]] = {
    "paper": ((Category.EASY, 0.2), (Category.MEDIUM, 0.1), (Category.HARD, 0.7)),
    "easy": ((Category.EASY, 1.0),),
    "medium": ((Category.MEDIUM, 1.0),),
    "hard": ((Category.HARD, 1.0),),
    "mixed": ((Category.EASY, 0.2), (Category.MEDIUM, 0.1), (Category.HARD, 0.7)),
    **{name: ((Category.HARD, 1.0),) for name in ("phi_1", "phi_2", "phi_3", "phi_4")},
}
"""Named distributions: the paper's mix, each difficulty on its own, the paper's mix over
every kind of predicate (``mixed``), and the granularity formulas."""

PHRASINGS = predicate_kinds.DEFAULT.deliver
"""Ways of saying a delivery; the predicate text is one of these, chosen per predicate."""

KIND_MIXES: dict[str, Mix] = {
    "mixed": (
        (Kind.DELIVER, 0.5),
        (Kind.GROUP, 0.2),
        (Kind.OPEN, 0.1),
        (Kind.AT, 0.1),
        (Kind.HOLDING, 0.1),
    ),
}
"""Distributions whose predicates are not all single deliveries; every other one draws
deliveries only (:data:`~core.truth.predicate_kinds.DELIVERIES`)."""

GRANULARITY: dict[str, tuple[int, ...]] = {
    "phi_1": (1, 1, 1, 1),
    "phi_2": (2, 1, 1),
    "phi_3": (3, 1),
    "phi_4": (4,),
}
"""The paper's granularity formulas (Table 3): four deliveries, grouped into predicates
1+1+1+1 up to 4, ``F pi1 & ... & F pik``. Sample ``index`` of each delivers the same four
objects to the same places, so the four formulas compare like with like."""

HARD_SIZES = (4, 5, 6)


@dataclass(frozen=True, slots=True)
class MissionSample:
    """One draw from a distribution: where it came from, and the mission itself."""

    distribution: str
    seed: int
    index: int
    category: Category
    template: str
    mission: Mission


def sample(
    scenario: Scenario,
    distribution: str,
    seed: int,
    index: int,
    *,
    phrasings: Phrasings = predicate_kinds.DEFAULT,
    kinds: Mix | None = None,
) -> MissionSample:
    """Draw sample ``index`` of ``distribution`` over ``scenario`` with ``seed``.

    ``phrasings`` are the texts to choose from for each kind of predicate; ``kinds`` the mix
    of kinds (default: the distribution's own, :data:`KIND_MIXES`, else deliveries only).
    """
    weights = _weights(distribution)
    if distribution in GRANULARITY:
        return _grouped(scenario, distribution, seed, index, phrasings)
    rng = random.Random(_seed(scenario.name, distribution, seed, index))
    categories = [category for category, _ in weights]
    category = rng.choices(categories, weights=[w for _, w in weights])[0]
    name, size, build = _template(rng, category)
    objects = [obj.id for obj in scenario.objects]
    if len(objects) < size or len(scenario.locations) < 2:
        raise UserError(
            f"Scenario {scenario.name!r} has {len(objects)} objects and "
            f"{len(scenario.locations)} locations, but {category.value} missions deliver {size} "
            "distinct objects elsewhere; add objects or locations."
        )
    atoms = tuple(f"pi{i}" for i in range(1, size + 1))
    mix = kinds if kinds is not None else KIND_MIXES.get(distribution, DELIVERIES)
    predicates = predicate_kinds.predicates(scenario, rng, atoms, mix, phrasings)
    mission = Mission(
        id=f"{distribution}_{seed}_{index}",
        formula=to_string(build(rng, atoms)),
        predicates=predicates,
        description=f"{category.value} mission ({name}) from the {distribution!r} distribution",
    )
    return MissionSample(distribution, seed, index, category, name, mission)


def _weights(distribution: str) -> tuple[tuple[Category, float], ...]:
    if distribution not in DISTRIBUTIONS:
        raise UserError(
            f"There is no mission distribution {distribution!r}; choose one of "
            f"{', '.join(DISTRIBUTIONS)}."
        )
    return DISTRIBUTIONS[distribution]


def _seed(*parts: object) -> int:
    digest = hashlib.sha256("\x1f".join(str(part) for part in parts).encode()).digest()
    return int.from_bytes(digest[:8], "big")


Build = Callable[[random.Random, Sequence[str]], Formula]


def _template(rng: random.Random, category: Category) -> tuple[str, int, Build]:
    match category:
        case Category.EASY:
            return "eventually", 1, lambda _rng, p: _eventually(p[0])
        case Category.MEDIUM:
            medium: tuple[tuple[str, Build], ...] = (("both", _both), ("before", _before))
            name, build = rng.choice(medium)
            return name, 2, build
        case Category.HARD:
            hard: tuple[tuple[str, Build], ...] = (
                ("sequence", _sequence),
                ("chain", _chain),
                ("partial", _partial),
            )
            name, build = rng.choice(hard)
            return name, rng.choice(HARD_SIZES), build


def _both(_rng: random.Random, p: Sequence[str]) -> Formula:
    return _and(_eventually(p[0]), _eventually(p[1]))


def _before(_rng: random.Random, p: Sequence[str]) -> Formula:
    return _and(_eventually(p[0]), _until(_not(Atom(p[0])), Atom(p[1])))


def _sequence(_rng: random.Random, p: Sequence[str]) -> Formula:
    """The paper's hard example: each predicate once, exclusively, in the order given."""
    none = _not(_or(*(Atom(a) for a in p)))
    formula: Formula | None = None
    for atom in reversed(p):
        alone = _and(Atom(atom), *(_not(Atom(other)) for other in p if other != atom))
        step = alone if formula is None else _and(alone, Unary(UnaryOp.NEXT, formula))
        formula = _until(none, step)
    assert formula is not None
    return formula


def _chain(rng: random.Random, p: Sequence[str]) -> Formula:
    """Every predicate eventually, in a random total order: ``!later U earlier``."""
    order = rng.sample(list(p), len(p))
    orderings = [_until(_not(Atom(b)), Atom(a)) for a, b in itertools.pairwise(order)]
    return _and(*(_eventually(a) for a in p), *orderings)


def _partial(rng: random.Random, p: Sequence[str]) -> Formula:
    """The paper's Case III shape: a total order on all predicates but one, left free."""
    free = rng.choice(list(p))
    ordered = [a for a in p if a != free]
    order = rng.sample(ordered, len(ordered))
    orderings = [_until(_not(Atom(b)), Atom(a)) for a, b in itertools.pairwise(order)]
    return _and(*(_eventually(a) for a in p), *orderings)


def _grouped(
    scenario: Scenario, distribution: str, seed: int, index: int, phrasings: Phrasings
) -> MissionSample:
    """Sample ``index`` of a granularity formula: four deliveries in its grouping."""
    rng = random.Random(f"{scenario.name}/granularity/{seed}/{index}")
    if len(scenario.objects) < 4 or len(scenario.locations) < 2:
        raise UserError(
            f"Scenario {scenario.name!r} has {len(scenario.objects)} objects and "
            f"{len(scenario.locations)} locations, but the granularity missions deliver four "
            "distinct objects elsewhere; add objects or locations."
        )
    todo = [
        (obj.id, rng.choice([loc.id for loc in scenario.locations if loc.id != obj.location]))
        for obj in rng.sample(list(scenario.objects), 4)
    ]
    predicates: dict[str, Predicate] = {}
    for i, size in enumerate(GRANULARITY[distribution], start=1):
        group, todo = todo[:size], todo[size:]
        goals = tuple(Goal(deliver=Deliver(object=obj, to=to)) for obj, to in group)
        parts = [
            f"{scenario.object(obj).name} to {scenario.location(to).name}" for obj, to in group
        ]
        predicates[f"pi{i}"] = Predicate(
            text=(
                f"Deliver {parts[0]}"
                if size == 1
                else predicate_kinds.sentence(
                    phrasings.group[0], deliveries=predicate_kinds.listed(parts)
                )
            ),
            goal=goals[0] if size == 1 else Goal(all=goals),
            horizon=scenario.horizon * size,
        )
    mission = Mission(
        id=f"{distribution}_{seed}_{index}",
        formula=" & ".join(f"F {name}" for name in predicates),
        predicates=predicates,
        description=f"granularity mission {distribution} (four deliveries)",
    )
    return MissionSample(distribution, seed, index, Category.HARD, distribution, mission)


def _eventually(atom: str) -> Formula:
    return Unary(UnaryOp.FINALLY, Atom(atom))


def _not(formula: Formula) -> Formula:
    return Unary(UnaryOp.NOT, formula)


def _until(left: Formula, right: Formula) -> Formula:
    return Binary(BinaryOp.UNTIL, left, right)


def _and(*parts: Formula) -> Formula:
    return reduce(lambda a, b: Binary(BinaryOp.AND, a, b), parts)


def _or(*parts: Formula) -> Formula:
    return reduce(lambda a, b: Binary(BinaryOp.OR, a, b), parts)


@dataclass(frozen=True, slots=True)
class Draw:
    """A sample together with how many sub-task sequences complete it in the world."""

    sample: MissionSample
    sequences: SequenceCount


def draw(
    scenario: Scenario,
    distribution: str,
    seed: int,
    n: int,
    *,
    unique_only: bool = False,
    max_tries: int | None = None,
    phrasings: Phrasings = predicate_kinds.DEFAULT,
) -> tuple[Draw, ...]:
    """Samples ``0, 1, ...`` with their sequence counts; only unique ones if asked.

    With ``unique_only``, samples are drawn until ``n`` have exactly one sub-task sequence
    and one shortest plan per sub-task (kept with their own index, so each stays
    reproducible); a :class:`UserError` says so if ``max_tries`` (default ``50 n + 100``)
    samples do not give enough. Over a distribution with grouped predicates
    (:data:`KIND_MIXES`), whose deliveries may go in either order, one sub-task sequence is
    enough: the canonical plan (the first in decision order) is the ground truth, the one the
    adapter is trained on, and the guarantee covers it as it covers a unique plan. The
    granularity formulas have no unique sequence at all, so they refuse ``unique_only``.
    """
    _weights(distribution)
    if unique_only and distribution in GRANULARITY:
        raise UserError(
            f"The {distribution!r} missions can be done in any order, so none has a unique "
            "sub-task sequence; draw them without asking for unique plans."
        )
    tries = 50 * n + 100 if max_tries is None else max_tries
    unreachable = unreachable_locations(scenario)
    kept: list[Draw] = []
    for index in range(tries):
        if len(kept) == n:
            break
        drawn = sample(scenario, distribution, seed, index, phrasings=phrasings)
        sequences = count_sequences(scenario, drawn.mission, unreachable=unreachable)
        unique = sequences.unique or (distribution in KIND_MIXES and sequences.count == 1)
        if unique or not unique_only:
            kept.append(Draw(drawn, sequences))
    if len(kept) < n:
        raise UserError(
            f"Only {len(kept)} of {tries} samples of {distribution!r} over {scenario.name!r} "
            f"have a unique feasible plan, fewer than the {n} asked for; ask for fewer, or "
            "use another distribution or scenario."
        )
    return tuple(kept)
