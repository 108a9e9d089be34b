"""The physical world: a headless pybullet simulation of a scenario, operated by skills.

:class:`PhysicalWorld` owns one pybullet physics server (``p.DIRECT``, its own client id),
built from a scenario in :meth:`PhysicalWorld.setup` and released by
:meth:`PhysicalWorld.close`; the constructor only records the scenario, so a world can be
made and passed around without a simulator. Skills are error-free (paper, Assumption 1):
the base is kinematic and objects ride on it when held.

"go to" is the one skill that can fail for a physical reason. The robot knows the places and
labels of objects and the footprints the scenario marks as known, not the other obstacles:
it plans on the occupancy map built from its depth camera so far (unknown cells count as
free), drives the path scanning ahead, looks around and re-plans when a newly seen obstacle
cuts the path, and reports blocked, going back to where it started, when the map leaves no
way to the goal. The other preconditions (holding something, a closed container) are the
symbolic world's (:func:`core.world.symbolic.apply`), evaluated on the state read back from
the simulation, so that the two worlds cannot drift apart.

Every call into pybullet or open3d runs inside :func:`core.simulation.quiet.native_output_captured`
and what they printed is kept in ``native_log``. A TUI that calls a world from a worker
thread must run inside :func:`core.simulation.quiet.terminal_reserved`, or the scoped redirection
would also catch the frames it draws meanwhile. One world is used from one thread at a time.
"""

from __future__ import annotations

import math
from collections.abc import Iterator
from contextlib import contextmanager
from dataclasses import dataclass, field, replace
from types import TracebackType
from typing import Any

from core.scenario.model import Location, Region, Scenario, Skill
from core.simulation.camera import CameraSpec, DepthScan, capture, mounted_pose
from core.simulation.grid import XY, OccupancyGrid, rasterize, shortest_path
from core.simulation.mapping import HeightBand, VoxelMap, clear_disc, integrate
from core.simulation.navigation import first_blocked, heading, inflate, waypoints
from core.simulation.quiet import native_output_captured
from core.simulation.scene import ROBOT_HEIGHT, Scene, build_scene, shape_of
from core.simulation.snapshot import WorldPicture
from core.world.decisions import Decision
from core.world.outcome import Blocked, Done, Outcome
from core.world.state import Place, SymbolicState
from core.world.symbolic import apply

_SLOT = 0.16
"""Spacing of object resting spots inside a location (metres)."""


@dataclass(frozen=True)
class WorldConfig:
    """Tunables of the physical world; the defaults suit the shipped scenarios.

    ``resolution`` of the map in metres (None: 0.1 on floors up to 12 m, else 0.2);
    ``waypoint_spacing`` between scans while driving; ``look_around`` scans per full turn;
    ``max_replans`` before "go to" gives up.
    """

    resolution: float | None = None
    camera: CameraSpec = field(default_factory=CameraSpec)
    band: HeightBand = field(default_factory=HeightBand)
    waypoint_spacing: float = 0.6
    look_around: int = 6
    max_replans: int = 40

    def __post_init__(self) -> None:
        if self.resolution is not None and not self.resolution > 0:
            raise ValueError("the map resolution must be positive")
        if not self.waypoint_spacing > 0:
            raise ValueError("the waypoint spacing must be positive")
        if self.look_around < 1 or self.max_replans < 0:
            raise ValueError("look_around needs at least one scan and max_replans >= 0")

    def resolution_for(self, scenario: Scenario) -> float:
        """The map resolution to use for ``scenario``."""
        if self.resolution is not None:
            return self.resolution
        return 0.1 if max(scenario.floor.size) <= 12.0 else 0.2


@dataclass
class _Pose:
    x: float
    y: float
    yaw: float

    @property
    def xy(self) -> XY:
        return (self.x, self.y)


@dataclass
class _Live:
    """Everything that exists only between setup() and close()."""

    client: Any
    scene: Scene
    pose: _Pose
    vmap: VoxelMap
    ignore: frozenset[int]
    unknown_obstacles: dict[int, str]
    held: str | None = None
    sensed: frozenset[str] = frozenset()
    discovered: set[str] = field(default_factory=set)
    last_path: tuple[XY, ...] = ()
    scans: int = 0


