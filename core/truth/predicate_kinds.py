"""The kinds of sub-task a sampled mission's predicates can be, and how each is written.

The scenario language has five goals (``docs/scenarios.md``): a delivery, a group of
deliveries that must all hold (``all:``, the paper's grouped predicate), opening a container,
being at a place and holding an object. A distribution draws each predicate's kind from a
mix, then its objects, places or container, then a phrasing of that kind. A group of ``n``
deliveries gets ``n`` times the scenario's horizon, as the paper's granularity experiment
gives its grouped predicates.

Deliveries alone are drawn exactly as before kinds existed (no random number is spent on a
kind), so the paper's distributions, and every calibration draw made of them, are unchanged.
"""

from __future__ import annotations

import random
from collections.abc import Sequence
from dataclasses import dataclass
from enum import StrEnum

from core.errors import UserError
from core.scenario.model import (
    At,
    ContainerStatus,
    Deliver,
    Goal,
    Holding,
    Open,
    Predicate,
    Scenario,
)


class Kind(StrEnum):
    """A kind of predicate goal."""

    DELIVER = "deliver"
    GROUP = "group"
    OPEN = "open"
    AT = "at"
    HOLDING = "holding"


Mix = tuple[tuple[Kind, float], ...]
"""Kinds and their weights; a kind the scenario cannot give (no closed container, too few
objects left) drops out of the draw."""

DELIVERIES: Mix = ((Kind.DELIVER, 1.0),)
"""Single deliveries only: the paper's missions."""

GROUP_SIZES = (2, 2, 3, 4)
"""How many deliveries a group holds, drawn uniformly from these (two most often)."""


@dataclass(frozen=True, slots=True)
class Phrasings:
    """The texts of each kind, with their placeholders.

    ``deliver``: ``{object}``, ``{place}``, ``{source}`` (where the object starts);
    ``group``: ``{deliveries}`` ("the apple to location A and the pen to the table");
    ``group_one_place``: ``{objects}`` ("the apple and the pen") and ``{place}``;
    ``open``: ``{container}``; ``at``: ``{place}``; ``holding``: ``{object}``.
    """

    deliver: tuple[str, ...]
    group: tuple[str, ...]
    group_one_place: tuple[str, ...]
    open: tuple[str, ...]
    at: tuple[str, ...]
    holding: tuple[str, ...]


DEFAULT = Phrasings(
    deliver=(
        "Deliver {object} to {place}",
        "Move {object} to {place}",
        "Bring {object} to {place}",
        "Take {object} to {place}",
    ),
    group=("Deliver {deliveries}, in any order",),
    group_one_place=("Deliver {objects} to {place}",),
    open=("Open {container}",),
    at=("Go to {place} and stay there",),
    holding=("Pick up {object} and keep holding it",),
)
"""The phrasings of missions drawn over a scenario (calibration, benchmarks): the paper's four
ways of saying a delivery, and one plain way of saying each other kind."""


def sentence(phrasing: str, **words: str) -> str:
    """``phrasing`` filled in, with its first letter in capitals."""
    text = phrasing.format(**words)
    return text[:1].upper() + text[1:]


def listed(parts: Sequence[str]) -> str:
    """``a``, ``a and b``, ``a, b and c``."""
    return parts[0] if len(parts) == 1 else f"{', '.join(parts[:-1])} and {parts[-1]}"


def predicates(
    scenario: Scenario,
    rng: random.Random,
    atoms: Sequence[str],
    mix: Mix,
    phrasings: Phrasings,
) -> dict[str, Predicate]:
    """A predicate for each atom, each of a kind drawn from ``mix``; no two share an object,
    a container or (for ``at``) a place, so that no predicate undoes another by its goal."""
    if mix == DELIVERIES:
        chosen = rng.sample([obj.id for obj in scenario.objects], len(atoms))
        return {
            atom: delivery(scenario, rng, obj, phrasings.deliver)
            for atom, obj in zip(atoms, chosen, strict=True)
        }
    draw = _Draw(scenario, rng, phrasings)
    return {atom: draw.predicate(mix) for atom in atoms}


