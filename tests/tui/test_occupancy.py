"""The occupancy map in text cells: it fits, keeps north up, and marks what it should."""

from __future__ import annotations

import math
from contextlib import AbstractContextManager, nullcontext
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st
from rich.text import Text

from core.operation.worlds import OpenWorld
from core.scenario.loader import load
from core.scenario.model import Scenario
from core.simulation.grid import FREE, OCCUPIED, UNKNOWN, OccupancyGrid
from core.simulation.snapshot import WorldPicture
from core.truth.executor import SymbolicExecutor
from heracles_tui.app import operator_app
from heracles_tui.widgets.occupancy import (
    PLACE_STYLE,
    OccupancyPanel,
    legend,
    map_rows,
    place_label,
    place_labels,
    robot_glyph,
    unique_labels,
)
from tests.tui.console import APPLE, APPLE_TASK, session, until

SCENARIOS = Path(__file__).parents[2] / "scenarios"


@pytest.fixture(scope="module")
def kitchen() -> Scenario:
    return load(SCENARIOS / "kitchen.yaml")


def _picture(scenario: Scenario, robot: tuple[float, float, float]) -> WorldPicture:
    """An 8 m x 6 m floor at 0.1 m: walled, the top half unknown, the rest free."""
    cells = np.full((60, 80), FREE, dtype=np.int8)
    cells[30:, :] = UNKNOWN
    cells[0, :] = cells[:, 0] = cells[:, -1] = OCCUPIED
    return WorldPicture(
        scenario=scenario,
        grid=OccupancyGrid(cells, 0.1),
        robot=robot,
        objects={"apple": (7.5, 0.5)},
        held=None,
        open_containers=frozenset(),
        discovered=frozenset(),
        path=((1.0, 1.0), (2.0, 1.0)),
        scans=1,
    )


def test_north_is_up_and_everything_is_marked(kitchen: Scenario) -> None:
    rows = [row.plain for row in map_rows(_picture(kitchen, (1.05, 1.05, 0.0)), 80, 30)]
    assert len(rows) == 30 and all(len(row) == 80 for row in rows)
    assert set(rows[-1]) == {"█"}, "the wall at y = 0 is the bottom row"
    assert "·" in rows[0] and "·" not in rows[-2], "unknown (y > 3 m) is at the top"
    assert rows[-6][10] == "→", "the robot at (1.05, 1.05) heading east"
    assert rows[-5][20] == "•" and rows[-3][75] == "*", "the path and the apple"


@given(width=st.integers(1, 200), height=st.integers(1, 60))
def test_the_map_always_fits(kitchen: Scenario, width: int, height: int) -> None:
    rows = map_rows(_picture(kitchen, (4.0, 3.0, 1.0)), width, height)
    assert 1 <= len(rows) <= height and all(1 <= row.cell_len <= width for row in rows)


def test_labels_and_headings() -> None:
    assert [place_label(p) for p in ("location_A", "by_fridge", "table")] == ["A", "F", "T"]
    assert robot_glyph(math.pi / 2) == "↑" and robot_glyph(-math.pi / 2) == "↓"
    assert robot_glyph(math.pi) == "←" and robot_glyph(2 * math.pi) == "→"


def test_the_legend_names_every_place_letter(kitchen: Scenario) -> None:
    text = legend(kitchen).plain
    for location in kitchen.locations:
        assert f"{place_label(location.id)} {location.name}" in text
    assert "robot, heading" in text and "obstacle" in text and "unknown" in text


def test_labels_are_unique_two_letters_or_a_digit_where_one_letter_repeats() -> None:
    city = load(SCENARIOS / "city.yaml")
    labels = place_labels(city)
    assert labels["location_D"] == "D" and labels["depot"] == "De", "not D twice"
    assert len(set(labels.values())) == len(labels)
    text = legend(city).plain
    assert "D location D" in text and "De the depot" in text
    labels = unique_labels([*labels, "dock", "yard_D"])
    assert len(set(labels.values())) == len(labels)
    assert labels["depot"] == "De" and labels["dock"] == "Do"
    assert {labels["location_D"], labels["yard_D"]} == {"D1", "D2"}


@pytest.mark.parametrize("width", [38, 60, 78, 158])
def test_the_legend_wraps_between_entries_never_inside_one(width: int) -> None:
    city = load(SCENARIOS / "city.yaml")
    lines = [line.plain for line in legend(city).lines(width)]
    assert all(len(line) <= width for line in lines)
    joined = "\n".join(lines)
    for entry in ("↑ robot, heading", "De the depot", "D location D", "· unknown"):
        assert entry in joined, f"{entry!r} is split: {lines}"


