"""Scenario files load, and every kind of mistake is reported with file, line and field."""

import warnings
from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import scenarios
from core.errors import UserError
from core.scenario.loader import MAX_FILE_BYTES, OperatorJudgedWarning, load, loads
from core.scenario.model import Scenario

KITCHEN = scenarios.text("kitchen")


def _line_of(text: str, needle: str) -> int:
    return next(i for i, line in enumerate(text.splitlines(), 1) if needle in line)


def _error(text: str) -> str:
    with pytest.raises(UserError) as caught:
        loads(text, filename="kitchen.yaml")
    return caught.value.message


@pytest.mark.parametrize("name", scenarios.names())
def test_every_shipped_scenario_loads_without_warnings(name: str) -> None:
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        scenario = load(name)
    assert isinstance(scenario, Scenario)
    assert scenario.name == name


def test_shipped_scenarios_include_the_papers_two() -> None:
    assert {"kitchen", "city"} <= set(scenarios.names())


def test_load_reads_a_path(tmp_path: object) -> None:
    from pathlib import Path

    path = Path(str(tmp_path)) / "mine.yaml"
    path.write_text(KITCHEN, encoding="utf-8")
    assert load(path).name == "kitchen"


def test_load_of_a_missing_file_names_the_shipped_ones() -> None:
    with pytest.raises(UserError, match=r"no scenario file 'nowhere\.yaml'.*city, kitchen"):
        load("nowhere.yaml")


def test_missing_field() -> None:
    message = _error(KITCHEN.replace("floor:\n  size: [8.0, 6.0]\n", ""))
    assert message.startswith("kitchen.yaml, line ")
    assert "field floor: the required field 'floor' is missing" in message


def test_unknown_key_lists_the_expected_keys() -> None:
    text = KITCHEN.replace("horizon: 7", "horizon: 7\ncolour: red")
    message = _error(text)
    assert f"line {_line_of(text, 'colour')}, field colour: unknown key 'colour'" in message
    assert "expected one of: name, description, floor" in message


def test_unknown_key_inside_a_goal() -> None:
    text = KITCHEN.replace("{object: apple, to: location_A}", "{objekt: apple, to: location_A}", 1)
    message = _error(text)
    assert "field missions[1].predicates.pi1.goal.deliver.objekt: unknown key" in message
    assert "expected one of: object, to" in message
    assert f"line {_line_of(text, 'objekt')}" in message


def test_wrong_type() -> None:
    message = _error(KITCHEN.replace("horizon: 7", "horizon: seven"))
    assert "field horizon: input should be a valid integer" in message
    assert "(got 'seven')" in message


def test_unknown_object_in_a_goal() -> None:
    text = KITCHEN.replace("{object: apple, to: location_A}", "{object: aple, to: location_A}", 1)
    message = _error(text)
    assert f"line {_line_of(text, 'aple,')}" in message
    assert "field missions[1].predicates.pi1.goal.deliver.object" in message
    assert "there is no object 'aple' in this scenario; expected one of: apple, coke_1" in message


GROUPED = (
    "goal: {all: [{deliver: {object: apple, to: location_A}}, "
    "{deliver: {object: pen, to: location_B}}]}"
)


def test_a_goal_of_several_parts_holds_them_all_and_may_have_its_own_horizon() -> None:
    text = KITCHEN.replace(
        "goal: {deliver: {object: apple, to: location_A}}", GROUPED + "\n        horizon: 14", 1
    )
    predicate = loads(text, filename="kitchen.yaml").missions[1].predicates["pi1"]
    assert predicate.goal is not None and len(predicate.goal.conditions) == 2
    assert predicate.horizon == 14
    scenario = loads(text, filename="kitchen.yaml")
    assert scenario.horizon_of(predicate) == 14
    assert scenario.horizon_of(scenario.missions[2].predicates["pi1"]) == scenario.horizon


def test_unknown_object_in_a_part_of_a_goal() -> None:
    text = KITCHEN.replace(
        "goal: {deliver: {object: apple, to: location_A}}", GROUPED.replace("pen", "pne"), 1
    )
    message = _error(text)
    assert f"line {_line_of(text, 'pne')}" in message
    assert "field missions[1].predicates.pi1.goal.all[1].deliver.object" in message
    assert "there is no object 'pne'" in message


def test_a_goal_of_no_parts() -> None:
    text = KITCHEN.replace("goal: {deliver: {object: apple, to: location_A}}", "goal: {all: []}", 1)
    assert "goal.all: tuple should have at least 1 item" in _error(text)


def test_unknown_location_of_an_object() -> None:
    text = KITCHEN.replace(
        "name: the tin can, location: shelf", "name: the tin can, location: attic"
    )
    message = _error(text)
    assert f"line {_line_of(text, 'attic')}, field objects[4].location" in message
    assert "there is no location 'attic'" in message


