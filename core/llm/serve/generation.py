"""A request's work on the model: generate greedily after each prompt (with the key/value
cache, cut before its stop strings) and score it when asked, keeping the cost estimate
current and beginning no work that would end past the deadline."""

from __future__ import annotations

import time
from typing import Any

from core.llm.generation import stop_ending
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
) -> tuple[list[dict[str, Any]], dict[str, int]]:
    """The answer's choices for ``request`` (whose prompts have ``lengths`` tokens) and its
    ``usage``: the prompts' tokens and the tokens written. A generation or a pass that would
    end after ``deadline`` is not begun (a generation is one call to the model, which cannot
    be stopped half-way, so it is estimated whole).

    ``finish_reason`` is ``"stop"`` when a stop string or the model's end of text ended the
    text, ``"length"`` when ``max_tokens`` did; ``stop_reason`` (as vLLM answers) is the stop
    string that ended it, else null.
    """
    max_tokens, echo = request.max_tokens, request.echo
    choices = []
    written = 0
    for index, (prompt, length) in enumerate(zip(request.prompts, lengths, strict=True)):
        generated, finish, stop_reason = "", "length", None
        if max_tokens:
            began = _in_time(deadline, cost.generation_seconds(length, max_tokens), limits)
            generation = model.generate(prompt, max_tokens=max_tokens, stop=request.stop)
            new = generation.tokens_forwarded - length + 1
            cost.observe_generation(length, new, time.monotonic() - began)
            written += new
            generated = generation.text
            if generation.stopped:
                finish, stop_reason = "stop", stop_ending(generated, request.stop)
            elif new < max_tokens:
                finish = "stop"
        text = prompt + generated
        logprobs = None
        if request.logprobs:
            began = _in_time(deadline, cost.seconds(length + max_tokens), limits)
            tokens = model.token_logprobs(text)
            cost.observe(len(tokens), time.monotonic() - began)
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
                "logprobs": logprobs,
                "finish_reason": finish,
                "stop_reason": stop_reason,
            }
        )
    usage = {"prompt_tokens": sum(lengths), "completion_tokens": written}
    return choices, {**usage, "total_tokens": sum(usage.values())}


def _in_time(deadline: float, seconds: float, limits: Limits) -> float:
    """The time now, if work estimated at ``seconds`` begun now is to end by ``deadline``."""
    now = time.monotonic()
    if now + seconds > deadline:
        raise RequestError(
            f"The request would take longer than the server's limit of "
            f"{limits.seconds:g} s and was stopped; send fewer or shorter prompts, or ask "
            "for fewer tokens.",
            504,
            kind="server_error",
            code="timeout",
        )
    return now
