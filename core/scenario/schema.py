"""The JSON Schema of scenario files, for editors and for checking files outside Python.

The checked-in copy is ``scenarios/scenario.schema.json``; a test fails when it differs
from :func:`schema_text`, and ``heracles scenario schema`` prints a fresh one.
"""

import json
from typing import Any

from core.scenario.model import Scenario

SCHEMA_FILE = "scenario.schema.json"
"""Name of the checked-in schema inside the ``scenarios`` package."""


def json_schema() -> dict[str, Any]:
    """The JSON Schema (draft 2020-12) of a scenario file."""
    schema = Scenario.model_json_schema()
    return {
        "$schema": "https://json-schema.org/draft/2020-12/schema",
        "title": "HERACLEs scenario",
        **schema,
    }


def schema_text() -> str:
    """The schema as the stable JSON text that is checked in (sorted keys, newline at end)."""
    return json.dumps(json_schema(), indent=2, sort_keys=True) + "\n"
