"""Which scoring back end a ``--model`` value means.

- nothing, or ``embedded``: the embedded SmolLM2-135M-Instruct with the adapter trained for
  this job (:mod:`core.llm.adapter`, shipped in ``core/llm/adapted``), run with transformers;
- ``embedded-base``: the same model as pre-trained, without the adapter (the paper's setting);
- ``http://...`` or ``https://...``: an OpenAI-compatible completions server at that base
  URL (ending in ``/v1``), asked for ``server_model``, with the API key in the environment
  variable ``HERACLES_API_KEY`` if it is set;
- a directory holding ``adapter.json``: the embedded model with that adapter (what
  ``heracles finetune --out`` wrote);
- anything else: a local Hugging Face model directory or ``.gguf`` file.
"""

from __future__ import annotations

import os
from functools import partial
from pathlib import Path

from core.errors import Setting, UserError
from core.llm import adapter
from core.llm.backend import ScoringBackend
from core.llm.dtype import AUTO
from core.llm.openai_backend import OpenAICompletionsBackend
from core.llm.serve.api_key import API_KEY_VARIABLE
from core.llm.transformers_backend import TransformersBackend

EMBEDDED = "embedded"
EMBEDDED_BASE = "embedded-base"


def is_server(model: str) -> bool:
    """Whether ``model`` names an OpenAI-compatible server rather than a local model."""
    return model.startswith(("http://", "https://"))


def backend_for(
    model: str | None,
    *,
    server_model: str = "default",
    threads: int | None = None,
    dtype: str = AUTO,
) -> ScoringBackend:
    """The back end for ``model``, computing in ``dtype`` (:mod:`core.llm.dtype`; a server
    computes in its own); nothing is loaded yet."""
    if model is not None and is_server(model):
        if dtype != AUTO:
            raise UserError(
                f"The dtype {dtype} applies to local models; a server ({model}) computes in "
                "the dtype it was started with. Leave the dtype out.",
                [Setting.DTYPE],
            )
        return OpenAICompletionsBackend(
            model, server_model, api_key=os.environ.get(API_KEY_VARIABLE) or None
        )
    local = partial(TransformersBackend, threads=threads, dtype=dtype)
    if model is None or model == EMBEDDED:
        return local(None, adapter=adapter.shipped())
    if model == EMBEDDED_BASE:
        return local(None)
    path = Path(model).expanduser()
    if (path / adapter.CONFIG).is_file():
        return local(None, adapter=path)
    return local(path)
