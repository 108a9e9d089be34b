"""The typed scenario model: a partially known semantic environment plus its missions.

A scenario file (YAML, see :mod:`core.scenario.loader`) is validated into these frozen
pydantic models. Geometry is in metres in a 2D floor frame whose origin is the floor's lower
left corner; every region is an axis-aligned box given by its centre and size. Unknown keys
are errors everywhere (``extra="forbid"``).

Cross-references (an object at an unknown location, a goal naming an unknown object, a
formula whose atoms are not the mission's predicates) are checked by the scenario itself and
reported as :class:`ScenarioReferenceError`, which carries a field path for each problem so that
the loader can point at the right line of the file.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from enum import StrEnum
from typing import Annotated, Literal, TypeVar

from pydantic import (
    AfterValidator,
    BaseModel,
    BeforeValidator,
    ConfigDict,
    Field,
    StringConstraints,
    model_validator,
)

from core.errors import UserError
from core.ltl.ast import atoms
from core.ltl.cosafe import check_cosafe
from core.ltl.dfa import DEFAULT_MAX_APS
from core.ltl.parser import parse
from core.terminal_text import name_reason, unsafe_reason


def _one_line(text: str) -> str:
    reason = name_reason(text)
    if reason is not None:
        raise ValueError(
            f"this text {reason}; names, labels and sub-task texts are one line of printable "
            "text, shown on the operator's terminal, where two of them must never look alike: "
            "write plain spaces, and each word in one script"
        )
    return text


def _prose(text: str) -> str:
    reason = unsafe_reason(text, allowed="\n\t")
    if reason is not None:
        raise ValueError(
            f"this text {reason}; a description may have line breaks and tabs, but no other "
            "control characters"
        )
    return text


Line = Annotated[str, AfterValidator(_one_line)]
"""A name or text shown on one line: no control characters or bidi overrides (checked on
load, so that a scenario file or a session log cannot write escape sequences to a terminal),
no invisible characters and no word of mixed scripts (so two decisions never print alike)."""

Prose = Annotated[str, AfterValidator(_prose)]
"""A description: like :data:`Line`, but line breaks and tabs are allowed."""

Identifier = Annotated[str, StringConstraints(pattern=r"^[A-Za-z_][A-Za-z0-9_]*$")]
"""An id as written in files and formulas: a letter or underscore, then letters, digits, ``_``."""

MAX_METRES = 1000.0
"""The largest floor side, box size, height or robot radius, in metres."""

MIN_RADIUS = 0.01
"""The smallest robot radius, in metres: the reachability grid's cells are half of it."""

MAX_GRID_CELLS = 250_000
"""The most cells the floor may have on the reachability grid (cells half the robot's radius
on a side, :mod:`core.truth.reachability`), which every check of paths builds; the city has
10,800. Past it, checking the scenario alone would take minutes and gigabytes."""

MAX_HORIZON = 100
"""The most decisions a sub-task may get (the paper's T is 7)."""


def _not_a_boolean(value: object) -> object:
    if isinstance(value, bool):
        raise ValueError("expected a number, not true or false")
    return value


Finite = Annotated[float, Field(allow_inf_nan=False), BeforeValidator(_not_a_boolean)]
"""A finite number: a position in metres (whether it lies on the floor is checked with the
rest of the geometry), or an angle. Text YAML reads as a string is taken as a number when it
is one (PyYAML reads ``1e3``, without a dot, as text); ``true`` is not 1."""

Metres = Annotated[
    float, Field(allow_inf_nan=False, gt=0, le=MAX_METRES), BeforeValidator(_not_a_boolean)
]
"""A length in metres: finite, positive and at most :data:`MAX_METRES`."""

Horizon = Annotated[int, Field(strict=True, gt=0, le=MAX_HORIZON)]
"""Decisions per sub-task: a whole number (``true`` is not 1) from 1 to :data:`MAX_HORIZON`."""

Point = tuple[Finite, Finite]
Size = tuple[Metres, Metres]
FieldPath = tuple[str | int, ...]


class _Frozen(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True)