def test_object_inside_a_container_elsewhere() -> None:
    message = _error(
        KITCHEN.replace("location: by_drawer, inside: drawer", "location: table, inside: drawer")
    )
    assert "inside 'drawer', which is used from 'by_drawer'" in message


def test_location_outside_the_floor() -> None:
    text = KITCHEN.replace("centre: [6.5, 0.9]", "centre: [9.5, 0.9]")
    message = _error(text)
    assert f"line {_line_of(text, '[9.5, 0.9]')}, field locations[6].centre" in message
    assert "outside the floor [0, 8] x [0, 6]" in message


def test_negative_size() -> None:
    text = KITCHEN.replace(
        "centre: [6.5, 2.5], size: [1.0, 1.0]", "centre: [6.5, 2.5], size: [-1.0, 1.0]"
    )
    message = _error(text)
    assert "field locations[5].size[0]: input should be greater than 0 (got -1.0)" in message


def test_overlapping_locations() -> None:
    message = _error(KITCHEN.replace("centre: [6.5, 0.9]", "centre: [6.5, 2.0]"))
    assert "location 'location_B' overlaps location 'location_A'" in message


def test_robot_off_the_floor() -> None:
    message = _error(KITCHEN.replace("position: [2.5, 0.8]", "position: [2.5, -0.8]"))
    assert "field robot.position: the robot's start position lies (partly) outside" in message


def test_duplicate_ids_and_names() -> None:
    message = _error(
        KITCHEN.replace(
            "{id: coke_2, label: Coke can, name: Coke can 2",
            "{id: coke_1, label: Coke can, name: Coke can 1",
        )
    )
    assert "kitchen.yaml has 3 problems:" in message
    assert "the id 'coke_1' is already used in objects" in message
    assert "the name 'Coke can 1' is already used in objects" in message


def test_goal_with_two_conditions() -> None:
    text = KITCHEN.replace(
        "goal: {deliver: {object: apple, to: location_A}}",
        "goal: {at: {location: table}, deliver: {object: apple, to: location_A}}",
        1,
    )
    message = _error(text)
    assert "exactly one of the keys deliver, open, at, holding, all; found 2" in message
    assert "under all" in message


def test_yaml_syntax_error_gives_line_and_column() -> None:
    message = _error(KITCHEN.replace("horizon: 7", "horizon: [7"))
    assert "kitchen.yaml, line 13, column 7: this is not valid YAML" in message


def test_duplicate_key() -> None:
    text = KITCHEN.replace("horizon: 7", "horizon: 7\nhorizon: 8")
    assert _error(text) == (
        f"kitchen.yaml, line {_line_of(text, 'horizon: 8')}: the key 'horizon' appears twice "
        "in the same mapping; keep one."
    )


def test_empty_file_and_non_mapping() -> None:
    assert "is empty" in _error("")
    assert "line 1, field (top level): input should be a valid dictionary" in _error("- a\n")


def test_predicates_without_goal_are_flagged() -> None:
    text = KITCHEN.replace(
        "      pi1:\n        text: Deliver the apple to location A\n"
        "        goal: {deliver: {object: apple, to: location_A}}\n\n  - id: water",
        "      pi1:\n        text: Tidy up the table\n\n  - id: water",
    )
    with pytest.warns(OperatorJudgedWarning, match=r"operator must judge them: apple_to_A\.pi1"):
        scenario = loads(text, filename="kitchen.yaml")
    assert scenario.operator_judged == (("apple_to_A", "pi1"),)
    assert scenario.mission("apple_to_A").operator_judged == ("pi1",)


def test_unknown_mission_id_lists_the_known_ones() -> None:
    with pytest.raises(
        UserError, match="no mission 'nope'; its missions are: a_can_then_the_apple, apple_to_A"
    ):
        load("kitchen").mission("nope")


def test_formula_syntax_error_points_at_the_column() -> None:
    text = KITCHEN.replace("formula: F pi1 & (!pi1 U pi2)", "formula: F pi1 & (!pi1 U")
    message = _error(text)
    assert f"line {_line_of(text, '(!pi1 U')}, field missions[3].formula: Syntax error" in message
    assert message.endswith("^")


def test_formula_must_be_cosafe() -> None:
    message = _error(KITCHEN.replace("formula: F pi1 & (!pi1 U pi2)", "formula: G pi1 & F pi2"))
    assert "field missions[3].formula: The mission is not co-safe" in message


def test_formula_atoms_must_be_the_predicates() -> None:
    message = _error(KITCHEN.replace("formula: F pi1 & (!pi1 U pi2)", "formula: F pi1 & F pi3"))
    assert "field missions[3].formula: the formula uses 'pi3', which is not one of" in message
    assert "field missions[3].predicates.pi2: the predicate 'pi2' does not occur" in message


