"""Which scoring back end a ``--model`` value means.

- nothing, or ``embedded``: the embedded SmolLM2-135M-Instruct with the adapter trained for
  this job (:mod:`core.llm.adapter`, shipped in ``core/llm/adapted``), run with transformers;
- ``embedded-base``: the same model as pre-trained, without the adapter (the paper's setting);
- ``http://...`` or ``https://...``: an OpenAI-compatible completions server at that base
  URL (ending in ``/v1``), asked for ``server_model``;
- a directory holding ``adapter.json``: the embedded model with that adapter (what
  ``heracles finetune --out`` wrote);
- anything else: a local Hugging Face model directory or ``.gguf`` file.
"""

from __future__ import annotations

from pathlib import Path

from core.llm import adapter
from core.llm.backend import ScoringBackend
from core.llm.openai_backend import OpenAICompletionsBackend
from core.llm.transformers_backend import TransformersBackend

EMBEDDED = "embedded"
EMBEDDED_BASE = "embedded-base"


def backend_for(
    model: str | None, *, server_model: str = "default", threads: int | None = None
) -> ScoringBackend:
    """The back end for ``model``; nothing is loaded yet."""
    if model is None or model == EMBEDDED:
        return TransformersBackend(None, threads=threads, adapter=adapter.shipped())
    if model == EMBEDDED_BASE:
        return TransformersBackend(None, threads=threads)
    if model.startswith(("http://", "https://")):
        return OpenAICompletionsBackend(model, server_model)
    path = Path(model).expanduser()
    if (path / adapter.CONFIG).is_file():
        return TransformersBackend(None, threads=threads, adapter=path)
    return TransformersBackend(path, threads=threads)