class Region(_Frozen):
    """An axis-aligned box on the floor, given by its centre and its (width, depth)."""

    centre: Point = Field(description="Centre (x, y) in metres, floor frame.")
    size: Size = Field(description="Width along x and depth along y, in metres; positive.")

    @property
    def bounds(self) -> tuple[float, float, float, float]:
        """``(x_min, y_min, x_max, y_max)``."""
        (x, y), (w, d) = self.centre, self.size
        return (x - w / 2, y - d / 2, x + w / 2, y + d / 2)

    def contains(self, point: Point) -> bool:
        """Whether ``point`` lies in the box (boundary included)."""
        x_min, y_min, x_max, y_max = self.bounds
        return x_min <= point[0] <= x_max and y_min <= point[1] <= y_max

    def overlaps(self, other: Region) -> bool:
        """Whether the interiors of the two boxes intersect (touching edges do not count)."""
        a, b = self.bounds, other.bounds
        return a[0] < b[2] and b[0] < a[2] and a[1] < b[3] and b[1] < a[3]


class Floor(_Frozen):
    """The floor: the rectangle ``[0, width] x [0, depth]``; everything must lie on it."""

    size: Size = Field(description="Width along x and depth along y, in metres.")

    def contains(self, region: Region) -> bool:
        """Whether ``region`` lies entirely on the floor."""
        x_min, y_min, x_max, y_max = region.bounds
        return x_min >= 0 and y_min >= 0 and x_max <= self.size[0] and y_max <= self.size[1]


class Location(Region):
    """A named place the robot can go to; objects sit at locations."""

    id: Identifier
    name: Line = Field(min_length=1, description='Noun phrase used in texts, e.g. "the fridge".')


class SemanticObject(_Frozen):
    """An object whose label and location the robot knows in advance."""

    id: Identifier
    label: Line = Field(min_length=1, description='Semantic class, e.g. "Coke can".')
    name: Line = Field(min_length=1, description='Unique noun phrase, e.g. "Coke can 1".')
    location: Identifier = Field(description="Id of the location the object sits at.")
    inside: Identifier | None = Field(
        default=None, description="Id of the container holding it; at the container's location."
    )


class ContainerStatus(StrEnum):
    """The true open/closed status of a container (hidden from the robot until sensed)."""

    OPEN = "open"
    CLOSED = "closed"


class Container(Region):
    """A fridge or drawer: its footprint, the location it is used from, and its true status."""

    id: Identifier
    name: Line = Field(min_length=1, description='Noun phrase used in texts, e.g. "the fridge".')
    location: Identifier = Field(description="Id of the location the robot uses it from.")
    opening: Literal["door", "drawer"] = Field(description="How it opens: hinged door or slide.")
    status: ContainerStatus = Field(description="True status; the robot's belief starts unknown.")
    height: Metres = 1.0


class Solid(Region):
    """A wall or piece of furniture: a footprint the robot cannot drive through."""

    id: Identifier
    label: Line = Field(min_length=1)
    height: Metres = 1.0


class Obstacle(Solid):
    """A static obstacle; ``known: false`` ones are on the true map only, found by sensing."""

    known: bool = Field(description="Whether the robot knows about it before it starts.")


class Robot(_Frozen):
    """The mobile manipulator: start pose and footprint radius (the map inflation)."""

    position: Point = Field(description="Start (x, y); the location containing it is the start.")
    heading: Finite = Field(default=0.0, description="Start yaw in radians.")
    radius: Metres = Field(
        default=0.3, ge=MIN_RADIUS, description="Footprint radius in metres, at least 1 cm."
    )


class Skill(StrEnum):
    """The robot's skills; with the objects and places they apply to they make the decisions."""

    GO_TO = "go_to"
    PICK_UP = "pick_up"
    PUT_DOWN = "put_down"
    OPEN = "open"
    REMAIN_IDLE = "remain_idle"


class Deliver(_Frozen):
    """The object rests (not held) at the location."""

    object: Identifier
    to: Identifier


class Open(_Frozen):
    """The container is open."""

    container: Identifier


class At(_Frozen):
    """The robot is at the location."""

    location: Identifier


class Holding(_Frozen):
    """The robot holds the object."""

    object: Identifier


Condition = Deliver | Open | At | Holding


