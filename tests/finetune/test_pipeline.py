"""The finetune job's options reach the back end that trains."""

from __future__ import annotations

from pathlib import Path

import pytest

from core.finetune import pipeline
from core.finetune.recipe import Recipe
from core.finetune.settings import Settings
from core.llm import adapter


class _LoadedError(Exception):
    pass


def test_the_threads_asked_for_are_the_threads_the_base_model_loads_with(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    # The back end sets torch's threads when it loads; a --threads set before that was
    # silently replaced by the default (one thread on a two-core machine).
    made: list[int | None] = []

    class Recording:
        def __init__(self, model: object, *, threads: int | None = None, **_: object) -> None:
            made.append(threads)
            raise _LoadedError

    monkeypatch.setattr(pipeline, "TransformersBackend", Recording)
    job = pipeline.Job(
        out=tmp_path / "adapter",
        recipe=Recipe(walks=1, rooms=1),
        settings=Settings(),
        templates=adapter.shipped() / adapter.TEMPLATES,
        threads=2,
    )
    with pytest.raises(_LoadedError):
        pipeline.finetune(job, None, lambda _: None)
    assert made == [2]
