"""The world's messages: what a scene update names and how it marks state, the robot's
frame, and the layout committed under docs/ for these channels."""

from __future__ import annotations

import json
from dataclasses import replace
from pathlib import Path

import numpy as np

from core.foxglove.layout import layout_json
from core.foxglove.publisher import MISSION_TOPICS, WORLD_TOPICS
from core.foxglove.scene import robot_transform, scene_update
from core.scenario.loader import load
from core.simulation.grid import UNKNOWN, OccupancyGrid
from core.simulation.snapshot import WorldPicture

LAYOUT = Path(__file__).parents[2] / "docs" / "foxglove-layout.json"


def _picture(scenario: str) -> WorldPicture:
    world = load(scenario)
    return WorldPicture(
        scenario=world,
        grid=OccupancyGrid(np.full((2, 2), UNKNOWN, dtype=np.int8), 1.0),
        robot=(*world.robot.position, 0.0),
        objects={o.id: world.location(o.location).centre for o in world.objects},
        held=None,
        open_containers=frozenset(),
        discovered=frozenset(),
        path=(),
        scans=0,
    )


def test_containers_obstacles_and_held_objects_are_labelled_by_their_state() -> None:
    kitchen = _picture("kitchen")
    closed = scene_update(kitchen, 0).encode()
    assert b"the fridge (closed)" in closed and b"the fridge (open)" not in closed
    opened = scene_update(replace(kitchen, open_containers=frozenset({"fridge"})), 0).encode()
    assert b"the fridge (open)" in opened and b"the drawer (closed)" in opened
    assert b"the apple (held)" not in closed
    assert b"the apple (held)" in scene_update(replace(kitchen, held="apple"), 0).encode()
    city = _picture("city")
    car = next(o for o in city.scenario.obstacles if not o.known)
    unseen = scene_update(city, 0).encode()
    found = scene_update(replace(city, discovered=frozenset({car.id})), 0).encode()
    assert unseen.count(b"(found)") == 0 and found.count(b"(found)") == 1
    assert unseen.count(b"(not yet seen)") == found.count(b"(not yet seen)") + 1


def test_the_robot_frame_moves_with_the_robot() -> None:
    city = _picture("city")
    here = robot_transform(city, 0).encode()
    there = robot_transform(replace(city, robot=(1.0, 2.0, 0.5)), 0).encode()
    assert b"world" in here and b"robot" in here and here != there


def test_the_committed_layout_is_the_sessions_and_names_only_its_channels() -> None:
    committed = LAYOUT.read_text(encoding="utf-8")
    assert committed == layout_json(), (
        "docs/foxglove-layout.json is out of date: "
        "python -m core.foxglove.layout > docs/foxglove-layout.json"
    )
    named = set()

    def walk(node: object) -> None:
        if isinstance(node, dict):
            named.update(k for k in node.get("topics", {}) if isinstance(k, str))
            for key in ("topicPath", "value"):
                if isinstance(node.get(key), str):
                    named.add(node[key].split(".")[0])
            for value in node.values():
                walk(value)
        elif isinstance(node, list):
            for value in node:
                walk(value)

    walk(json.loads(committed))
    assert "/mission/prediction_set" in named and "/map" in named
    assert named <= set(WORLD_TOPICS) | set(MISSION_TOPICS)