class Goal(_Frozen):
    """A machine-checkable goal: exactly one of its keys is given.

    ``all`` makes a goal of several: ``all: [{deliver: {object: apple, to: location_A}},
    {deliver: {object: pen, to: location_B}}]`` holds once both objects rest at their
    places, in whichever order they got there (the paper's grouped predicate pi_{A,B}).
    """

    deliver: Deliver | None = None
    open: Open | None = None
    at: At | None = None
    holding: Holding | None = None
    all: tuple[Goal, ...] | None = Field(
        default=None, min_length=1, description="Goals that must all hold together."
    )

    @model_validator(mode="after")
    def _exactly_one(self) -> Goal:
        keys = (self.deliver, self.open, self.at, self.holding, self.all)
        given = [c for c in keys if c is not None]
        if len(given) != 1:
            raise ValueError(
                "a goal needs exactly one of the keys deliver, open, at, holding, all; "
                f"found {len(given)} (list goals that must hold together under all)"
            )
        return self

    @property
    def conditions(self) -> tuple[Condition, ...]:
        """Every condition this goal states (one, or those of all its parts)."""
        if self.all is not None:
            return tuple(c for part in self.all for c in part.conditions)
        keys = (self.deliver, self.open, self.at, self.holding)
        return tuple(condition for condition in keys if condition is not None)


class Predicate(_Frozen):
    """An atomic proposition of an LTL-NL mission: its text, and its goal when checkable."""

    text: Line = Field(min_length=1, description="The natural-language sub-task the LLM sees.")
    goal: Goal | None = Field(
        default=None, description="Machine-checkable goal; without one, the operator judges."
    )
    horizon: Horizon | None = Field(
        default=None,
        description="Decisions T_n for this sub-task (default: the scenario's horizon).",
    )


DIFFICULTIES = ("easy", "medium", "hard")
"""The paper's classes of missions, which a mission's description may start with."""


class Mission(_Frozen):
    """An LTL-NL mission: a co-safe formula over predicate names, and the predicates."""

    id: Identifier
    formula: str = Field(min_length=1, description='Co-safe LTL, e.g. "F pi1 & (!pi1 U pi2)".')
    predicates: dict[Identifier, Predicate]
    description: Prose = ""

    @property
    def difficulty(self) -> str | None:
        """The difficulty the description states by starting with it and a semicolon
        ("Medium; the paper's Fig. 5 mission"), lower case; None if it states none. (Not a
        field of its own: that would change the digest of every scenario already logged.)"""
        first, semicolon, _ = self.description.partition(";")
        word = first.strip().lower()
        return word if semicolon and word in DIFFICULTIES else None

    @property
    def operator_judged(self) -> tuple[str, ...]:
        """Names of the predicates without a goal, which only an operator can judge."""
        return tuple(name for name, p in self.predicates.items() if p.goal is None)


class ScenarioReferenceError(ValueError):
    """Cross-reference problems of a scenario, each with the field path it concerns."""

    def __init__(self, problems: list[tuple[FieldPath, str]]) -> None:
        super().__init__("; ".join(message for _, message in problems))
        self.problems = problems


class Scenario(_Frozen):
    """A mission environment: floor, places, objects, containers, solids, robot and missions."""

    name: Identifier
    description: Prose = ""
    floor: Floor
    locations: tuple[Location, ...] = Field(min_length=1)
    objects: tuple[SemanticObject, ...] = ()
    containers: tuple[Container, ...] = ()
    walls: tuple[Solid, ...] = ()
    furniture: tuple[Solid, ...] = ()
    obstacles: tuple[Obstacle, ...] = ()
    robot: Robot
    skills: tuple[Skill, ...] = Field(min_length=1)
    horizon: Horizon = Field(default=7, description="Decisions per sub-task (paper: T = 7).")
    missions: tuple[Mission, ...] = ()

    @model_validator(mode="after")
    def _cross_references(self) -> Scenario:
        problems = _problems(self)
        if problems:
            raise ScenarioReferenceError(problems)
        return self

    def horizon_of(self, predicate: Predicate) -> int:
        """The decisions a sub-task gets: the predicate's own horizon, else the scenario's."""
        return self.horizon if predicate.horizon is None else predicate.horizon

    def location(self, location_id: str) -> Location:
        """The location with this id (``KeyError`` if there is none)."""
        return _by_id(self.locations, location_id)

    def object(self, object_id: str) -> SemanticObject:
        """The object with this id (``KeyError`` if there is none)."""
        return _by_id(self.objects, object_id)

    def container(self, container_id: str) -> Container:
        """The container with this id (``KeyError`` if there is none)."""
        return _by_id(self.containers, container_id)

    def mission(self, mission_id: str) -> Mission:
        """The mission with this id; a :class:`UserError` listing the ids if there is none."""
        for mission in self.missions:
            if mission.id == mission_id:
                return mission
        known = ", ".join(m.id for m in self.missions) or "none"
        raise UserError(
            f"Scenario {self.name!r} has no mission {mission_id!r}; its missions are: {known}."
        )

    @property
    def start_location(self) -> str | None:
        """Id of the location containing the robot's start position, if any."""
        return next((loc.id for loc in self.locations if loc.contains(self.robot.position)), None)

    @property
    def operator_judged(self) -> tuple[tuple[str, str], ...]:
        """``(mission id, predicate name)`` of every predicate without a goal."""
        return tuple((m.id, name) for m in self.missions for name in m.operator_judged)


