"""The pybullet bodies of a scenario: floor, walls, furniture, containers, objects, robot.

Everything is a static primitive (mass 0): the robot base is kinematic and skills move
bodies by resetting their poses, so nothing ever depends on the physics step and a world
built twice from the same scenario is the same world. A container is a cabinet with one
moving part on a joint, a hinged door (revolute) or a drawer (prismatic), on the side that
faces the location it is used from; its open state is the joint position.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

from core.scenario.model import Container, ContainerStatus, Region, Scenario, SemanticObject

RGBA = tuple[float, float, float, float]

FLOOR_RGBA: RGBA = (0.85, 0.85, 0.82, 1.0)
WALL_RGBA: RGBA = (0.55, 0.55, 0.6, 1.0)
FURNITURE_RGBA: RGBA = (0.6, 0.42, 0.25, 1.0)
OBSTACLE_RGBA: RGBA = (0.8, 0.3, 0.25, 1.0)
CONTAINER_RGBA: RGBA = (0.9, 0.92, 0.95, 1.0)
ROBOT_RGBA: RGBA = (0.15, 0.25, 0.6, 1.0)

ROBOT_HEIGHT = 0.35
"""Height of the robot's base; a held object rides on top of it."""

DOOR_OPEN = 2.0
"""Door joint angle when open (radians): swung outwards, away from the cabinet."""

DRAWER_OPEN_FRACTION = 0.6
"""How far a drawer slides out when open, as a fraction of the cabinet's depth."""

_PANEL = 0.04


@dataclass(frozen=True)
class Shape:
    """A primitive for an object: ``kind`` is box, cylinder or sphere; sizes in metres."""

    kind: str
    size: tuple[float, float, float]
    rgba: RGBA

    @property
    def height(self) -> float:
        """Extent along z."""
        return self.size[2]


_SHAPES: tuple[tuple[str, Shape], ...] = (
    ("cone", Shape("cylinder", (0.3, 0.3, 0.45), (1.0, 0.45, 0.0, 1.0))),
    ("hydrant", Shape("cylinder", (0.3, 0.3, 0.6), (0.85, 0.1, 0.1, 1.0))),
    ("bottle", Shape("cylinder", (0.07, 0.07, 0.25), (0.3, 0.55, 0.95, 1.0))),
    ("tin", Shape("cylinder", (0.08, 0.08, 0.11), (0.7, 0.7, 0.72, 1.0))),
    ("can", Shape("cylinder", (0.066, 0.066, 0.12), (0.8, 0.05, 0.1, 1.0))),
    ("apple", Shape("sphere", (0.08, 0.08, 0.08), (0.3, 0.75, 0.2, 1.0))),
    ("pen", Shape("box", (0.14, 0.012, 0.012), (0.1, 0.1, 0.5, 1.0))),
)
_DEFAULT_SHAPE = Shape("box", (0.12, 0.12, 0.12), (0.6, 0.2, 0.7, 1.0))


def shape_of(obj: SemanticObject) -> Shape:
    """The primitive an object is drawn as, chosen by its label."""
    label = obj.label.lower()
    return next((shape for word, shape in _SHAPES if word in label), _DEFAULT_SHAPE)


@dataclass(frozen=True)
class ContainerBody:
    """A container's pybullet body, its moving part's joint, and the joint value when open."""

    body: int
    joint: int
    open_value: float

    def is_open(self, client: Any) -> bool:
        """Whether the moving part is more than half way open."""
        position = float(client.getJointState(self.body, self.joint)[0])
        return position / self.open_value > 0.5


@dataclass(frozen=True)
class Scene:
    """Body ids of a built scenario."""

    floor: int
    solids: dict[str, int]
    containers: dict[str, ContainerBody]
    objects: dict[str, int]
    robot: int


def build_scene(scenario: Scenario, client: Any) -> Scene:
    """Create every body of ``scenario`` in ``client``'s world and return their ids.

    Objects and the robot are created at the origin; the world places them.
    """
    width, depth = scenario.floor.size
    floor = _box(client, (width / 2, depth / 2, -0.01), (width, depth, 0.02), FLOOR_RGBA)
    solids = {
        **{s.id: _solid(client, s, s.height, WALL_RGBA) for s in scenario.walls},
        **{s.id: _solid(client, s, s.height, FURNITURE_RGBA) for s in scenario.furniture},
        **{s.id: _solid(client, s, s.height, OBSTACLE_RGBA) for s in scenario.obstacles},
    }
    containers = {c.id: _container(client, c, scenario) for c in scenario.containers}
    objects = {o.id: _object(client, shape_of(o)) for o in scenario.objects}
    robot = _cylinder(client, scenario.robot.radius, ROBOT_HEIGHT, ROBOT_RGBA)
    return Scene(floor, solids, containers, objects, robot)


