"""Every size in a scenario file has an upper bound, and every number is finite (issue 28,
item 4): each refusal names the file, the line and the field."""

from __future__ import annotations

import math
import subprocess
import sys
from pathlib import Path

import pytest
from hypothesis import given
from hypothesis import strategies as st

import scenarios
from core.errors import UserError
from core.ltl.dfa import DEFAULT_MAX_APS
from core.scenario.loader import loads
from core.scenario.model import MAX_GRID_CELLS, MAX_HORIZON, MAX_METRES

KITCHEN = scenarios.text("kitchen")
FLOOR = "floor:\n  size: [8.0, 6.0]"
ROBOT = "position: [2.5, 0.8]\n  heading: 1.5708\n  radius: 0.3"
PREDICATE = "text: Deliver Coke can 1 to location B\n"
HERACLES = str(Path(sys.executable).with_name("heracles"))


def _error(old: str, new: str) -> str:
    assert old in KITCHEN
    with pytest.raises(UserError) as caught:
        loads(KITCHEN.replace(old, new, 1), filename="kitchen.yaml")
    return caught.value.message


def _line(needle: str) -> int:
    return next(i for i, line in enumerate(KITCHEN.splitlines(), 1) if needle in line)


@pytest.mark.parametrize(
    ("value", "words"),
    [
        ("1e308", "less than or equal to 1000"),
        ("1e400", "finite number"),
        (".inf", "finite number"),
        (".nan", "finite number"),
        ("true", "expected a number, not true or false"),
    ],
)
def test_a_floor_size_past_the_bound_or_not_finite_is_refused(value: str, words: str) -> None:
    message = _error(FLOOR, f"floor:\n  size: [{value}, 6.0]")
    assert message.startswith(
        f"kitchen.yaml, line {_line('size: [8.0, 6.0]')}, field floor.size[0]"
    )
    assert words in message


def test_a_floor_too_fine_for_the_grid_names_its_cells() -> None:
    message = _error(FLOOR, "floor:\n  size: [1000, 1000]")
    line = _line("size: [8.0, 6.0]")
    assert f"kitchen.yaml, line {line}, field floor.size: a floor of 1000 x 1000 m has" in message
    assert f"more than the {MAX_GRID_CELLS:,} a scenario may have" in message


@pytest.mark.parametrize(
    ("robot", "field"),
    [
        ("position: [2.5, 0.8]\n  heading: .nan\n  radius: 0.3", "robot.heading"),
        ("position: [2.5, 0.8]\n  heading: -.inf\n  radius: 0.3", "robot.heading"),
        ("position: [.nan, 0.8]\n  heading: 1.5708\n  radius: 0.3", "robot.position[0]"),
        ("position: [2.5, .inf]\n  heading: 1.5708\n  radius: 0.3", "robot.position[1]"),
    ],
)
def test_headings_and_positions_must_be_finite(robot: str, field: str) -> None:
    message = _error(ROBOT, robot)
    assert f", field {field}: input should be a finite number" in message


def test_a_robot_radius_below_a_centimetre_is_refused() -> None:
    message = _error(ROBOT, "position: [2.5, 0.8]\n  heading: 1.5708\n  radius: 0.001")
    assert f"line {_line('radius: 0.3')}, field robot.radius" in message
    assert "greater than or equal to 0.01" in message


@pytest.mark.parametrize(
    ("value", "words"),
    [
        (str(MAX_HORIZON + 1), f"less than or equal to {MAX_HORIZON}"),
        ("0", "greater than 0"),
        ("true", "valid integer"),
        ("7.0", "valid integer"),
    ],
)
def test_the_horizon_is_a_whole_number_up_to_the_bound(value: str, words: str) -> None:
    message = _error("horizon: 7", f"horizon: {value}")
    assert message.startswith(f"kitchen.yaml, line {_line('horizon: 7')}, field horizon: ")
    assert words in message


def test_a_predicates_own_horizon_has_the_same_bound() -> None:
    message = _error(PREDICATE, f"{PREDICATE}        horizon: {MAX_HORIZON + 1}\n")
    line = _line(PREDICATE.strip()) + 1
    field = "missions[0].predicates.pi1.horizon"
    assert message.startswith(f"kitchen.yaml, line {line}, field {field}: input should be less")


def test_the_largest_bounds_are_accepted() -> None:
    text = KITCHEN.replace("horizon: 7", f"horizon: {MAX_HORIZON}")
    text = text.replace(PREDICATE, f"{PREDICATE}        horizon: {MAX_HORIZON}\n")
    scenario = loads(text.replace("height: 2.5}", f"height: {MAX_METRES:g}}}", 1))
    assert scenario.horizon == MAX_HORIZON
    assert scenario.walls[0].height == MAX_METRES


def test_a_mission_with_more_atoms_than_a_run_accepts_is_refused() -> None:
    count = DEFAULT_MAX_APS + 1
    formula = " & ".join(f"F p{i}" for i in range(count))
    predicates = "".join(
        f"      p{i}:\n        text: Deliver the apple to location A\n" for i in range(count)
    )
    mission = (
        "missions:\n  - id: wide\n"
        f"    formula: {formula}\n    predicates:\n{predicates}"
        "  - id: a_can_then_the_apple"
    )
    message = _error("missions:\n  - id: a_can_then_the_apple", mission)
    assert message.startswith(
        f"kitchen.yaml, line {_line('missions:') + 2}, field missions[0].formula: the formula has "
        f"{count} distinct atoms, more than the {DEFAULT_MAX_APS} a mission may have"
    )


def _yaml_float(value: float) -> str:
    if math.isnan(value):
        return ".nan"
    if math.isinf(value):
        return ".inf" if value > 0 else "-.inf"
    return repr(value)


@given(width=st.floats(), heading=st.floats())
def test_any_floor_width_and_heading_load_within_bounds_or_are_user_errors(
    width: float, heading: float
) -> None:
    text = KITCHEN.replace(FLOOR, f"floor:\n  size: [{_yaml_float(width)}, 6.0]")
    text = text.replace("heading: 1.5708", f"heading: {_yaml_float(heading)}")
    try:
        scenario = loads(text)
    except UserError:
        return
    assert 0 < scenario.floor.size[0] <= MAX_METRES
    assert math.isfinite(scenario.robot.heading)


def test_validate_refuses_an_overflowing_floor_with_exit_2(tmp_path: Path) -> None:
    path = tmp_path / "huge.yaml"
    path.write_text(KITCHEN.replace(FLOOR, "floor:\n  size: [1e400, 6.0]"))
    result = subprocess.run(
        [HERACLES, "scenario", "validate", str(path)], capture_output=True, text=True, check=False
    )
    assert result.returncode == 2, result.stderr
    assert "internal error" not in result.stderr
    assert f"{path}, line 11, field floor.size[0]: input should be a finite number" in result.stderr
