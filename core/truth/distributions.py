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
}
"""Named distributions: the paper's mix, and each difficulty on its own."""

PHRASINGS = (
    "Deliver {object} to {place}",
    "Move {object} to {place}",
    "Bring {object} to {place}",
    "Take {object} to {place}",
)
"""Ways of saying a delivery; the predicate text is one of these, chosen per predicate."""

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
    phrasings: Sequence[str] = PHRASINGS,
) -> MissionSample:
    """Draw sample ``index`` of ``distribution`` over ``scenario`` with ``seed``.

    ``phrasings`` are the delivery texts to choose from, with ``{object}``, ``{place}`` and
    optionally ``{source}`` (where the object starts: its container, else its location).
    """
    weights = _weights(distribution)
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
    chosen = rng.sample(objects, size)
    predicates = {
        atom: _delivery(scenario, rng, obj, phrasings)
        for atom, obj in zip(atoms, chosen, strict=True)
    }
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


def _delivery(
    scenario: Scenario, rng: random.Random, obj: str, phrasings: Sequence[str]
) -> Predicate:
    spec = scenario.object(obj)
    place = rng.choice([loc for loc in scenario.locations if loc.id != spec.location])
    source = (
        scenario.container(spec.inside).name
        if spec.inside is not None
        else scenario.location(spec.location).name
    )
    text = rng.choice(phrasings).format(object=spec.name, place=place.name, source=source)
    return Predicate(
        text=text[:1].upper() + text[1:],
        goal=Goal(deliver=Deliver(object=obj, to=place.id)),
    )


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
    phrasings: Sequence[str] = PHRASINGS,
) -> tuple[Draw, ...]:
    """Samples ``0, 1, ...`` with their sequence counts; only unique ones if asked.

    With ``unique_only``, samples are drawn until ``n`` have exactly one sub-task sequence
    and one shortest plan per sub-task (kept with their own index, so each stays
    reproducible); a :class:`UserError` says so if ``max_tries`` (default ``50 n + 100``)
    samples do not give enough.
    """
    _weights(distribution)
    tries = 50 * n + 100 if max_tries is None else max_tries
    unreachable = unreachable_locations(scenario)
    kept: list[Draw] = []
    for index in range(tries):
        if len(kept) == n:
            break
        drawn = sample(scenario, distribution, seed, index, phrasings=phrasings)
        sequences = count_sequences(scenario, drawn.mission, unreachable=unreachable)
        if sequences.unique or not unique_only:
            kept.append(Draw(drawn, sequences))
    if len(kept) < n:
        raise UserError(
            f"Only {len(kept)} of {tries} samples of {distribution!r} over {scenario.name!r} "
            f"have a unique feasible plan, fewer than the {n} asked for; ask for fewer, or "
            "use another distribution or scenario."
        )
    return tuple(kept)
