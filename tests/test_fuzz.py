"""Fuzzing the readers of user input: formulas, scenario files, calibrations, session logs.

Every input, however damaged, must end in a result or a :class:`core.errors.UserError`; any
other exception fails the test (hypothesis shrinks it to a small case). Each example must
also finish within the deadline, so a hang or an input that explodes (nested aliases, deep
brackets) fails as well. Inputs are random text and bytes, plus text built from each
format's own tokens and mutations of a valid file, which reach deeper than noise does.
"""

from __future__ import annotations

import json
import tempfile
import warnings
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from datetime import timedelta
from pathlib import Path
from typing import Any

import pytest
from hypothesis import HealthCheck, example, given, settings
from hypothesis import strategies as st

import scenarios
from core.calibration import CalibrationFile
from core.errors import UserError
from core.ltl.parser import parse
from core.replay.recording import recording_of
from core.scenario.loader import load, loads
from core.session_log import read_session_log

FUZZ = settings(
    max_examples=100,
    deadline=timedelta(seconds=5),
    suppress_health_check=[HealthCheck.too_slow, HealthCheck.filter_too_much],
)
"""The time bound is hypothesis's per-example deadline (generous: the machine is shared)."""

HERE = Path(__file__).parent
KITCHEN = scenarios.text("kitchen")
CALIBRATION = (HERE / "planner" / "fixtures" / "kitchen-paper-20.json").read_text()
SESSION_LOG = (HERE / "tui" / "fixtures" / "city_session.jsonl").read_text()

_FORMULA_TOKENS = st.sampled_from(
    ["F", "G", "X", "U", "R", "W", "M", "V", "&", "&&", "|", "^", "xor", "!", "~", "->",
     "<->", "=>", "(", ")", "[]", "<>", "true", "0", "1", "a", "b", "pi1", "F1", "café", '"',
     '"a b"', "\\", " ", "\t", "\n", "\x1b", "\u202e", "◇", "𝒰", "é", "\x00"]
)  # fmt: skip
_YAML_TOKENS = st.sampled_from(
    [":", ": ", "-", "- ", "[", "]", "{", "}", ",", "\n", "  ", "&a ", "*a", "&b ", "*b",
     "!!int ", "!!binary ", "!!timestamp ", "!!python/object ", "? ", "|", ">", "'", '"',
     "\\e", "\\x1b", "\\u202e", "#", "name", "kitchen", "missions", "formula", "F pi1", "1",
     "2020-13-01", "1e999", "~", "null", "\t", "\x00", "\ufeff", "%YAML 1.1\n", "---\n"]
)  # fmt: skip

_json_values: st.SearchStrategy[Any] = st.recursive(
    st.none() | st.booleans() | st.integers() | st.floats() | st.text(max_size=10),
    lambda inner: st.lists(inner, max_size=4) | st.dictionaries(st.text(max_size=6), inner),
    max_leaves=12,
)


def _joined(tokens: st.SearchStrategy[str]) -> st.SearchStrategy[str]:
    return st.lists(tokens, max_size=40).map("".join)


