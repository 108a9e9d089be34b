"""The dtype a local model computes in: its choice, its identity, and what it does to scores."""

from __future__ import annotations

import dataclasses
from pathlib import Path

import pytest

from core.errors import UserError
from core.llm import dtype as dtypes
from core.llm.choice import EMBEDDED, EMBEDDED_BASE, backend_for
from core.llm.option_likelihood import OptionLikelihood
from core.llm.packed_linear import PackedLinear
from core.llm.transformers_backend import TransformersBackend
from core.replay.recording import Recording, model_backend


def test_auto_is_bfloat16_exactly_where_it_runs_natively() -> None:
    assert dtypes.resolved("auto") == ("bfloat16" if dtypes.native_bf16() else "float32")
    assert [dtypes.resolved(d) for d in dtypes.DTYPES] == list(dtypes.DTYPES)


def test_an_unknown_dtype_is_a_user_error_naming_the_choices() -> None:
    with pytest.raises(UserError, match=r"'float16' is not a dtype .* float32, bfloat16 or auto"):
        backend_for(None, dtype="float16")


def test_the_dtype_is_part_of_the_model_identity() -> None:
    names = {
        backend_for(m, dtype=d).model for m in (EMBEDDED, EMBEDDED_BASE) for d in dtypes.DTYPES
    }
    assert len(names) == 4, "no two (model, dtype) pairs share a name"
    plain = backend_for(EMBEDDED_BASE, dtype="float32").model
    assert plain == TransformersBackend(None).model, "float32 is plain"
    default = backend_for(EMBEDDED)
    assert isinstance(default, TransformersBackend)
    assert default.dtype == dtypes.resolved("auto"), "the default is auto"
    assert backend_for(EMBEDDED, dtype="bfloat16").model.endswith(" (bfloat16)")


def test_a_server_computes_in_its_own_dtype() -> None:
    with pytest.raises(UserError, match="applies to local models"):
        backend_for("http://localhost:8000/v1", dtype="bfloat16")


@pytest.mark.parametrize("dtype", dtypes.DTYPES)
def test_a_replay_rescores_in_the_dtype_the_log_was_scored_in(
    example_1_log: Path, dtype: str
) -> None:
    from core.replay.recording import recording_of
    from core.session_log import read_session_log

    recorded = recording_of(read_session_log(example_1_log))
    scored = backend_for(EMBEDDED, dtype=dtype).model
    recording: Recording = dataclasses.replace(recorded, model=scored)
    chosen = model_backend(recording, None, "default")
    assert isinstance(chosen, TransformersBackend)
    assert chosen.dtype == dtype and chosen.model == scored


@pytest.mark.slow
def test_bfloat16_scores_lie_close_to_float32(embedded_backend: TransformersBackend) -> None:
    half = TransformersBackend(threads=1, dtype="bfloat16")
    half.load()
    prompt, options = "Task: bring the apple to the table.\nStep 1:", [" go to the apple", " wait"]
    full = embedded_backend.score(prompt, options, OptionLikelihood()).probabilities
    close = half.score(prompt, options, OptionLikelihood()).probabilities
    assert max(abs(a - b) for a, b in zip(full, close, strict=True)) < 0.02
    assert half.model != embedded_backend.model


@pytest.mark.slow
@pytest.mark.skipif(not dtypes.native_bf16(), reason="bfloat16 packing pays only on native bf16")
def test_packed_bfloat16_weights_give_the_same_scores_bit_for_bit() -> None:
    """Laying the weights out once for oneDNN changes when the layout is made, not the
    numbers: a whole scoring session, prompt, appended steps and the option trie, agrees
    exactly with the unpacked bfloat16 model's (so the dtype's identity stays the same)."""
    prompt = "Task: bring the apple to the table.\nNow: the robot holds nothing.\nStep 1:"
    options = [" go to the apple", " go to the table", " pick up the apple", " remain idle"]
    scores = []
    for pack in (True, False):
        backend = TransformersBackend(threads=1, dtype="bfloat16", pack_weights=pack)
        backend.load()
        model, _ = backend.loaded()
        assert any(isinstance(m, PackedLinear) for m in model.modules()) == pack
        session = backend.open_session(prompt)
        first = session.score(options, OptionLikelihood()).probabilities
        session.extend(" go to the apple\nThe robot is at the apple.\nStep 2:")
        scores.append((first, session.score(options, OptionLikelihood()).probabilities))
    assert scores[0] == scores[1]


@pytest.mark.slow
@pytest.mark.parametrize("dtype", dtypes.DTYPES)
def test_a_session_scores_the_same_whatever_the_process_scored_before(dtype: str) -> None:
    """Scores move with the pieces a prompt was encoded in (bfloat16's by up to 0.03), so an
    opening prompt is encoded in blocks that depend on it alone, and a decision, a
    calibration and a replay of it agree exactly in any order."""
    backend = TransformersBackend(threads=1, dtype=dtype)
    backend.load()
    room = "The robot is in a kitchen with an apple, a table and a fridge.\n\n"
    first = room + "Task: bring the apple to the table.\nStep 1:"
    other = room + "Task: put the apple in the fridge.\nStep 1:"
    options = [" go to the apple", " go to the table", " go to the fridge", " remain idle"]
    fresh = backend.open_session(first)
    before = fresh.score(options, OptionLikelihood()).probabilities
    backend.open_session(other).score(options, OptionLikelihood())
    again = backend.open_session(first)
    assert again.score(options, OptionLikelihood()).probabilities == before
    assert again.tokens_forwarded < fresh.tokens_forwarded, "the room's paragraph is shared"
