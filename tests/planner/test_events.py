"""Events survive the log: every event read back from its record equals the original."""

from __future__ import annotations

import json
import typing
from enum import StrEnum

import pytest
from hypothesis import given
from hypothesis import strategies as st

from core.errors import UserError
from core.events import EVENT_TYPES, Event, event_from_record

texts = st.text(max_size=8)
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
                        "decision": st.none() | st.integers(0, 16),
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
