"""Procedurally varied scenarios for training: random rooms the scenario validator accepts.

A room has a random floor, three to seven places (a large room eight to twelve, named from
the training vocabulary or by a letter), objects on them or inside containers (closed or
open; a container stands at a place named after it or at one with a name of its own), walls
around it, a robot that often starts where an object lies, and sometimes a place boxed in by
obstacles the robot does not know about, so that sub-tasks there are blocked and go to
Sigma_unc. Every room is reproducible from its seed alone. With ``held_out=True`` the
words come from the held-out vocabulary instead, which is how :func:`room` also serves
evaluation-only rooms.
"""

from __future__ import annotations

import random
from typing import Any

from core.scenario.model import Scenario
from core.truth.vocabulary import CONTAINERS, LETTERED, OBJECTS, PLACES, Words

_PLACE_SIZE = 1.0
_GAP = 0.9
"""Free floor kept between two places' boxes, so the robot (radius 0.3) passes between."""
_MIN_PLACES = 3
"""A room has at least this many places; when its floor is too small for them (about one
seed in a thousand), it grows by a metre each way until they fit."""


LARGE_SHARE = 0.25
"""Share of rooms that are large: 8 to 12 places, 8 to 12 objects, up to 4 containers (|S|
about 40), larger than the shipped rooms and the held-out files written before them."""


NAMED_PLACE_SHARE = 0.35
"""Share of containers that stand at a place with a name of its own (the mailbox at the
mailroom) rather than at a place named after them (the fridge), so that the prompt's "in the
mailbox at the mailroom" is what sends the robot there."""


def room(seed: int, *, held_out: bool = False) -> Scenario:
    """The generated scenario of ``seed`` (no missions; draw them from a distribution)."""
    rng = random.Random(f"heracles-room/{seed}/{held_out}")
    large = rng.random() < LARGE_SHARE
    if large:
        width, depth = rng.uniform(13.0, 20.0), rng.uniform(10.0, 15.0)
        wanted, containers_drawn = rng.randint(8, 12), rng.choice((1, 2, 3, 4))
    else:
        width, depth = rng.uniform(7.0, 14.0), rng.uniform(6.0, 11.0)
        wanted, containers_drawn = rng.randint(3, 7), rng.choice((0, 0, 1, 1, 2))
    boxes = _place_boxes(rng, width, depth, wanted)
    while len(boxes) < _MIN_PLACES:
        width, depth = width + 1.0, depth + 1.0
        boxes = _place_boxes(rng, width, depth, _MIN_PLACES)
    names = _names(rng, len(boxes), held_out)
    n_containers = min(containers_drawn, len(boxes) - 2)
    container_names = _pick(rng, CONTAINERS, n_containers, held_out)
    locations: list[dict[str, Any]] = []
    containers: list[dict[str, Any]] = []
    for index, (centre, place_name) in enumerate(zip(boxes, names, strict=True)):
        location_id = f"place_{index}"
        name = place_name
        if index < n_containers:
            container = container_names[index]
            containers.append(_container(rng, index, location_id, container, centre, depth))
            name = place_name if rng.random() < NAMED_PLACE_SHARE else container
        locations.append(
            {"id": location_id, "name": name, "centre": list(centre), "size": [_PLACE_SIZE] * 2}
        )
    objects = _objects(rng, locations, containers, held_out, rng.randint(8, 12) if large else None)
    scenario: dict[str, Any] = {
        "name": f"room_{seed}" if not held_out else f"heldout_room_{seed}",
        "description": "A generated room for training the scoring model.",
        "floor": {"size": [width, depth]},
        "horizon": 7,
        "skills": [
            "go_to",
            "pick_up",
            "put_down",
            *(["open"] if containers else []),
            "remain_idle",
        ],
        "robot": {"position": _start(rng, boxes, objects, locations, width, depth), "radius": 0.3},
        "locations": locations,
        "objects": objects,
        "containers": containers,
        "walls": _walls(width, depth),
        "obstacles": _blockade(rng, boxes, containers) if rng.random() < 0.3 else [],
    }
    return Scenario.model_validate(scenario)


def _place_boxes(
    rng: random.Random, width: float, depth: float, count: int
) -> list[tuple[float, float]]:
    """Centres of up to ``count`` non-overlapping place boxes, clear of the walls."""
    margin = 0.1 + _GAP + _PLACE_SIZE / 2
    centres: list[tuple[float, float]] = []
    for _ in range(400):
        if len(centres) == count:
            break
        x, y = rng.uniform(margin, width - margin), rng.uniform(margin, depth - margin)
        spacing = _PLACE_SIZE + _GAP
        if all(abs(x - a) >= spacing or abs(y - b) >= spacing for a, b in centres):
            centres.append((round(x, 2), round(y, 2)))
    return centres


def _names(rng: random.Random, count: int, held_out: bool) -> list[str]:
    lettered = rng.random() < 0.4
    pool = _part(LETTERED if lettered else PLACES, held_out)
    if lettered:
        return list(pool[:count]) if count <= len(pool) else _pick(rng, PLACES, count, held_out)
    return _pick(rng, PLACES, count, held_out)