_Named = TypeVar("_Named", Location, SemanticObject, Container)


def _by_id(items: tuple[_Named, ...], wanted: str) -> _Named:
    for item in items:
        if item.id == wanted:
            return item
    raise KeyError(wanted)


def _problems(scenario: Scenario) -> list[tuple[FieldPath, str]]:
    return [
        *_duplicate_ids(scenario),
        *_geometry_problems(scenario),
        *_reference_problems(scenario),
        *(p for i, m in enumerate(scenario.missions) for p in _mission_problems(scenario, i, m)),
    ]


def _duplicate_ids(scenario: Scenario) -> list[tuple[FieldPath, str]]:
    everything: dict[str, tuple[Location | SemanticObject | Container | Solid, ...]] = {
        "locations": scenario.locations,
        "objects": scenario.objects,
        "containers": scenario.containers,
        "walls": scenario.walls,
        "furniture": scenario.furniture,
        "obstacles": scenario.obstacles,
    }
    named = {"locations": scenario.locations, "objects": scenario.objects}
    problems = [
        *_repeated(everything, "id", "ids must be unique across the scenario"),
        *_repeated(named, "name", "names must be unique so that decision texts differ"),
    ]
    for index, mission in enumerate(scenario.missions):
        if any(m.id == mission.id for m in scenario.missions[:index]):
            problems.append(
                (("missions", index, "id"), f"the mission id {mission.id!r} is used twice")
            )
    for index, skill in enumerate(scenario.skills):
        if skill in scenario.skills[:index]:
            problems.append((("skills", index), f"the skill {skill.value!r} is listed twice"))
    return problems


def _repeated(
    sections: Mapping[str, Sequence[BaseModel]], attribute: str, rule: str
) -> list[tuple[FieldPath, str]]:
    """A problem for every item whose ``attribute`` an earlier item of ``sections`` has."""
    first: dict[str, str] = {}
    problems: list[tuple[FieldPath, str]] = []
    for section, items in sections.items():
        for index, item in enumerate(items):
            value = getattr(item, attribute)
            if value in first:
                message = f"the {attribute} {value!r} is already used in {first[value]}; {rule}"
                problems.append(((section, index, attribute), message))
            else:
                first[value] = section
    return problems


def _geometry_problems(scenario: Scenario) -> list[tuple[FieldPath, str]]:
    floor = scenario.floor
    width, depth = floor.size
    off_floor = f"lies (partly) outside the floor [0, {width:g}] x [0, {depth:g}]"
    problems: list[tuple[FieldPath, str]] = []
    sections: dict[str, tuple[Region, ...]] = {
        "locations": scenario.locations,
        "containers": scenario.containers,
        "walls": scenario.walls,
        "furniture": scenario.furniture,
        "obstacles": scenario.obstacles,
    }
    for section, regions in sections.items():
        for index, region in enumerate(regions):
            if not floor.contains(region):
                problems.append(
                    (
                        (section, index, "centre"),
                        f"the box at {region.centre} of size {region.size} {off_floor}; "
                        "move it or enlarge the floor",
                    )
                )
    for index, location in enumerate(scenario.locations):
        for earlier in scenario.locations[:index]:
            if location.overlaps(earlier):
                problems.append(
                    (
                        ("locations", index, "centre"),
                        f"location {location.id!r} overlaps location {earlier.id!r}; "
                        "locations must not overlap",
                    )
                )
    resolution = scenario.robot.radius / 2
    cells = math.ceil(width / resolution) * math.ceil(depth / resolution)
    if cells > MAX_GRID_CELLS:
        problems.append(
            (
                ("floor", "size"),
                f"a floor of {width:g} x {depth:g} m has {cells:,} cells of half the robot's "
                f"radius ({resolution:g} m) on a side, more than the {MAX_GRID_CELLS:,} a "
                "scenario may have (the city has 10,800); make the floor smaller or the "
                "robot's radius larger",
            )
        )
    x, y = scenario.robot.position
    if not (0 <= x <= width and 0 <= y <= depth):
        problems.append((("robot", "position"), f"the robot's start position {off_floor}"))
    return problems