def _labels_drawn(rows: list[Text]) -> list[str]:
    """The place labels on the map: runs of cells in the places' style."""
    found = []
    for row in rows:
        run = ""
        for n, char in enumerate(row.plain):
            if any(s.start <= n < s.end and s.style == PLACE_STYLE for s in row.spans):
                run += char
            elif run:
                found.append(run)
                run = ""
        if run:
            found.append(run)
    return found


@given(width=st.integers(12, 160), height=st.integers(6, 50))
def test_every_listed_label_is_drawn_even_under_objects_and_the_robot(
    width: int, height: int
) -> None:
    # Cones stand at location C and a hydrant at the depot; the robot stands on location B.
    city = load(SCENARIOS / "city.yaml")
    cells = np.full((170, 250), FREE, dtype=np.int8)
    centre = {loc.id: loc.centre for loc in city.locations}
    picture = WorldPicture(
        scenario=city,
        grid=OccupancyGrid(cells, 0.1),
        robot=(*centre["location_B"], 0.0),
        objects={"cone_1": centre["location_C"], "hydrant_2": centre["depot"]},
        held=None,
        open_containers=frozenset(),
        discovered=frozenset(),
        path=(),
        scans=1,
    )
    rows = map_rows(picture, width, height)
    screen = "\n".join(row.plain for row in rows)
    assert sorted(_labels_drawn(rows)) == sorted(place_labels(city).values()), screen
    assert screen.count("*") == 2 and screen.count("→") == 1, screen


@pytest.mark.anyio
async def test_on_a_small_terminal_v_brings_the_dfa_the_map_then_the_events(
    kitchen: Scenario, tmp_path: Path
) -> None:
    def drawn_world(scenario: Scenario) -> AbstractContextManager[OpenWorld]:
        return nullcontext(
            OpenWorld(SymbolicExecutor(scenario), lambda: _picture(kitchen, (1, 1, 0)))
        )

    made = replace(session(tmp_path, {APPLE_TASK: APPLE}), open_world=drawn_world)
    app = operator_app(made)
    async with app.run_test(size=(100, 30)) as pilot:
        panel = app.query_one(OccupancyPanel)
        await until(pilot, lambda: panel.picture is not None)
        await pilot.pause(0.2)
        mission, dfa = app.query_one("#mission"), app.query_one("#dfa")
        assert mission.display and not dfa.display and not panel.display
        await pilot.press("v")
        await pilot.pause(0.2)
        assert dfa.display and not mission.display
        await pilot.press("v")
        await pilot.pause(0.2)
        assert panel.display and not dfa.display
        await pilot.press("v")
        await pilot.pause(0.2)
        assert app.event_log.display and not panel.display and mission.display
        await pilot.press("v")
        await pilot.pause(0.2)
        assert mission.display and not app.event_log.display


@pytest.mark.anyio
async def test_the_console_shows_the_map_of_a_world_that_draws_one(
    kitchen: Scenario, tmp_path: Path
) -> None:
    pictures: list[WorldPicture] = []

    def picture() -> WorldPicture:
        pictures.append(_picture(kitchen, (1.0 + len(pictures), 1.0, 0.0)))
        return pictures[-1]

    def drawn_world(scenario: Scenario) -> AbstractContextManager[OpenWorld]:
        return nullcontext(OpenWorld(SymbolicExecutor(scenario), picture))

    made = replace(session(tmp_path, {APPLE_TASK: APPLE}), open_world=drawn_world)
    app = operator_app(made)
    async with app.run_test(size=(160, 48)) as pilot:
        panel = app.query_one(OccupancyPanel)
        await until(pilot, lambda: panel.picture is not None)
        assert panel.display
        await pilot.press("space")
        await until(pilot, lambda: len(pictures) == 2)
        await pilot.pause(0.2)
        assert panel.picture is pictures[-1]


@pytest.mark.anyio
async def test_the_symbolic_world_shows_no_map(tmp_path: Path) -> None:
    app = operator_app(session(tmp_path, {APPLE_TASK: APPLE}))
    async with app.run_test(size=(160, 48)) as pilot:
        await until(pilot, lambda: app.view.events > 0)
        assert not app.query_one(OccupancyPanel).display
