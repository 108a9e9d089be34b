"""The limits ``heracles serve`` holds requests and connections to (its --timeout, --queue,
--max-connections, --max-prompt-tokens and --max-new-tokens among them)."""

from __future__ import annotations

import math
from dataclasses import dataclass


@dataclass(frozen=True, slots=True)
class Limits:
    """How much one request and all of them together may ask of the server."""

    body_bytes: int = 4 * 1024 * 1024
    prompts: int = 64
    """Prompts in one request (HERACLEs' OpenAI back end sends one)."""
    prompt_tokens: int = 4096
    """Tokens in one prompt, generated ones included (memory grows with the square of it)."""
    new_tokens: int = 1024
    """Tokens one prompt's ``max_tokens`` may ask for (ProgPrompt writes a whole program, a few
    hundred); never more than :attr:`prompt_tokens`, which counts them too
    (:attr:`most_new_tokens`)."""
    seconds: float = 60.0
    """Time a request may take from its arrival, waiting for the model included."""
    queue: int = 8
    """Requests admitted at once (one runs, the others wait for the model)."""
    connections: int = 16
    """Connections open at once (and so the most worker threads); the next one gets 503."""
    backlog: int = 128
    """Connections the kernel holds before the server accepts them."""
    read_seconds: float = 10.0
    """Seconds a client has from connecting to the end of its request, body included."""
    header_bytes: int = 64 * 1024
    """Bytes of the request line and headers together."""

    def __post_init__(self) -> None:
        for name in ("body_bytes", "prompts", "prompt_tokens", "queue", "connections"):
            if getattr(self, name) < 1:
                raise ValueError(f"Limits.{name} must be at least 1, not {getattr(self, name)}.")
        for name in ("seconds", "read_seconds"):
            value = getattr(self, name)
            if not (math.isfinite(value) and value > 0):
                raise ValueError(f"Limits.{name} must be a positive number of seconds.")
        if self.new_tokens < 0:
            raise ValueError(f"Limits.new_tokens must be at least 0, not {self.new_tokens}.")

    @property
    def most_new_tokens(self) -> int:
        """The largest ``max_tokens`` a request may ask for: :attr:`new_tokens`, bounded by
        :attr:`prompt_tokens`."""
        return min(self.new_tokens, self.prompt_tokens)
