"""The checked-in JSON Schema matches the model."""

from importlib.resources import files

from core.scenario.schema import SCHEMA_FILE, json_schema, schema_text


def test_checked_in_schema_is_current() -> None:
    checked_in = files("scenarios").joinpath(SCHEMA_FILE).read_text(encoding="utf-8")
    assert checked_in == schema_text(), (
        "scenarios/scenario.schema.json is stale; regenerate it with "
        "`heracles scenario schema > scenarios/scenario.schema.json`"
    )


def test_schema_forbids_unknown_keys_and_names_the_sections() -> None:
    schema = json_schema()
    assert schema["additionalProperties"] is False
    assert {"floor", "locations", "objects", "missions", "robot"} <= set(schema["properties"])
    assert set(schema["required"]) == {"name", "floor", "locations", "robot", "skills"}
