"""``heracles serve``: an OpenAI-compatible completions endpoint for a local model."""

from __future__ import annotations

from typing import Annotated

import typer

from core.llm.serve.api_key import API_KEY_VARIABLE
from core.llm.serve.limits import Limits
from heracles_tui.cli.address import check_address
from heracles_tui.cli.options import DtypeOption, LocalModelOption, ThreadsOption, local_backend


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
    max_connections: Annotated[
        int | None,
        typer.Option(
            "--max-connections",
            min=1,
            help="Connections open at once (and worker threads); the next get 503. "
            f"(default: {Limits().connections}, or --queue if larger)",
            show_default=False,
        ),
    ] = None,
    max_prompt_tokens: Annotated[
        int,
        typer.Option("--max-prompt-tokens", min=1, help="Tokens a prompt may have (413 past it)."),
    ] = Limits().prompt_tokens,
    max_new_tokens: Annotated[
        int,
        typer.Option(
            "--max-new-tokens",
            min=0,
            help="New tokens a prompt's max_tokens may ask for (400 past it; at most "
            "--max-prompt-tokens, which counts them too).",
        ),
    ] = Limits().new_tokens,
    api_key: Annotated[
        str | None,
        typer.Option(
            "--api-key",
            envvar=API_KEY_VARIABLE,
            help="Key clients must send as 'Authorization: Bearer KEY' (clients: "
            f"{API_KEY_VARIABLE}).",
            show_default=False,
        ),
    ] = None,
) -> None:
    """Serve /v1/completions with echo and logprobs for consoles on other machines, and
    greedy generation with stop strings for the generative baselines.

    Clients must ask for the --model-id; requests beyond --queue and connections beyond
    --max-connections are answered 503 with Retry-After; a request that would take longer
    than --timeout seconds is refused up front (413) or stopped (504). With --api-key (or
    HERACLES_API_KEY) every request must carry the key; clients send HERACLES_API_KEY."""
    from core.llm.serve.server import CompletionsServer

    check_address(host, port)
    backend = local_backend(model, threads, dtype)
    backend.load()
    connections = max_connections or max(Limits().connections, queue)
    limits = Limits(
        seconds=timeout,
        queue=queue,
        connections=connections,
        prompt_tokens=max_prompt_tokens,
        new_tokens=max_new_tokens,
    )
    with CompletionsServer(backend, model_id, host, port, limits, api_key=api_key) as server:
        if server.exposed:
            listening, port = server.server_address[:2]
            typer.echo(
                f"Warning: listening on {listening}, beyond this machine, without an API key: "
                f"anyone who can reach port {port} can use the model. Pass --api-key (or set "
                f"{API_KEY_VARIABLE}) and give clients the same key, or use --host 127.0.0.1.",
                err=True,
            )
        typer.echo(
            f"Serving {backend.model} as {model_id!r} at {server.base_url} "
            f"(loaded in {backend.load_seconds:.1f} s; context {backend.context_length} tokens, "
            f"{queue} requests at once, {timeout:g} s each, prompts up to "
            f"{min(max_prompt_tokens, backend.context_length, server.cost.most_tokens(timeout))}"
            f" tokens, up to {limits.most_new_tokens} new"
            f"{', API key required' if api_key else ''}); Ctrl-C stops.",
            err=True,
        )
        server.serve_forever()
