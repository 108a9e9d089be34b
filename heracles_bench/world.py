"""How fast the physical world runs: depth scans, "go to" with planning, whole plans.

Measured on every shipped scenario, as medians:

- *depth scan*: one 128x96 TinyRenderer image from the robot's camera, back-projected;
- *integrate*: adding that scan to the map (open3d voxels, rays traced free);
- *scan + integrate*: both, as the robot does at every waypoint (the issue's aim: < 20 ms);
- *go to*: every successful "go to" of the missions' ground-truth plans, with its look
  around, A* planning, driving, scanning and re-planning;
- *whole plan*: each shipped mission's ground-truth plan executed from a fresh world
  (set-up excluded, measured separately as *set-up*).

Run it as ``heracles bench world`` or ``.venv/bin/python -m heracles_bench.world``.
"""

from __future__ import annotations

import argparse
import json
import math
import statistics
import time
from collections.abc import Callable
from dataclasses import asdict, dataclass
from functools import partial

import scenarios
from core.scenario.loader import load
from core.scenario.model import Scenario, Skill
from core.simulation.grid import OccupancyGrid
from core.simulation.mapping import VoxelMap, integrate
from core.simulation.physical import PhysicalWorld
from core.truth.ground_truth import mission_truth
from core.world.outcome import Done


@dataclass(frozen=True, slots=True)
class Row:
    """One measured task: median, min and max in milliseconds over ``runs`` timings."""

    scenario: str
    task: str
    runs: int
    median_ms: float
    min_ms: float
    max_ms: float


def _row(scenario: str, task: str, times: list[float]) -> Row:
    ms = [t * 1000 for t in times]
    return Row(scenario, task, len(ms), statistics.median(ms), min(ms), max(ms))


def _time(run: Callable[[], object]) -> float:
    start = time.perf_counter()
    run()
    return time.perf_counter() - start


def _scan_rows(scenario: Scenario, scans: int) -> list[Row]:
    with PhysicalWorld(scenario) as world:
        yaws = [2 * math.pi * k / scans for k in range(scans)]
        captured = [world.depth_scan(yaw) for yaw in yaws]
        frame = OccupancyGrid.filled(scenario.floor.size, world.config.resolution_for(scenario))
        vmap = VoxelMap.empty(frame, world.config.band)
        depth = [_time(partial(world.depth_scan, yaw)) for yaw in yaws]
        fused = [_time(partial(integrate, vmap, scan)) for scan in captured]
        both = [_time(partial(world.scan, yaw)) for yaw in yaws]
    name = scenario.name
    return [
        _row(name, "depth scan (128x96)", depth),
        _row(name, "integrate one scan", fused),
        _row(name, "scan + integrate", both),
    ]


def _plan_rows(scenario: Scenario, repeats: int) -> list[Row]:
    setups: list[float] = []
    go_tos: list[float] = []
    rows: list[Row] = []
    for mission in scenario.missions:
        plan = mission_truth(scenario, mission).plan
        whole: list[float] = []
        for _ in range(repeats):
            world = PhysicalWorld(scenario)
            setups.append(_time(world.setup))
            started = time.perf_counter()
            for decision in plan:
                began = time.perf_counter()
                result = world.execute(decision)
                if not isinstance(result, Done):
                    raise RuntimeError(f"{mission.id}: {decision.text} failed: {result}")
                if decision.skill is Skill.GO_TO:
                    go_tos.append(time.perf_counter() - began)
            whole.append(time.perf_counter() - started)
            world.close()
        rows.append(_row(scenario.name, f"whole plan {mission.id} ({len(plan)} steps)", whole))
    return [
        _row(scenario.name, "set-up", setups),
        _row(scenario.name, "go to (look, plan, drive)", go_tos),
        *rows,
    ]


def measure(repeats: int = 3, scans: int = 36) -> list[Row]:
    """All figures, for every shipped scenario."""
    rows: list[Row] = []
    for name in scenarios.names():
        scenario = load(name)
        rows += _scan_rows(scenario, scans)
        rows += _plan_rows(scenario, repeats)
    return rows


def render(rows: list[Row]) -> str:
    """The figures as a Markdown table."""
    lines = [
        "| scenario | task | runs | median ms | min ms | max ms |",
        "|---|---|---:|---:|---:|---:|",
    ]
    lines += [
        f"| {r.scenario} | {r.task} | {r.runs} | {r.median_ms:.1f} | {r.min_ms:.1f} "
        f"| {r.max_ms:.1f} |"
        for r in rows
    ]
    return "\n".join(lines)


def main() -> None:
    """Command-line entry: print the figures as a table, or as JSON with ``--json``."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0] if __doc__ else None)
    parser.add_argument("--json", action="store_true", help="print JSON instead of a table")
    parser.add_argument("--repeats", type=int, default=3, help="runs of each whole plan")
    parser.add_argument("--scans", type=int, default=36, help="scans timed per scenario")
    options = parser.parse_args()
    rows = measure(options.repeats, options.scans)
    print(json.dumps([asdict(r) for r in rows]) if options.json else render(rows))


if __name__ == "__main__":
    main()