def front_normal(container: Container, scenario: Scenario) -> tuple[float, float]:
    """The unit axis direction from the container towards the location it is used from."""
    x, y = container.centre
    lx, ly = scenario.location(container.location).centre
    if abs(lx - x) >= abs(ly - y):
        return (math.copysign(1.0, lx - x), 0.0)
    return (0.0, math.copysign(1.0, ly - y))


def _solid(client: Any, region: Region, height: float, rgba: RGBA) -> int:
    return _box(client, (*region.centre, height / 2), (*region.size, height), rgba)


def _container(client: Any, container: Container, scenario: Scenario) -> ContainerBody:
    nx, ny = front_normal(container, scenario)
    width, depth = container.size
    height = container.height
    # Frame of the cabinet: u along the front face, n out of the front, z up.
    face = width if nx == 0 else depth
    reach = depth if nx == 0 else width
    yaw = math.atan2(ny, nx) - math.pi / 2
    quaternion = client.getQuaternionFromEuler((0.0, 0.0, yaw))
    cabinet = _shapes(client, "box", (face, reach - _PANEL, height), CONTAINER_RGBA, (0, 0, 0))
    if container.opening == "door":
        part = _shapes(client, "box", (face, _PANEL, height), CONTAINER_RGBA, (face / 2, 0.0, 0.0))
        hinge = (-face / 2, reach / 2 - _PANEL / 2, 0.0)
        joint_type, axis, open_value = client.JOINT_REVOLUTE, (0, 0, 1), DOOR_OPEN
    else:
        part = _shapes(
            client,
            "box",
            (face * 0.9, reach * 0.8, height * 0.4),
            (0.75, 0.75, 0.8, 1.0),
            (0.0, -reach * 0.4 + _PANEL, 0.0),
        )
        hinge = (0.0, reach / 2 - _PANEL / 2, height * 0.15)
        joint_type, axis = client.JOINT_PRISMATIC, (0, 1, 0)
        open_value = reach * DRAWER_OPEN_FRACTION
    body = client.createMultiBody(
        baseMass=0,
        baseCollisionShapeIndex=cabinet[0],
        baseVisualShapeIndex=cabinet[1],
        basePosition=(*container.centre, height / 2),
        baseOrientation=quaternion,
        linkMasses=[0],
        linkCollisionShapeIndices=[part[0]],
        linkVisualShapeIndices=[part[1]],
        linkPositions=[hinge],
        linkOrientations=[(0, 0, 0, 1)],
        linkInertialFramePositions=[(0, 0, 0)],
        linkInertialFrameOrientations=[(0, 0, 0, 1)],
        linkParentIndices=[0],
        linkJointTypes=[joint_type],
        linkJointAxis=[axis],
    )
    opened = ContainerBody(int(body), 0, open_value)
    if container.status is ContainerStatus.OPEN:
        client.resetJointState(opened.body, opened.joint, open_value)
    return opened


def _object(client: Any, shape: Shape) -> int:
    collision, visual = _shapes(client, shape.kind, shape.size, shape.rgba, (0, 0, 0))
    return int(client.createMultiBody(0, collision, visual))


def _cylinder(client: Any, radius: float, height: float, rgba: RGBA) -> int:
    collision, visual = _shapes(
        client, "cylinder", (2 * radius, 2 * radius, height), rgba, (0, 0, 0)
    )
    return int(client.createMultiBody(0, collision, visual))


def _box(
    client: Any,
    centre: tuple[float, float, float],
    size: tuple[float, float, float],
    rgba: RGBA,
) -> int:
    collision, visual = _shapes(client, "box", size, rgba, (0, 0, 0))
    return int(client.createMultiBody(0, collision, visual, basePosition=centre))


def _shapes(
    client: Any,
    kind: str,
    size: tuple[float, float, float],
    rgba: RGBA,
    offset: tuple[float, float, float],
) -> tuple[int, int]:
    """Collision and visual shape ids of a primitive of ``size`` (extents), moved by ``offset``."""
    if kind == "box":
        half = [s / 2 for s in size]
        collision = client.createCollisionShape(
            client.GEOM_BOX, halfExtents=half, collisionFramePosition=offset
        )
        visual = client.createVisualShape(
            client.GEOM_BOX, halfExtents=half, rgbaColor=rgba, visualFramePosition=offset
        )
    elif kind == "cylinder":
        radius, height = size[0] / 2, size[2]
        collision = client.createCollisionShape(
            client.GEOM_CYLINDER, radius=radius, height=height, collisionFramePosition=offset
        )
        visual = client.createVisualShape(
            client.GEOM_CYLINDER,
            radius=radius,
            length=height,
            rgbaColor=rgba,
            visualFramePosition=offset,
        )
    else:
        radius = size[0] / 2
        collision = client.createCollisionShape(
            client.GEOM_SPHERE, radius=radius, collisionFramePosition=offset
        )
        visual = client.createVisualShape(
            client.GEOM_SPHERE, radius=radius, rgbaColor=rgba, visualFramePosition=offset
        )
    return int(collision), int(visual)