def _reference_problems(scenario: Scenario) -> list[tuple[FieldPath, str]]:
    locations = {loc.id for loc in scenario.locations}
    containers = {c.id: c for c in scenario.containers}
    problems: list[tuple[FieldPath, str]] = []
    for index, obj in enumerate(scenario.objects):
        if obj.location not in locations:
            problems.append(
                (("objects", index, "location"), _unknown("location", obj.location, locations))
            )
        if obj.inside is None:
            continue
        container = containers.get(obj.inside)
        if container is None:
            problems.append(
                (("objects", index, "inside"), _unknown("container", obj.inside, set(containers)))
            )
        elif container.location != obj.location:
            problems.append(
                (
                    ("objects", index, "location"),
                    f"object {obj.id!r} is inside {container.id!r}, which is used from "
                    f"{container.location!r}, so its location must be {container.location!r}",
                )
            )
    for index, container in enumerate(scenario.containers):
        if container.location not in locations:
            problems.append(
                (
                    ("containers", index, "location"),
                    _unknown("location", container.location, locations),
                )
            )
    return problems


def _mission_problems(
    scenario: Scenario, index: int, mission: Mission
) -> list[tuple[FieldPath, str]]:
    here: FieldPath = ("missions", index)
    try:
        formula = parse(mission.formula)
        check_cosafe(formula)
    except UserError as error:
        return [((*here, "formula"), error.message)]
    used = atoms(formula)
    if len(used) > DEFAULT_MAX_APS:
        return [
            (
                (*here, "formula"),
                f"the formula has {len(used)} distinct atoms, more than the {DEFAULT_MAX_APS} "
                "a mission may have (its automaton can double in size with each atom); split "
                "the mission into smaller ones",
            )
        ]
    problems: list[tuple[FieldPath, str]] = [
        (
            (*here, "formula"),
            f"the formula uses {name!r}, which is not one of the mission's predicates "
            f"({', '.join(mission.predicates) or 'none'}); define it under predicates",
        )
        for name in sorted(used - set(mission.predicates))
    ]
    for name, predicate in mission.predicates.items():
        if name not in used:
            problems.append(
                (
                    (*here, "predicates", name),
                    f"the predicate {name!r} does not occur in the formula; use it or remove it",
                )
            )
        if predicate.goal is not None:
            problems.extend(
                _goal_problems(scenario, (*here, "predicates", name, "goal"), predicate.goal)
            )
    return problems


def _goal_problems(scenario: Scenario, path: FieldPath, goal: Goal) -> list[tuple[FieldPath, str]]:
    if goal.all is not None:
        return [
            p
            for index, part in enumerate(goal.all)
            for p in _goal_problems(scenario, (*path, "all", index), part)
        ]
    objects = {obj.id for obj in scenario.objects}
    locations = {loc.id for loc in scenario.locations}
    containers = {c.id for c in scenario.containers}
    (condition,) = goal.conditions
    key = {Deliver: "deliver", Open: "open", At: "at", Holding: "holding"}[type(condition)]
    return [
        ((*path, key, field), _unknown(kind, ref, known))
        for field, kind, ref, known in _references(condition, objects, locations, containers)
        if ref not in known
    ]


def _references(
    condition: Condition, objects: set[str], locations: set[str], containers: set[str]
) -> list[tuple[str, str, str, set[str]]]:
    """(field, kind, referenced id, ids of that kind) for each id ``condition`` names."""
    match condition:
        case Deliver(object=obj, to=to):
            return [("object", "object", obj, objects), ("to", "location", to, locations)]
        case Open(container=container):
            return [("container", "container", container, containers)]
        case At(location=location):
            return [("location", "location", location, locations)]
        case Holding(object=obj):
            return [("object", "object", obj, objects)]


def _unknown(kind: str, name: str, known: set[str]) -> str:
    choices = ", ".join(sorted(known)) or "none are defined"
    return f"there is no {kind} {name!r} in this scenario; expected one of: {choices}"
