"""``heracles bench ...``: benchmarks that print figures; the logic lives in ``benchmarks``."""

from __future__ import annotations

import json
from enum import StrEnum
from pathlib import Path
from typing import Annotated

import typer

bench_app = typer.Typer(
    help="Benchmarks that print figures (medians, ratios).", no_args_is_help=True
)

ModelOption = Annotated[
    Path | None,
    typer.Option(
        "--model", help="Local Hugging Face model directory or .gguf file (default: embedded)."
    ),
]
ThreadsOption = Annotated[int | None, typer.Option("--threads", min=1, help="Torch CPU threads.")]


class ModeName(StrEnum):
    """Scoring modes selectable from the command line."""

    option_likelihood = "option-likelihood"
    letter = "letter"


@bench_app.command("scoring")
def scoring(
    json_output: Annotated[
        bool, typer.Option("--json", help="Print one JSON object only.")
    ] = False,
    model: ModelOption = None,
    mode: Annotated[ModeName, typer.Option("--mode", help="Scoring mode.")] = (
        ModeName.option_likelihood
    ),
    decisions: Annotated[
        int | None,
        typer.Option("--decisions", min=1, help="Stop after this many decisions (default: all)."),
    ] = None,
    threads: ThreadsOption = None,
) -> None:
    """Naive versus KV-cached scoring of kitchen decisions with 17 options, in one run."""
    import torch

    from benchmarks import scoring as bench
    from core.llm.letter_mcqa import LetterMcqa
    from core.llm.option_likelihood import OptionLikelihood
    from core.llm.transformers_backend import TransformersBackend

    backend = TransformersBackend(model, threads=threads)
    backend.load()
    chosen = LetterMcqa() if mode is ModeName.letter else OptionLikelihood()
    result = bench.run(backend, chosen, decisions)
    if json_output:
        typer.echo(json.dumps(result.to_json()))
        return
    note = (
        f"Model load: {backend.load_seconds:.1f} s (weights from {backend.origin}), "
        f"device {backend.device}, torch threads {torch.get_num_threads()}."
    )
    typer.echo(bench.report(result, note))