def test_ids_must_be_identifiers() -> None:
    message = _error(KITCHEN.replace("{id: tin_can,", "{id: tin can,"))
    assert "field objects[4].id: expected an id: a letter or underscore" in message
    assert "(got 'tin can')" in message


def test_unknown_skill_lists_the_skills() -> None:
    message = _error(KITCHEN.replace("skills: [go_to,", "skills: [fly,"))
    assert "field skills[0]: input should be 'go_to', 'pick_up', 'put_down'" in message


def test_lookups_by_id() -> None:
    kitchen = load("kitchen")
    assert kitchen.location("by_fridge").name == "the fridge"
    assert kitchen.object("pen").inside == "drawer"
    assert kitchen.container("drawer").opening == "drawer"
    with pytest.raises(KeyError, match="attic"):
        kitchen.location("attic")


@settings(max_examples=80, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(
    cuts=st.lists(st.integers(0, len(KITCHEN) - 1), max_size=3),
    inserts=st.lists(
        st.tuples(st.integers(0, len(KITCHEN)), st.sampled_from(list(":-[]{}, \n\t'\"#&*!|>x0"))),
        max_size=3,
    ),
)
def test_any_damaged_file_loads_or_raises_a_user_error(
    cuts: list[int], inserts: list[tuple[int, str]]
) -> None:
    text = list(KITCHEN)
    for at in sorted(set(cuts), reverse=True):
        del text[at]
    for at, char in inserts:
        text.insert(min(at, len(text)), char)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", OperatorJudgedWarning)
        try:
            loads("".join(text), filename="kitchen.yaml")
        except UserError as error:
            assert error.message.startswith("kitchen.yaml")


def _laughs(levels: int) -> str:
    """A "billion laughs" file: each level is a list of nine aliases of the one before."""
    lines = ["l0: &l0 [lol, lol, lol, lol, lol, lol, lol, lol, lol]"]
    for level in range(1, levels):
        lines.append(f"l{level}: &l{level} [{', '.join([f'*l{level - 1}'] * 9)}]")
    return "\n".join(lines) + "\n"


def test_a_billion_laughs_file_is_refused_quickly() -> None:
    text = _laughs(10)
    assert len(text) < 1000
    message = _error(text)
    assert "more than 100,000 values" in message and "aliases" in message


def _load_text(text: str) -> Scenario:
    return loads(text, filename="kitchen.yaml")


def test_a_few_aliases_still_work() -> None:
    text = KITCHEN.replace("size: [8.0, 6.0]", "size: &floor_size [8.0, 6.0]", 1)
    assert _load_text(text).floor.size == (8.0, 6.0)


def test_an_alias_inside_its_own_anchor_is_refused() -> None:
    assert "refers to a list or mapping that contains it" in _error("a: &a [1, *a]\n")


def test_deep_nesting_is_refused_not_a_crash() -> None:
    assert "nest more than" in _error("[" * 5000 + "]" * 5000 + "\n")
    assert "nest more than" in _error("a: " + "{b: " * 300 + "1" + "}" * 300 + "\n")


@pytest.mark.parametrize(
    ("text", "words"),
    [
        ("name: 2020-99-99\n", "month must be in 1..12"),
        ('name: !!int "x"\n', "invalid literal for int()"),
        ("name: !!int\n", "a value that cannot be read"),
        ("name: !!timestamp\n", "a value that cannot be read"),
        ("name: kit\x00chen\n", "line 1, column 10: the character U+0000 (NUL)"),
    ],
)
def test_values_yaml_cannot_read_are_user_errors(text: str, words: str) -> None:
    message = _error(text)
    assert message.startswith("kitchen.yaml, line 1")
    assert words in message


def test_a_binary_file_is_named_as_not_utf8(tmp_path: Path) -> None:
    path = tmp_path / "garbage.yaml"
    path.write_bytes(bytes(range(256)) * 4)
    with pytest.raises(UserError, match=r"garbage\.yaml, line 2: this is not UTF-8 text"):
        load(path)


def test_a_file_over_the_size_cap_is_refused_unread(tmp_path: Path) -> None:
    path = tmp_path / "huge.yaml"
    path.write_text("# " + "x" * MAX_FILE_BYTES + "\n", encoding="utf-8")
    with pytest.raises(UserError, match=r"huge\.yaml is larger than 1,000,000 bytes"):
        load(path)
    with pytest.raises(UserError, match="longer than 1,000,000 characters"):
        loads(path.read_text(encoding="utf-8"))


def test_a_directory_is_called_a_directory(tmp_path: Path) -> None:
    with pytest.raises(UserError, match="is a directory, not a scenario file"):
        load(tmp_path)


def test_a_dangling_link_or_a_device_is_not_a_missing_file(tmp_path: Path) -> None:
    link = tmp_path / "s.yaml"
    link.symlink_to(tmp_path / "gone.yaml")
    with pytest.raises(UserError, match=r"s\.yaml is a symbolic link to .*gone\.yaml, which"):
        load(link)
    with pytest.raises(UserError, match=r"/dev/null is a device, not a scenario file"):
        load("/dev/null")


def test_a_shipped_name_wins_over_a_directory_of_that_name(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    (tmp_path / "kitchen").mkdir()
    monkeypatch.chdir(tmp_path)
    assert load("kitchen").name == "kitchen"


@pytest.mark.parametrize(
    ("old", "new", "field"),
    [
        (
            "text: Deliver the apple to location A",
            'text: "\\e[2JDeliver the apple to location A"',
            "missions[0].predicates.pi4.text",
        ),
        ("name: the fridge, centre", 'name: "the \\u202efridge", centre', "locations[3].name"),
        ("label: Coke can, name: Coke can 1", 'label: "Coke\\x9bcan", name: x', "objects[0].label"),
        ("description: A kitchen with", 'description: "\\x07" # A kitchen with', "description"),
        ("formula: F pi1\n", 'formula: "F pi1\\e[0m"\n', "missions[1].formula"),
    ],
)
def test_control_characters_in_texts_are_refused_at_their_line(
    old: str, new: str, field: str
) -> None:
    assert old in KITCHEN
    message = _error(KITCHEN.replace(old, new, 1))
    assert f"line {_line_of(KITCHEN, old.strip())}, field {field}:" in message
    assert "U+" in message
    assert all(char.isprintable() for char in message.replace("\n", ""))


@pytest.mark.parametrize(
    ("old", "new", "field", "named"),
    [
        (
            "text: Deliver the apple to location A",
            'text: "Deliver the apple\u200b to location A"',
            "missions[0].predicates.pi4.text",
            "invisible character U+200B (ZERO WIDTH SPACE)",
        ),
        (
            "name: the fridge, centre",
            'name: "\ufeffthe fridge", centre',
            "locations[3].name",
            "U+FEFF (ZERO WIDTH NO-BREAK SPACE)",
        ),
        (
            "label: Coke can, name: Coke can 1",
            'label: Coke can, name: "Coke\u00adcan 1"',
            "objects[0].name",
            "U+00AD (SOFT HYPHEN)",
        ),
        (
            "label: Coke can, name: Coke can 1",
            'label: Coke can, name: "Coke can 1\U000e0031"',
            "objects[0].name",
            "U+E0031 (TAG DIGIT ONE)",
        ),
        (
            "label: Coke can, name: Coke can 1",
            'label: Coke can, name: "Coke\u00a0can 1"',
            "objects[0].name",
            "U+00A0 (NO-BREAK SPACE)",
        ),
        (
            "text: Deliver the apple to location A",
            'text: "Deliver the \u0430pple to location A"',
            "missions[0].predicates.pi4.text",
            "mixes Cyrillic and Latin letters in the word '\u0430pple'",
        ),
    ],
)
def test_invisible_and_mixed_script_names_are_refused_at_their_field(
    old: str, new: str, field: str, named: str
) -> None:
    """Two decisions must never print alike: "the apple" with a zero-width space, or with a
    Cyrillic a (U+0430), would look like the real one on the operator's screen."""
    assert old in KITCHEN
    message = _error(KITCHEN.replace(old, new, 1))
    assert f"line {_line_of(KITCHEN, old.strip())}, field {field}:" in message
    assert named in message, message
    assert "write plain spaces, and each word in one script" in message


def test_names_in_other_scripts_stay_valid() -> None:
    text = KITCHEN.replace("name: the fridge, centre", "name: der Kühlschrank 冷蔵庫, centre", 1)
    assert "der Kühlschrank 冷蔵庫" in {x.name for x in _load_text(text).locations}


def test_a_description_may_span_lines() -> None:
    text = KITCHEN.replace("description: A kitchen", "description: |\n  Two\n  lines. A kitchen", 1)
    assert "\n" in _load_text(text).description


@pytest.mark.parametrize(
    ("description", "difficulty"),
    [
        ("Medium; the paper's Fig. 5 mission.", "medium"),
        ("  HARD ; four deliveries", "hard"),
        ("Easy formula, but the fridge must be opened first; then the bottle.", None),
        ("Tricky; not one of the paper's classes.", None),
        ("", None),
    ],
)
def test_a_mission_states_its_difficulty_by_starting_its_description_with_it(
    description: str, difficulty: str | None
) -> None:
    mission = load("kitchen").missions[0].model_copy(update={"description": description})
    assert mission.difficulty == difficulty