def delivery(
    scenario: Scenario, rng: random.Random, obj: str, phrasings: Sequence[str]
) -> Predicate:
    """Delivering ``obj`` to a place other than where it starts."""
    spec = scenario.object(obj)
    place = rng.choice([loc for loc in scenario.locations if loc.id != spec.location])
    source = (
        scenario.container(spec.inside).name
        if spec.inside is not None
        else scenario.location(spec.location).name
    )
    text = sentence(rng.choice(phrasings), object=spec.name, place=place.name, source=source)
    return Predicate(text=text, goal=Goal(deliver=Deliver(object=obj, to=place.id)))


class _Draw:
    """The objects, containers and places a mission's predicates have not taken yet."""

    def __init__(self, scenario: Scenario, rng: random.Random, phrasings: Phrasings) -> None:
        self.scenario, self.rng, self.phrasings = scenario, rng, phrasings
        self.objects = rng.sample([obj.id for obj in scenario.objects], len(scenario.objects))
        self.closed = [c.id for c in scenario.containers if c.status == ContainerStatus.CLOSED]
        self.places = [loc.id for loc in scenario.locations]

    def predicate(self, mix: Mix) -> Predicate:
        """One predicate of a kind drawn from those of ``mix`` still possible."""
        possible = [(kind, weight) for kind, weight in mix if self._possible(kind)]
        if not possible:
            raise UserError(
                f"Scenario {self.scenario.name!r} has too few objects, places and closed "
                "containers for a predicate each; add some, or draw fewer predicates."
            )
        kind = self.rng.choices([k for k, _ in possible], [w for _, w in possible])[0]
        match kind:
            case Kind.DELIVER:
                return delivery(self.scenario, self.rng, self.objects.pop(), self.phrasings.deliver)
            case Kind.GROUP:
                return self._group()
            case Kind.OPEN:
                return self._open()
            case Kind.AT:
                return self._at()
            case Kind.HOLDING:
                return self._holding()

    def _possible(self, kind: Kind) -> bool:
        match kind:
            case Kind.DELIVER | Kind.HOLDING:
                return bool(self.objects)
            case Kind.GROUP:
                return len(self.objects) >= 2
            case Kind.OPEN:
                return bool(self.closed)
            case Kind.AT:
                return bool(self.places)

    def _group(self) -> Predicate:
        size = min(self.rng.choice(GROUP_SIZES), len(self.objects))
        chosen = [self.objects.pop() for _ in range(size)]
        starts = {self.scenario.object(obj).location for obj in chosen}
        shared = [loc.id for loc in self.scenario.locations if loc.id not in starts]
        if shared and self.rng.random() < 0.5:
            place = self.rng.choice(shared)
            targets = [place] * size
            text = sentence(
                self.rng.choice(self.phrasings.group_one_place),
                objects=listed([self.scenario.object(obj).name for obj in chosen]),
                place=self.scenario.location(place).name,
            )
        else:
            targets = [
                self.rng.choice(
                    [loc.id for loc in self.scenario.locations if loc.id != start.location]
                )
                for start in (self.scenario.object(obj) for obj in chosen)
            ]
            parts = [
                f"{self.scenario.object(obj).name} to {self.scenario.location(to).name}"
                for obj, to in zip(chosen, targets, strict=True)
            ]
            text = sentence(self.rng.choice(self.phrasings.group), deliveries=listed(parts))
        goals = tuple(
            Goal(deliver=Deliver(object=obj, to=to))
            for obj, to in zip(chosen, targets, strict=True)
        )
        return Predicate(text=text, goal=Goal(all=goals), horizon=self.scenario.horizon * size)

    def _open(self) -> Predicate:
        container = self.closed.pop(self.rng.randrange(len(self.closed)))
        text = sentence(
            self.rng.choice(self.phrasings.open), container=self.scenario.container(container).name
        )
        return Predicate(text=text, goal=Goal(open=Open(container=container)))

    def _at(self) -> Predicate:
        place = self.places.pop(self.rng.randrange(len(self.places)))
        text = sentence(
            self.rng.choice(self.phrasings.at), place=self.scenario.location(place).name
        )
        return Predicate(text=text, goal=Goal(at=At(location=place)))

    def _holding(self) -> Predicate:
        obj = self.objects.pop()
        text = sentence(
            self.rng.choice(self.phrasings.holding), object=self.scenario.object(obj).name
        )
        return Predicate(text=text, goal=Goal(holding=Holding(object=obj)))