def _ends_well(read: Callable[[], object]) -> None:
    """Run ``read``; a UserError is a fine ending, any other exception fails the test."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        try:
            read()
        except UserError as error:
            assert error.message


@contextmanager
def _file(content: bytes) -> Iterator[Path]:
    with tempfile.TemporaryDirectory() as folder:
        path = Path(folder) / "input"
        path.write_bytes(content)
        yield path


def _edited(text: str, data: st.DataObject) -> str:
    """``text`` with a few characters cut, inserted or replaced, at random places."""
    chars = list(text)
    for _ in range(data.draw(st.integers(1, 4))):
        at = data.draw(st.integers(0, len(chars)))
        action = data.draw(st.sampled_from(["cut", "insert", "replace"]))
        if action == "cut" and at < len(chars):
            del chars[at : at + data.draw(st.integers(1, 40))]
        else:
            new = data.draw(st.text(max_size=3) | st.sampled_from(['"', "{", "]", ",", "\n"]))
            chars[at : at + (action == "replace")] = new
    return "".join(chars)


def _with_field(record: dict[str, Any], data: st.DataObject) -> dict[str, Any]:
    """``record`` with one field replaced by a random JSON value, or removed."""
    key = data.draw(st.sampled_from(sorted(record)))
    if data.draw(st.booleans()):
        return {k: v for k, v in record.items() if k != key}
    return {**record, key: data.draw(_json_values)}


# Formulas


@FUZZ
@given(st.text() | _joined(_FORMULA_TOKENS))
@example("a" + " & a" * 5000)
@example("(" * 3000 + "a" + ")" * 3000)
@example("!" * 5000 + "a")
@example("a U " * 3000 + "a")
def test_any_formula_text_parses_or_is_a_user_error(text: str) -> None:
    _ends_well(lambda: parse(text))


# Scenario files


@FUZZ
@given(st.text() | _joined(_YAML_TOKENS))
@example("a: &a [*a]")
@example("[" * 3000 + "]" * 3000)
@example("a: !!binary '%%%'")
@example("name: 2001-02-30")
def test_any_scenario_text_loads_or_is_a_user_error(text: str) -> None:
    _ends_well(lambda: loads(text, filename="fuzz.yaml"))


@FUZZ
@given(st.data())
def test_any_edited_scenario_file_loads_or_is_a_user_error(data: st.DataObject) -> None:
    text = _edited(KITCHEN, data)
    _ends_well(lambda: loads(text, filename="fuzz.yaml"))


@FUZZ
@given(st.binary(max_size=2000))
@example(bytes(range(256)))
@example(b"\xef\xbb\xbfname: kitchen\n")
def test_any_scenario_bytes_load_or_are_a_user_error(content: bytes) -> None:
    with _file(content) as path:
        _ends_well(lambda: load(path))


# Calibration files


@FUZZ
@given(st.binary(max_size=2000) | _joined(st.sampled_from(list('{}[]":,0123456789.e-')))
       .map(str.encode))  # fmt: skip
@example(b"[" * 5000)
@example(b'{"version": 1, "seed": 1e999}')
def test_any_calibration_bytes_read_or_are_a_user_error(content: bytes) -> None:
    with _file(content) as path:
        _ends_well(lambda: CalibrationFile.read(path))


@FUZZ
@given(st.data())
def test_any_edited_calibration_reads_or_is_a_user_error(data: st.DataObject) -> None:
    record = _with_field(json.loads(CALIBRATION), data)
    with _file(json.dumps(record).encode()) as path:
        _ends_well(lambda: CalibrationFile.read(path))


# Session logs


def _read_log(path: Path) -> None:
    recording_of(read_session_log(path))


@FUZZ
@given(st.binary(max_size=2000))
@example(b'{"type": "header", "schema_version": 1}\n' + b"[" * 5000 + b"\n")
def test_any_session_log_bytes_read_or_are_a_user_error(content: bytes) -> None:
    with _file(content) as path:
        _ends_well(lambda: _read_log(path))


@FUZZ
@given(st.data())
def test_any_edited_session_log_reads_or_is_a_user_error(data: st.DataObject) -> None:
    lines = SESSION_LOG.splitlines()
    index = data.draw(st.integers(0, len(lines) - 1))
    how = data.draw(st.sampled_from(["field", "text", "drop", "repeat"]))
    if how == "field":
        lines[index] = json.dumps(_with_field(json.loads(lines[index]), data))
    elif how == "text":
        lines[index] = _edited(lines[index], data)
    elif how == "drop":
        del lines[index]
    else:
        lines.insert(index, lines[index])
    with _file(("\n".join(lines) + "\n").encode()) as path:
        _ends_well(lambda: _read_log(path))


@FUZZ
@given(st.data())
def test_any_edited_log_header_reads_or_is_a_user_error(data: st.DataObject) -> None:
    lines = SESSION_LOG.splitlines()
    header = json.loads(lines[0])
    if data.draw(st.booleans()):
        header = _with_field(header, data)
    else:
        model = _with_field(header["scenario_model"], data)
        header = {**header, "scenario_model": model}
    with _file(("\n".join([json.dumps(header), *lines[1:]]) + "\n").encode()) as path:
        _ends_well(lambda: _read_log(path))


def test_a_header_field_of_the_wrong_kind_is_a_user_error() -> None:
    """On a version 1 log, without the hash chain that would refuse the edit first."""
    records = [json.loads(line) for line in SESSION_LOG.splitlines()]
    lines = [json.dumps({k: v for k, v in r.items() if k != "chain"}) for r in records]
    for value in (None, "", "0.1x", [0.1], 1e400):
        header = {**json.loads(lines[0]), "schema_version": 1, "alpha": value, "seed": value}
        content = ("\n".join([json.dumps(header), *lines[1:]]) + "\n").encode()
        expected = r"line 1: the header's 'alpha' is .*, not a number"
        with _file(content) as path, pytest.raises(UserError, match=expected):
            _read_log(path)
