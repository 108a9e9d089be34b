"""The world of a picture as Foxglove messages: the scene, the robot's pose, path and frame,
and the occupancy map, all in the ``world`` frame (the scenario's floor frame, metres, z up).

A scene entity keeps its id from one update to the next (``wall/<id>``, ``object/<id>``,
...), so an update replaces what the previous one drew. The robot is drawn in its own
``robot`` frame, which ``/tf`` places in the world, so it moves with its transform.
"""

from __future__ import annotations

import math

import numpy as np
from foxglove.messages import (
    ArrowPrimitive,
    Color,
    CubePrimitive,
    CylinderPrimitive,
    FrameTransform,
    FrameTransforms,
    Grid,
    PackedElementField,
    PackedElementFieldNumericType,
    Pose,
    PoseInFrame,
    PosesInFrame,
    Quaternion,
    SceneEntity,
    SceneUpdate,
    SpherePrimitive,
    TextPrimitive,
    Timestamp,
    Vector2,
    Vector3,
)

from core.scenario.model import Region, Scenario
from core.simulation.grid import FREE, OCCUPIED, UNKNOWN, OccupancyGrid
from core.simulation.scene import (
    CONTAINER_RGBA,
    FLOOR_RGBA,
    FURNITURE_RGBA,
    OBSTACLE_RGBA,
    RGBA,
    ROBOT_HEIGHT,
    ROBOT_RGBA,
    WALL_RGBA,
    shape_of,
)
from core.simulation.snapshot import WorldPicture

WORLD = "world"
"""The fixed frame everything is drawn in: the scenario's floor frame."""
ROBOT = "robot"
"""The robot's frame, placed in the world by ``/tf``."""

OCCUPANCY_VALUES = {UNKNOWN: -1, FREE: 0, OCCUPIED: 100}
"""A map cell's value in the grid's ``occupancy`` field, as ROS occupancy grids count: -1
unknown, 0 free, 100 occupied."""
MAP_RGBA: dict[int, tuple[int, int, int, int]] = {
    UNKNOWN: (0xC9, 0xCC, 0xD1, 0xFF),
    FREE: (0xFF, 0xFF, 0xFF, 0xFF),
    OCCUPIED: (0x3B, 0x3F, 0x45, 0xFF),
}
"""A map cell's colour in the grid's ``red``, ``green``, ``blue``, ``alpha`` fields, as the
PNG snapshots draw it (the layout colours the grid by these fields)."""
_CELL_FIELDS = ("occupancy", "red", "green", "blue", "alpha")

_LOCATION_RGBA: RGBA = (0.18, 0.49, 0.85, 0.3)
_OPEN_RGBA: RGBA = (0.55, 0.85, 0.55, 1.0)
_FOUND_RGBA: RGBA = (0.84, 0.19, 0.12, 1.0)
_UNSEEN_RGBA: RGBA = (0.96, 0.65, 0.51, 0.3)
_TEXT_RGBA: RGBA = (0.1, 0.1, 0.1, 1.0)
_FLAT = 0.02
"""Thickness of the floor and of the location pads (metres)."""


