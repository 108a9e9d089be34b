"""Which scoring back end a ``--model`` value means.

- nothing: the embedded SmolLM2-135M-Instruct, run with transformers;
- ``http://...`` or ``https://...``: an OpenAI-compatible completions server at that base
  URL (ending in ``/v1``), asked for ``server_model``;
- anything else: a local Hugging Face model directory or ``.gguf`` file.
"""

from __future__ import annotations

from pathlib import Path

from core.llm.openai_backend import OpenAICompletionsBackend
from core.llm.scorer import ScoringBackend
from core.llm.transformers_backend import TransformersBackend


def backend_for(
    model: str | None, *, server_model: str = "default", threads: int | None = None
) -> ScoringBackend:
    """The back end for ``model``; nothing is loaded yet."""
    if model is None:
        return TransformersBackend(None, threads=threads)
    if model.startswith(("http://", "https://")):
        return OpenAICompletionsBackend(model, server_model)
    return TransformersBackend(Path(model).expanduser(), threads=threads)
