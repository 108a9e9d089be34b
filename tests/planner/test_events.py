"""Events survive the log: every event read back from its record equals the original."""

from __future__ import annotations

import json
import re
import typing
from enum import StrEnum

import pytest
from hypothesis import given
from hypothesis import strategies as st

from core.errors import UserError
from core.events import EVENT_TYPES, Event, HelpAnswered, event_from_record
from core.terminal_text import first_unsafe

# What the runner writes: no text holds anything that would act on a terminal.
texts = st.text(max_size=8).filter(lambda text: first_unsafe(text) is None)
atom_sets = st.frozensets(st.sampled_from(["pi1", "pi2", "pi3"]))


def _events() -> st.SearchStrategy[Event]:
    return st.one_of(
        [
            st.builds(
                kind,
                t=st.integers(0, 50),
                **{
                    name: strategy
                    for name, strategy in {
                        "k": st.integers(0, 7),
                        "next": texts,
                        "text": texts,
                        "unsafe": atom_sets,
                        "candidates": st.tuples(texts),
                        "dfa_state": texts,
                        "distance": st.integers(0, 5),
                        "prompt": texts,
                        "options": st.tuples(texts, texts),
                        "probabilities": st.tuples(st.floats(0, 1), st.floats(0, 1)),
                        "logprobs": st.tuples(st.floats(-9, 0), st.floats(-9, 0)),
                        "model": texts,
                        "mode": texts,
                        "seconds": st.floats(0, 9),
                        "members": st.lists(st.integers(0, 16), max_size=3).map(tuple),
                        "threshold": st.floats(0, 1),
                        "decision": st.integers(0, 16)
                        | (st.none() if kind is HelpAnswered else st.nothing()),
                        "who": texts,
                        "perception": texts,
                        "completed": atom_sets,
                        "reason": texts,
                        "source": texts,
                        "target": texts,
                        "letter": atom_sets,
                        "atom": texts,
                        "added": st.booleans(),
                        "success": st.booleans(),
                        "steps": st.integers(0, 50),
                        "help_requests": st.integers(0, 50),
                    }.items()
                    if name in kind.__dataclass_fields__ and name != "reason"
                },
                **_reason(kind),
            )
            for kind in EVENT_TYPES.values()
        ]
    )


def _reason(kind: type[Event]) -> dict[str, st.SearchStrategy[object]]:
    if "reason" not in kind.__dataclass_fields__:
        return {}
    hint = typing.get_type_hints(kind)["reason"]
    enum = isinstance(hint, type) and issubclass(hint, StrEnum)
    return {"reason": st.sampled_from(list(hint)) if enum else texts}


@given(_events())
def test_every_event_reads_back_from_its_json_record(event: Event) -> None:
    record = json.loads(json.dumps(event.to_record()))
    assert event_from_record(record) == event


def test_damaged_records_are_user_errors() -> None:
    with pytest.raises(UserError, match="Unknown event type 'nope'"):
        event_from_record({"type": "nope"})
    with pytest.raises(UserError, match="lacks 'success'"):
        event_from_record({"type": "mission_end", "t": 1})


_ANSWER = {"type": "help_answer", "t": 3, "k": 1, "decision": 1, "who": "operator", "seconds": 2}


@pytest.mark.parametrize(
    ("field", "value", "expected"),
    [
        ("decision", "1", "'decision' is '1', where a whole number or null is expected"),
        ("decision", True, "'decision' is True, where a whole number or null is expected"),
        ("decision", 1.5, "where a whole number or null is expected"),
        ("seconds", "2", "'seconds' is '2', where a number is expected"),
        ("who", 7, "where a string is expected"),
    ],
)
def test_a_field_of_the_wrong_json_type_is_named_with_what_fits(
    field: str, value: object, expected: str
) -> None:
    with pytest.raises(UserError, match=re.escape(expected)):
        event_from_record({**_ANSWER, field: value})


def test_lists_and_enums_are_checked_too() -> None:
    base = {"type": "prediction_set", "t": 0, "k": 0, "threshold": 0.5}
    with pytest.raises(UserError, match="'members' is '12', where a list is expected"):
        event_from_record({**base, "members": "12"})
    with pytest.raises(UserError, match="where a whole number is expected"):
        event_from_record({**base, "members": ["1"]})
    unc = {"type": "unc", "t": 0, "atom": "a", "added": True}
    with pytest.raises(UserError, match="where one of 'halt', 'blocked' is expected"):
        event_from_record({**unc, "reason": "later"})


def test_texts_with_terminal_escapes_are_refused() -> None:
    with pytest.raises(UserError, match=r"'who' is 'op\\x1b\[2J', where text without control"):
        event_from_record({**_ANSWER, "who": "op\x1b[2J"})
    prompt = {"type": "prompt", "t": 0, "k": 0, "prompt": "line one\n\tline two"}
    assert event_from_record(prompt) == event_from_record(dict(prompt))
