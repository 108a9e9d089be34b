"""The typed session header: what the writer writes is what every reader reads."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import pytest

from core.choices import HelpPolicy, WorldKind
from core.errors import UserError
from core.session_header import read_header
from core.session_log import read_session_log
from tests.planner.replayed import lines, relog
from tests.tui.recorded import FIXTURE


def _header_with(tmp_path: Path, **changes: Any) -> Path:
    records = lines(FIXTURE)
    records[0] = {**records[0], **changes}
    return relog(tmp_path / "edited.jsonl", records)


def test_the_committed_log_header_reads_back_field_for_field() -> None:
    log = read_session_log(FIXTURE)
    header = read_header(log)
    assert header.planner == "heracles" and header.world is WorldKind.SYMBOLIC
    assert header.help is HelpPolicy.OPERATOR and header.scenario_model is not None
    written = {k: v for k, v in log.header.items() if k not in ("type", "schema_version")}
    assert header.record() == written, "writing a read header changes nothing"


def test_a_field_this_version_does_not_know_is_refused(tmp_path: Path) -> None:
    with pytest.raises(UserError, match=r"line 1: the header has a field 'weather' this heracles"):
        read_header(read_session_log(_header_with(tmp_path, weather="fine")))


@pytest.mark.parametrize(
    ("changes", "message"),
    [
        ({"seed": 1.5}, "the header's 'seed' is 1.5, not an integer"),
        ({"padded": "yes"}, "the header's 'padded' is 'yes', not true or false"),
        (
            {"planner": "random"},
            "the header's 'planner' is 'random', not one of heracles, saycan, knowno",
        ),
        (
            {"help": "a friend"},
            "the header's 'help' is 'a friend', not one of operator, oracle, expert, none",
        ),
        ({"q_bar": "0.7"}, "the header's 'q_bar' is '0.7', not a number"),
        ({"nonconformity": "0.1"}, "the header's 'nonconformity' is not a list of scores"),
        ({"model": 7}, "the header's 'model' is 7, not a text"),
    ],
)
def test_a_field_of_the_wrong_kind_names_the_field(
    tmp_path: Path, changes: dict[str, Any], message: str
) -> None:
    with pytest.raises(UserError, match=rf"edited.jsonl, line 1: {message}"):
        read_header(read_session_log(_header_with(tmp_path, **changes)))


def test_a_header_from_before_the_embedded_scenario_reads_for_showing_only(
    tmp_path: Path,
) -> None:
    records = lines(FIXTURE)
    del records[0]["scenario_model"], records[0]["padded"]
    log = read_session_log(relog(tmp_path / "old.jsonl", records))
    shown = read_header(log, rebuild=False)
    assert shown.scenario_model is None and shown.padded, "older runs were all padded"
    with pytest.raises(UserError, match=r"lacks scenario_model; .* cannot be replayed"):
        read_header(log)