def timestamp(nanoseconds: int) -> Timestamp:
    """A Foxglove timestamp of ``nanoseconds`` since the epoch."""
    return Timestamp(nanoseconds // 1_000_000_000, nanoseconds % 1_000_000_000)


def scene_update(picture: WorldPicture, nanoseconds: int) -> SceneUpdate:
    """Everything in the picture as scene entities: floor, locations, walls, furniture,
    containers (open or closed), obstacles (known, found or not yet seen), objects, robot."""
    stamp = timestamp(nanoseconds)
    scenario = picture.scenario
    width, depth = scenario.floor.size
    floor = _cube(
        Region(centre=(width / 2, depth / 2), size=(width, depth)), -_FLAT, _FLAT, FLOOR_RGBA
    )
    entities = [_entity(stamp, "floor", cubes=[floor])]
    for location in scenario.locations:
        pad = _cube(location, 0.0, _FLAT, _LOCATION_RGBA)
        label = _label(location.centre, 0.3, location.name)
        entities.append(_entity(stamp, f"location/{location.id}", cubes=[pad], texts=[label]))
    for kind, solids, rgba in (
        ("wall", scenario.walls, WALL_RGBA),
        ("furniture", scenario.furniture, FURNITURE_RGBA),
    ):
        for solid in solids:
            entities.append(
                _entity(stamp, f"{kind}/{solid.id}", cubes=[_cube(solid, 0, solid.height, rgba)])
            )
    for container in scenario.containers:
        opened = container.id in picture.open_containers
        body = _cube(container, 0.0, container.height, _OPEN_RGBA if opened else CONTAINER_RGBA)
        text = f"{container.name} ({'open' if opened else 'closed'})"
        label = _label(container.centre, container.height + 0.15, text)
        entities.append(_entity(stamp, f"container/{container.id}", cubes=[body], texts=[label]))
    for obstacle in scenario.obstacles:
        if obstacle.known:
            rgba, tag = OBSTACLE_RGBA, "known"
        elif obstacle.id in picture.discovered:
            rgba, tag = _FOUND_RGBA, "found"
        else:
            rgba, tag = _UNSEEN_RGBA, "not yet seen"
        body = _cube(obstacle, 0.0, obstacle.height, rgba)
        label = _label(obstacle.centre, obstacle.height + 0.15, f"{obstacle.label} ({tag})")
        entities.append(_entity(stamp, f"obstacle/{obstacle.id}", cubes=[body], texts=[label]))
    entities.extend(_objects(picture, stamp))
    entities.append(_robot(scenario, stamp))
    return SceneUpdate(entities=entities)


def robot_pose(picture: WorldPicture, nanoseconds: int) -> PoseInFrame:
    """Where the robot stands and which way it faces."""
    x, y, yaw = picture.robot
    return PoseInFrame(timestamp=timestamp(nanoseconds), frame_id=WORLD, pose=_pose(x, y, 0, yaw))


def robot_transform(picture: WorldPicture, nanoseconds: int) -> FrameTransforms:
    """The ``robot`` frame in the ``world`` frame."""
    x, y, yaw = picture.robot
    transform = FrameTransform(
        timestamp=timestamp(nanoseconds),
        parent_frame_id=WORLD,
        child_frame_id=ROBOT,
        translation=Vector3(x=x, y=y, z=0.0),
        rotation=_yaw(yaw),
    )
    return FrameTransforms(transforms=[transform])


def robot_path(picture: WorldPicture, nanoseconds: int) -> PosesInFrame:
    """The path of the robot's last drive (empty before it first drives), each pose facing
    along the path."""
    path = picture.path
    poses = []
    for index, (x, y) in enumerate(path):
        ahead = path[min(index + 1, len(path) - 1)]
        behind = path[max(index - 1, 0)]
        yaw = math.atan2(ahead[1] - behind[1], ahead[0] - behind[0])
        poses.append(_pose(x, y, 0.05, yaw))
    return PosesInFrame(timestamp=timestamp(nanoseconds), frame_id=WORLD, poses=poses)


def occupancy_grid(grid: OccupancyGrid, nanoseconds: int) -> Grid:
    """The robot's occupancy map as a grid on the floor, row by row from its lower left
    corner; each cell is five bytes: ``occupancy`` (int8, :data:`OCCUPANCY_VALUES`), then
    ``red``, ``green``, ``blue`` and ``alpha`` (uint8, :data:`MAP_RGBA`)."""
    cells = np.empty((*grid.shape, len(_CELL_FIELDS)), dtype=np.uint8)
    for state, value in OCCUPANCY_VALUES.items():
        cells[grid.cells == state] = (value & 0xFF, *MAP_RGBA[state])
    return Grid(
        timestamp=timestamp(nanoseconds),
        frame_id=WORLD,
        pose=_pose(grid.origin[0], grid.origin[1], 0.005, 0.0),
        column_count=grid.shape[1],
        cell_size=Vector2(x=grid.resolution, y=grid.resolution),
        row_stride=grid.shape[1] * len(_CELL_FIELDS),
        cell_stride=len(_CELL_FIELDS),
        fields=[
            PackedElementField(
                name=name,
                offset=offset,
                type=PackedElementFieldNumericType.Int8
                if offset == 0
                else PackedElementFieldNumericType.Uint8,
            )
            for offset, name in enumerate(_CELL_FIELDS)
        ],
        data=cells.tobytes(),
    )


def _objects(picture: WorldPicture, stamp: Timestamp) -> list[SceneEntity]:
    """Each object where it lies, or on top of the robot while it is held."""
    entities = []
    for obj in picture.scenario.objects:
        shape = shape_of(obj)
        held = obj.id == picture.held
        if held:
            x, y, _ = picture.robot
            base = ROBOT_HEIGHT
        elif obj.id in picture.objects:
            x, y = picture.objects[obj.id]
            base = 0.0
        else:
            continue
        sx, sy, sz = shape.size
        pose = _pose(x, y, base + sz / 2, 0.0)
        size = Vector3(x=sx, y=sy, z=sz)
        color = _color(shape.rgba)
        label = [_label((x, y), base + sz + 0.15, f"{obj.name}{' (held)' if held else ''}")]
        entity = f"object/{obj.id}"
        if shape.kind == "cylinder":
            body = CylinderPrimitive(pose=pose, size=size, bottom_scale=1, top_scale=1, color=color)
            entities.append(_entity(stamp, entity, cylinders=[body], texts=label))
        elif shape.kind == "sphere":
            ball = SpherePrimitive(pose=pose, size=size, color=color)
            entities.append(_entity(stamp, entity, spheres=[ball], texts=label))
        else:
            box = CubePrimitive(pose=pose, size=size, color=color)
            entities.append(_entity(stamp, entity, cubes=[box], texts=label))
    return entities


def _robot(scenario: Scenario, stamp: Timestamp) -> SceneEntity:
    """The robot's base and an arrow along its heading, in its own frame."""
    radius = scenario.robot.radius
    base = CylinderPrimitive(
        pose=_pose(0.0, 0.0, ROBOT_HEIGHT / 2, 0.0),
        size=Vector3(x=2 * radius, y=2 * radius, z=ROBOT_HEIGHT),
        bottom_scale=1.0,
        top_scale=1.0,
        color=_color(ROBOT_RGBA),
    )
    heading = ArrowPrimitive(
        pose=_pose(0.0, 0.0, ROBOT_HEIGHT + 0.02, 0.0),
        shaft_length=radius * 1.2,
        shaft_diameter=radius * 0.2,
        head_length=radius * 0.5,
        head_diameter=radius * 0.5,
        color=_color((0.94, 0.78, 0.03, 1.0)),
    )
    return SceneEntity(
        timestamp=stamp,
        frame_id=ROBOT,
        id="robot",
        frame_locked=True,
        cylinders=[base],
        arrows=[heading],
    )


def _entity(
    stamp: Timestamp,
    entity_id: str,
    *,
    cubes: list[CubePrimitive] | None = None,
    cylinders: list[CylinderPrimitive] | None = None,
    spheres: list[SpherePrimitive] | None = None,
    texts: list[TextPrimitive] | None = None,
) -> SceneEntity:
    """An entity in the world frame, replacing the one of the same id."""
    return SceneEntity(
        timestamp=stamp,
        frame_id=WORLD,
        id=entity_id,
        cubes=cubes,
        cylinders=cylinders,
        spheres=spheres,
        texts=texts,
    )


def _cube(region: Region, bottom: float, height: float, rgba: RGBA) -> CubePrimitive:
    (x, y), (width, depth) = region.centre, region.size
    return CubePrimitive(
        pose=_pose(x, y, bottom + height / 2, 0.0),
        size=Vector3(x=width, y=depth, z=height),
        color=_color(rgba),
    )


def _label(xy: tuple[float, float], z: float, text: str) -> TextPrimitive:
    return TextPrimitive(
        pose=_pose(xy[0], xy[1], z, 0.0),
        billboard=True,
        font_size=14.0,
        scale_invariant=True,
        color=_color(_TEXT_RGBA),
        text=text,
    )


def _pose(x: float, y: float, z: float, yaw: float) -> Pose:
    return Pose(position=Vector3(x=x, y=y, z=z), orientation=_yaw(yaw))


def _yaw(yaw: float) -> Quaternion:
    return Quaternion(x=0.0, y=0.0, z=math.sin(yaw / 2), w=math.cos(yaw / 2))


def _color(rgba: RGBA) -> Color:
    r, g, b, a = rgba
    return Color(r=r, g=g, b=b, a=a)
