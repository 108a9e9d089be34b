"""The arguments and options that more than one command module takes, defined once.

A command module takes these from here and never from another command's module; options
only its own commands take stay with them (``--planner``, ``--alpha``, ``--m`` and
``--pad-to-horizon`` in :mod:`heracles_tui.cli.run`, whose choices need the planner
registry). Importing it must stay cheap, since the ``--help`` of every command that takes
these imports it: the shipped scenarios are named from their file names, and a model only by
its option (:func:`local_backend` imports the back end when called).
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Annotated

import typer

import scenarios
from core.errors import UserError

if TYPE_CHECKING:
    from core.llm.transformers_backend import TransformersBackend

SHIPPED_SCENARIOS = ", ".join(scenarios.names())
"""The names of the shipped scenarios, as help texts list them."""

ScenarioArgument = Annotated[
    str,
    typer.Argument(
        help=f"A scenario YAML file, or a shipped scenario's name ({SHIPPED_SCENARIOS})."
    ),
]
ModelOption = Annotated[
    str | None,
    typer.Option(
        "--model",
        help="embedded (the default: SmolLM2-135M-Instruct with the adapter trained for this "
        "job), embedded-base (pre-trained, as in the paper), an adapter directory, a local "
        "model directory or .gguf file, or an OpenAI-compatible server URL ending in /v1.",
    ),
]
LocalModelOption = Annotated[
    str | None,
    typer.Option(
        "--model",
        help="A local model (default: embedded, adapted; embedded-base: pre-trained; an "
        "adapter directory, a model directory or .gguf file).",
    ),
]
ServerModelOption = Annotated[
    str, typer.Option("--server-model", help="Model id to ask an OpenAI-compatible server for.")
]
DtypeOption = Annotated[
    str,
    typer.Option(
        "--dtype",
        help="What a local model computes in: auto (the default: bfloat16 where the CPU runs "
        "it natively, else float32), float32 (the reference) or bfloat16 (about twice as "
        "fast on CPUs with AMX or AVX-512 bf16). Calibrations ship in both.",
    ),
]
ThreadsOption = Annotated[int | None, typer.Option("--threads", min=1, help="Torch CPU threads.")]


def local_backend(model: str | None, threads: int | None, dtype: str) -> TransformersBackend:
    """The local model ``model`` names (see :data:`LocalModelOption`); a server URL is
    refused."""
    from core.llm.choice import backend_for
    from core.llm.transformers_backend import TransformersBackend

    backend = backend_for(model, threads=threads, dtype=dtype)
    if not isinstance(backend, TransformersBackend):
        raise UserError(
            f"{model} is a server; this command runs a local model. Pass --model with a local "
            "model (embedded, embedded-base, an adapter, a model directory or .gguf file)."
        )
    return backend
