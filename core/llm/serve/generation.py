"""A request's forward passes: generate and score each prompt, keeping the cost estimate
current and beginning no pass that would end past the deadline."""

from __future__ import annotations

import time
from typing import Any

from core.llm.serve.cost import ForwardCost
from core.llm.serve.errors import RequestError
from core.llm.serve.limits import Limits
from core.llm.serve.model import CompletionModel
from core.llm.serve.request import CompletionRequest


def completion_choices(
    request: CompletionRequest,
    lengths: tuple[int, ...],
    *,
    model: CompletionModel,
    cost: ForwardCost,
    limits: Limits,
    deadline: float,
) -> tuple[list[dict[str, Any]], int]:
    """The answer's choices for ``request`` (whose prompts have ``lengths`` tokens) and the
    tokens scored; a pass that would end after ``deadline`` is not begun."""
    max_tokens, echo = request.max_tokens, request.echo
    choices = []
    processed = 0
    for index, (prompt, length) in enumerate(zip(request.prompts, lengths, strict=True)):
        generated = ""
        for k in range(max_tokens):
            began = _in_time(deadline, length + k, cost, limits)
            generated += model.next_token(prompt + generated)
            cost.observe(length + k, time.monotonic() - began)
        began = _in_time(deadline, length + max_tokens, cost, limits)
        text = prompt + generated
        tokens = model.token_logprobs(text)
        cost.observe(len(tokens), time.monotonic() - began)
        processed += len(tokens)
        shown = tokens if echo else [t for t in tokens if t.offset >= len(prompt)]
        logprobs = {
            "tokens": [t.text for t in shown],
            "token_logprobs": [t.logprob for t in shown],
            "text_offset": [t.offset for t in shown],
            "top_logprobs": None,
        }
        choices.append(
            {
                "index": index,
                "text": text if echo else generated,
                "logprobs": logprobs if request.logprobs else None,
                "finish_reason": "length",
            }
        )
    return choices, processed


def _in_time(deadline: float, tokens: int, cost: ForwardCost, limits: Limits) -> float:
    """The time now, if a pass over ``tokens`` tokens begun now is estimated to end by
    ``deadline``."""
    now = time.monotonic()
    if now + cost.seconds(tokens) > deadline:
        raise RequestError(
            f"The request would take longer than the server's limit of "
            f"{limits.seconds:g} s and was stopped; send fewer or shorter prompts.",
            504,
            kind="server_error",
            code="timeout",
        )
    return now
