"""``heracles serve``: an OpenAI-compatible completions endpoint for a local model."""

from __future__ import annotations

from typing import Annotated

import typer

from heracles_tui.cli.bench import ModelOption, ThreadsOption


def serve(
    model: ModelOption = None,
    host: Annotated[str, typer.Option("--host", help="Address to listen on.")] = "127.0.0.1",
    port: Annotated[int, typer.Option("--port", help="Port (0: any free port).")] = 8000,
    model_id: Annotated[str, typer.Option("--model-id", help="Model id clients ask for.")] = (
        "heracles"
    ),
    threads: ThreadsOption = None,
) -> None:
    """Serve /v1/completions with echo and logprobs for consoles on other machines."""
    from core.llm.completions_server import CompletionsServer
    from core.llm.transformers_backend import TransformersBackend

    backend = TransformersBackend(model, threads=threads)
    backend.load()
    with CompletionsServer(backend, model_id, host, port) as server:
        typer.echo(
            f"Serving {backend.model} as {model_id!r} at {server.base_url} "
            f"(loaded in {backend.load_seconds:.1f} s); Ctrl-C stops.",
            err=True,
        )
        server.serve_forever()
