"""The robot's symbolic state: where it is, what it holds, where every object rests, which
containers are open and which it has sensed.

The robot knows where every object is, but not whether a container is open: its belief
about a container is unknown until it arrives at the container's location (or opens it).
"""

from __future__ import annotations

from dataclasses import dataclass

from core.scenario.model import ContainerStatus, Scenario


@dataclass(frozen=True, slots=True)
class Place:
    """Where an object rests: a location, and the container there if it is inside one."""

    location: str
    container: str | None = None


@dataclass(frozen=True, slots=True)
class SymbolicState:
    """Robot location (None before it first goes anywhere named), held object, object
    places (``None`` for the held one), truly open containers, containers sensed so far."""

    robot: str | None
    holding: str | None
    places: tuple[tuple[str, Place | None], ...]
    open: frozenset[str]
    sensed: frozenset[str]

    def __post_init__(self) -> None:
        names = [obj for obj, _ in self.places]
        if len(set(names)) != len(names):
            raise ValueError("every object has exactly one place")
        held = [obj for obj, place in self.places if place is None]
        if held != ([] if self.holding is None else [self.holding]):
            raise ValueError("the held object, and only it, has no place")

    def place_of(self, obj: str) -> Place | None:
        """Where ``obj`` rests; ``None`` while the robot holds it."""
        for name, place in self.places:
            if name == obj:
                return place
        raise KeyError(obj)

    def belief(self, container: str) -> ContainerStatus | None:
        """What the robot believes about ``container``: its status once sensed, else None."""
        if container not in self.sensed:
            return None
        return ContainerStatus.OPEN if container in self.open else ContainerStatus.CLOSED

    def _moved(self, obj: str, place: Place | None) -> tuple[tuple[str, Place | None], ...]:
        return tuple((name, place if name == obj else old) for name, old in self.places)


def initial_state(scenario: Scenario) -> SymbolicState:
    """The state at the start: objects where the file puts them, nothing sensed yet."""
    return SymbolicState(
        robot=scenario.start_location,
        holding=None,
        places=tuple((obj.id, Place(obj.location, obj.inside)) for obj in scenario.objects),
        open=frozenset(c.id for c in scenario.containers if c.status is ContainerStatus.OPEN),
        sensed=frozenset(),
    )