class PhysicalWorld:
    """A scenario simulated in pybullet, with the robot's map of it; a context manager."""

    def __init__(self, scenario: Scenario, config: WorldConfig = WorldConfig()) -> None:
        self.scenario = scenario
        self.config = config
        self.native_log: list[str] = []
        """What pybullet and open3d printed, per captured call (non-empty ones only)."""
        self._live: _Live | None = None

    def __enter__(self) -> PhysicalWorld:
        self.setup()
        return self

    def __exit__(
        self,
        kind: type[BaseException] | None,
        error: BaseException | None,
        trace: TracebackType | None,
    ) -> None:
        self.close()

    @property
    def ready(self) -> bool:
        """Whether :meth:`setup` has run (and :meth:`close` not since)."""
        return self._live is not None

    def setup(self) -> None:
        """Start a physics server, build the scenario in it, and take a first look around."""
        if self._live is not None:
            return
        with self._quiet():
            import pybullet
            from pybullet_utils.bullet_client import BulletClient  # type: ignore[import-untyped]

            client = BulletClient(connection_mode=pybullet.DIRECT)
            scene = build_scene(self.scenario, client)
            resolution = self.config.resolution_for(self.scenario)
            frame = OccupancyGrid.filled(self.scenario.floor.size, resolution)
            prior = rasterize(
                self.scenario, include_unknown_obstacles=False, inflate=0.0, resolution=resolution
            )
            robot = self.scenario.robot
            self._live = _Live(
                client=client,
                scene=scene,
                pose=_Pose(*robot.position, robot.heading),
                vmap=VoxelMap.empty(frame, self.config.band, prior),
                ignore=frozenset(
                    (
                        scene.robot,
                        *scene.objects.values(),
                        *(c.body for c in scene.containers.values()),
                    )
                ),
                unknown_obstacles={
                    scene.solids[o.id]: o.id for o in self.scenario.obstacles if not o.known
                },
            )
            self._place_objects()
            self._set_pose(self._live.pose)
            self._look_around()

    def close(self) -> None:
        """Shut the physics server down; the world can be set up again afterwards."""
        if self._live is None:
            return
        with self._quiet():
            self._live.client.disconnect()
        self._live = None

    # Skills ---------------------------------------------------------------------------

    def execute(self, decision: Decision) -> Outcome:
        """Carry out ``decision`` physically: done, with the state read back from the
        simulation and the perception text, or blocked."""
        live = self._require()
        with self._quiet():
            outcome = apply(self.scenario, self.symbolic_view(), decision)
            if isinstance(outcome, Blocked):
                return outcome
            blocked = self._act(decision, outcome)
            if blocked is not None:
                return blocked
            live.sensed = outcome.state.sensed
            return Done(self.symbolic_view(), outcome.perception)

    def explore(self) -> list[tuple[str, Blocked | None]]:
        """Go to every location in turn, building the map; for each, why the "go to" was
        blocked, or None when the robot got there."""
        self._require()
        with self._quiet():
            return [(loc.id, self._go_to(loc)) for loc in self.scenario.locations]

    # Views ----------------------------------------------------------------------------

    def grid(self) -> OccupancyGrid:
        """The robot's occupancy map so far (not inflated)."""
        return self._require().vmap.grid()

    def symbolic_view(self) -> SymbolicState:
        """The symbolic state as read back from the simulation's poses and joints."""
        live = self._require()
        with self._quiet():
            client = live.client
            held = self._held_object()
            places: list[tuple[str, Place | None]] = []
            for obj in self.scenario.objects:
                if obj.id == held:
                    places.append((obj.id, None))
                    continue
                position = client.getBasePositionAndOrientation(live.scene.objects[obj.id])[0]
                places.append((obj.id, self._place_at((position[0], position[1]))))
            return SymbolicState(
                robot=self._location_at(live.pose.xy),
                holding=held,
                places=tuple(places),
                open=frozenset(
                    cid for cid, body in live.scene.containers.items() if body.is_open(client)
                ),
                sensed=live.sensed,
            )

    def picture(self) -> WorldPicture:
        """What a top-down snapshot shows, read from the simulation and the map."""
        live = self._require()
        with self._quiet():
            positions = {
                oid: tuple(live.client.getBasePositionAndOrientation(body)[0][:2])
                for oid, body in live.scene.objects.items()
            }
            return WorldPicture(
                scenario=self.scenario,
                grid=live.vmap.grid(),
                robot=(live.pose.x, live.pose.y, live.pose.yaw),
                objects={oid: (float(x), float(y)) for oid, (x, y) in positions.items()},
                held=live.held,
                open_containers=self.symbolic_view().open,
                discovered=frozenset(live.discovered),
                path=live.last_path,
                scans=live.scans,
            )

    # Internals ------------------------------------------------------------------------

    def _require(self) -> _Live:
        if self._live is None:
            raise RuntimeError("the physical world is not set up; call setup() first")
        return self._live

    @contextmanager
    def _quiet(self) -> Iterator[None]:
        with native_output_captured() as output:
            yield
        if output.text:
            self.native_log.append(output.text)

    def _act(self, decision: Decision, outcome: Done) -> Blocked | None:
        """Make the simulation do what ``outcome`` says ``decision`` does; None once done."""
        live = self._require()
        match decision.skill:
            case Skill.GO_TO:
                assert decision.argument is not None
                return self._go_to(self.scenario.location(decision.argument))
            case Skill.PICK_UP:
                assert decision.argument is not None
                live.held = decision.argument
                self._carry()
            case Skill.PUT_DOWN:
                assert live.held is not None
                place = outcome.state.place_of(live.held)
                assert place is not None, "put down gives the held object a place"
                location = self.scenario.location(place.location)
                self._rest(live.held, self._drop_point(location, live.held))
                live.held = None
            case Skill.OPEN:
                assert decision.argument is not None
                body = live.scene.containers[decision.argument]
                live.client.resetJointState(body.body, body.joint, body.open_value)
            case Skill.REMAIN_IDLE:
                pass
        return None

    def _go_to(self, location: Location) -> Blocked | None:
        live = self._require()
        start = replace(live.pose)
        self._look_around()
        if location.contains(live.pose.xy):
            return None
        radius = self.scenario.robot.radius
        for _ in range(self.config.max_replans + 1):
            plan_map = inflate(live.vmap.grid(), radius)
            path = shortest_path(plan_map, live.pose.xy, location, unknown_is_free=True)
            if path is None:
                self._set_pose(start)
                return Blocked(self._no_path_reason(location))
            live.last_path = tuple(path)
            if self._follow(path, radius):
                return None
            self._look_around()
        self._set_pose(start)
        return Blocked(
            f"No way to {location.name} was found after {self.config.max_replans} re-plans; "
            "the robot went back to where it started."
        )

    def _follow(self, path: list[XY], radius: float) -> bool:
        """Drive along ``path``, looking along each leg before taking it; False as soon as
        the map shows an obstacle on what is left of the path."""
        live = self._require()
        here = 0
        for index in waypoints(path, self.config.waypoint_spacing):
            yaw = heading(live.pose.xy, path[index], live.pose.yaw)
            self._set_pose(_Pose(live.pose.x, live.pose.y, yaw))
            self.scan(yaw)
            if first_blocked(inflate(live.vmap.grid(), radius), path[here + 1 :]) is not None:
                return False
            self._set_pose(_Pose(*path[index], yaw))
            here = index
        return True

    def _no_path_reason(self, location: Location) -> str:
        """Why no path leads to ``location``, naming the obstacles found, nearest first.

        Ties are broken by id: ``discovered`` is a set of strings, whose order changes from
        one process to the next (hash salting), and the city boxes location C in with four
        cars at one distance; a reason that varied would break resume and replay.
        """
        live = self._require()
        seen = sorted(
            live.discovered,
            key=lambda oid: (_distance(location, self._obstacle(oid)), oid),
        )
        found = f" (obstacles found on the way: {', '.join(seen)})" if seen else ""
        return (
            f"No path leads to {location.name} on the map built so far{found}; "
            "the robot went back to where it started."
        )

    def _obstacle(self, obstacle_id: str) -> Region:
        return next(o for o in self.scenario.obstacles if o.id == obstacle_id)

    def _look_around(self) -> None:
        live = self._require()
        turns = self.config.look_around
        for step in range(turns):
            self.scan(live.pose.yaw + 2 * math.pi * step / turns)

    def depth_scan(self, yaw: float | None = None) -> DepthScan:
        """One depth image from the robot's camera turned to ``yaw`` (default: its heading),
        back-projected; the map is left as it is."""
        live = self._require()
        spec = replace(self.config.camera, forward_offset=self.scenario.robot.radius + 0.02)
        turned = live.pose.yaw if yaw is None else yaw
        with self._quiet():
            return capture(spec, mounted_pose(live.pose.x, live.pose.y, turned, spec), live.client)

    def scan(self, yaw: float | None = None) -> None:
        """Take one depth scan towards ``yaw`` (default: the heading) and add it to the map."""
        live = self._require()
        scan = self.depth_scan(yaw)
        live.vmap = integrate(live.vmap, scan, ignore=live.ignore)
        live.scans += 1
        for body in set(scan.body[scan.hit].tolist()) & live.unknown_obstacles.keys():
            live.discovered.add(live.unknown_obstacles[body])

    def _set_pose(self, pose: _Pose) -> None:
        live = self._require()
        live.pose = pose
        orientation = live.client.getQuaternionFromEuler((0.0, 0.0, pose.yaw))
        live.client.resetBasePositionAndOrientation(
            live.scene.robot, (pose.x, pose.y, ROBOT_HEIGHT / 2), orientation
        )
        live.vmap = clear_disc(live.vmap, pose.xy, self.scenario.robot.radius)
        self._carry()

    def _carry(self) -> None:
        live = self._require()
        if live.held is None:
            return
        height = shape_of(self.scenario.object(live.held)).height
        self._move(live.held, (live.pose.x, live.pose.y, ROBOT_HEIGHT + height / 2))

    def _rest(self, obj: str, xy: XY, base: float = 0.0) -> None:
        height = shape_of(self.scenario.object(obj)).height
        self._move(obj, (xy[0], xy[1], base + height / 2))

    def _move(self, obj: str, position: tuple[float, float, float]) -> None:
        live = self._require()
        live.client.resetBasePositionAndOrientation(live.scene.objects[obj], position, (0, 0, 0, 1))

    def _place_objects(self) -> None:
        """Put every object where the scenario says: in its container, or at its location."""
        by_spot: dict[str, list[str]] = {}
        for obj in self.scenario.objects:
            by_spot.setdefault(obj.inside or obj.location, []).append(obj.id)
        for spot, objects in by_spot.items():
            container = next((c for c in self.scenario.containers if c.id == spot), None)
            region: Region = container if container is not None else self.scenario.location(spot)
            base = container.height * 0.4 if container is not None else 0.0
            for oid, xy in zip(objects, _slots(region, len(objects)), strict=True):
                self._rest(oid, xy, base)

    def _drop_point(self, location: Location, obj: str) -> XY:
        """A free resting spot in ``location`` nearest to just in front of the robot."""
        live = self._require()
        reach = self.scenario.robot.radius + _SLOT
        front = (
            live.pose.x + reach * math.cos(live.pose.yaw),
            live.pose.y + reach * math.sin(live.pose.yaw),
        )
        taken = [
            tuple(live.client.getBasePositionAndOrientation(body)[0][:2])
            for oid, body in live.scene.objects.items()
            if oid != obj
        ]
        spots = _lattice(location)
        free = [s for s in spots if all(math.dist(s, t) >= _SLOT for t in taken)] or spots
        return min(free, key=lambda s: math.dist(s, front))

    def _held_object(self) -> str | None:
        """The object riding on the robot, found from poses, not from bookkeeping."""
        live = self._require()
        for oid, body in live.scene.objects.items():
            x, y, z = live.client.getBasePositionAndOrientation(body)[0]
            near = math.dist((x, y), live.pose.xy) < self.scenario.robot.radius
            if near and z > ROBOT_HEIGHT:
                return oid
        return None

    def _location_at(self, xy: XY) -> str | None:
        return next((loc.id for loc in self.scenario.locations if loc.contains(xy)), None)

    def _place_at(self, xy: XY) -> Place:
        for container in self.scenario.containers:
            if container.contains(xy):
                return Place(container.location, container.id)
        location = self._location_at(xy)
        if location is None:
            raise RuntimeError(f"an object lies at {xy}, outside every location")
        return Place(location)


def _slots(region: Region, count: int) -> list[XY]:
    """``count`` spots spread along the longer side of ``region``, centred."""
    (x, y), (width, depth) = region.centre, region.size
    along_x = width >= depth
    length = width if along_x else depth
    step = min(0.6, length / (count + 1))
    offsets = [(i - (count - 1) / 2) * step for i in range(count)]
    return [(x + o, y) if along_x else (x, y + o) for o in offsets]


def _lattice(region: Region) -> list[XY]:
    """Resting spots on a grid inside ``region``, a margin away from its edges."""
    x_min, y_min, x_max, y_max = region.bounds
    margin = 0.06
    columns = max(1, math.floor((x_max - x_min - 2 * margin) / _SLOT) + 1)
    rows = max(1, math.floor((y_max - y_min - 2 * margin) / _SLOT) + 1)
    return [
        (x_min + margin + c * _SLOT, y_min + margin + r * _SLOT)
        for r in range(rows)
        for c in range(columns)
    ]


def _distance(location: Region, other: Region) -> float:
    return math.dist(location.centre, other.centre)