def _part(words: Words, held_out: bool) -> tuple[str, ...]:
    return words.held_out if held_out else words.training


def _pick(rng: random.Random, words: Words, count: int, held_out: bool) -> list[str]:
    return rng.sample(list(_part(words, held_out)), count)


def _container(  # noqa: PLR0917 (the parts of one container spec)
    rng: random.Random,
    index: int,
    location_id: str,
    name: str,
    centre: tuple[float, float],
    depth: float,
) -> dict[str, Any]:
    """A container beside its place: the place's box is where the robot stands to use it."""
    x, y = centre
    side = 0.7 if y + 0.85 + 0.35 < depth - 0.1 else -0.7
    return {
        "id": f"container_{index}",
        "name": name,
        "location": location_id,
        "opening": rng.choice(("door", "drawer")),
        "status": rng.choice(("closed", "closed", "open")),
        "centre": [x, round(y + 0.85 * (1 if side > 0 else -1), 2)],
        "size": [0.6, 0.6],
        "height": round(rng.uniform(0.8, 1.8), 2),
    }


def _objects(
    rng: random.Random,
    locations: list[dict[str, Any]],
    containers: list[dict[str, Any]],
    held_out: bool,
    count: int | None,
) -> list[dict[str, Any]]:
    """``count`` objects (default four to seven) with unique names; repeated labels are
    numbered ("cup 2")."""
    count = rng.randint(4, 7) if count is None else count
    labels = [rng.choice(_part(OBJECTS, held_out)) for _ in range(count)]
    objects = []
    for index, label in enumerate(labels):
        if labels.count(label) > 1:
            name = f"{label} {labels[: index + 1].count(label)}"
        else:
            name = label if label[:1].isupper() else f"the {label}"
        place = rng.choice(locations)
        inside = next((c["id"] for c in containers if c["location"] == place["id"]), None)
        spec: dict[str, Any] = {
            "id": f"object_{index}",
            "label": label,
            "name": name,
            "location": place["id"],
        }
        if inside is not None and rng.random() < 0.7:
            spec["inside"] = inside
        objects.append(spec)
    return objects


def _start(  # noqa: PLR0917 (the room's parts the start is chosen among)
    rng: random.Random,
    boxes: list[tuple[float, float]],
    objects: list[dict[str, Any]],
    locations: list[dict[str, Any]],
    width: float,
    depth: float,
) -> list[float]:
    """The robot's start: often where an object lies (a sub-task whose first step is a pick-up,
    as the city's depot gives), sometimes in another place, else on free floor."""
    draw = rng.random()
    if draw < 0.35:
        held = {o["location"] for o in objects}
        return list(
            rng.choice([b for b, loc in zip(boxes, locations, strict=True) if loc["id"] in held])
        )
    if draw < 0.5:
        return list(rng.choice(boxes))
    for _ in range(200):
        x, y = rng.uniform(0.6, width - 0.6), rng.uniform(0.6, depth - 0.6)
        if all(abs(x - a) > 1.2 or abs(y - b) > 1.2 for a, b in boxes):
            return [round(x, 2), round(y, 2)]
    return list(boxes[0])


def _walls(width: float, depth: float) -> list[dict[str, Any]]:
    return [
        {
            "id": "wall_south",
            "label": "wall",
            "centre": [width / 2, 0.05],
            "size": [width, 0.1],
            "height": 2.5,
        },
        {
            "id": "wall_north",
            "label": "wall",
            "centre": [width / 2, depth - 0.05],
            "size": [width, 0.1],
            "height": 2.5,
        },
        {
            "id": "wall_west",
            "label": "wall",
            "centre": [0.05, depth / 2],
            "size": [0.1, depth],
            "height": 2.5,
        },
        {
            "id": "wall_east",
            "label": "wall",
            "centre": [width - 0.05, depth / 2],
            "size": [0.1, depth],
            "height": 2.5,
        },
    ]


def _blockade(
    rng: random.Random, boxes: list[tuple[float, float]], containers: list[dict[str, Any]]
) -> list[dict[str, Any]]:
    """Four unknown obstacles boxing in one place without a container (the city's cars)."""
    free = boxes[len(containers) :]
    if not free:
        return []
    x, y = rng.choice(free)
    ring = 0.5 + 0.35
    long = _PLACE_SIZE + 2 * ring + 0.2
    sides = (
        ("south", (x, y - ring), (long, 0.3)),
        ("north", (x, y + ring), (long, 0.3)),
        ("west", (x - ring, y), (0.3, long)),
        ("east", (x + ring, y), (0.3, long)),
    )
    return [
        {
            "id": f"debris_{name}",
            "label": "debris",
            "known": False,
            "centre": [round(cx, 2), round(cy, 2)],
            "size": list(size),
            "height": 0.8,
        }
        for name, (cx, cy), size in sides
    ]
