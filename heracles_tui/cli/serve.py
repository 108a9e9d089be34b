"""``heracles serve``: an OpenAI-compatible completions endpoint for a local model."""

from __future__ import annotations

from typing import Annotated

import typer

from core.llm.completions_server import Limits
from heracles_tui.cli.bench import LocalModelOption, ThreadsOption, local_backend
from heracles_tui.cli.run import DtypeOption


def serve(
    model: LocalModelOption = None,
    host: Annotated[str, typer.Option("--host", help="Address to listen on.")] = "127.0.0.1",
    port: Annotated[int, typer.Option("--port", help="Port (0: any free port).")] = 8000,
    model_id: Annotated[
        str,
        typer.Option("--model-id", help="Model id clients ask for (run's --server-model)."),
    ] = "default",
    threads: ThreadsOption = None,
    dtype: DtypeOption = "auto",
    timeout: Annotated[
        float,
        typer.Option("--timeout", min=0.1, help="Seconds a request may take, waiting included."),
    ] = Limits().seconds,
    queue: Annotated[
        int,
        typer.Option("--queue", min=1, help="Requests admitted at once; the next get 503."),
    ] = Limits().queue,
) -> None:
    """Serve /v1/completions with echo and logprobs for consoles on other machines.

    Clients must ask for the --model-id; requests beyond --queue are answered 503 with
    Retry-After, and a request is stopped after --timeout seconds (504)."""
    from core.llm.completions_server import CompletionsServer

    backend = local_backend(model, threads, dtype)
    backend.load()
    limits = Limits(seconds=timeout, queue=queue)
    with CompletionsServer(backend, model_id, host, port, limits) as server:
        typer.echo(
            f"Serving {backend.model} as {model_id!r} at {server.base_url} "
            f"(loaded in {backend.load_seconds:.1f} s; context {backend.context_length} tokens, "
            f"{queue} requests at once, {timeout:g} s each); Ctrl-C stops.",
            err=True,
        )
        server.serve_forever()
