"""A completions request, checked before any forward pass: its fields, then its prompts
against the model's context, the token cap and the time limit."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from core.llm.serve.cost import ForwardCost
from core.llm.serve.errors import RequestError
from core.llm.serve.limits import Limits
from core.llm.serve.model import CompletionModel

MAX_NEW_TOKENS = 16


@dataclass(frozen=True, slots=True)
class CompletionRequest:
    """What a request asks for."""

    prompts: tuple[str, ...]
    max_tokens: int
    echo: bool
    logprobs: bool
    """Whether it wants log-probabilities."""


def checked_request(body: dict[str, Any], model_id: str, limits: Limits) -> CompletionRequest:
    """The request in ``body`` for the model ``model_id``, once its fields are right."""
    model = body.get("model")
    if not isinstance(model, str):
        raise RequestError("'model' must be the served model's id.", param="model")
    if model != model_id:
        raise RequestError(
            f"The model {model[:100]!r} does not exist; this server serves {model_id!r}.",
            404,
            code="model_not_found",
            param="model",
        )
    prompts = body.get("prompt")
    if isinstance(prompts, str):
        prompts = [prompts]
    if not isinstance(prompts, list) or not all(isinstance(p, str) and p for p in prompts):
        raise RequestError("'prompt' must be a non-empty string or a list of them", param="prompt")
    if not prompts or len(prompts) > limits.prompts:
        raise RequestError(
            f"'prompt' must hold 1 to {limits.prompts} prompts, not {len(prompts)}.",
            param="prompt",
        )
    for prompt in prompts:
        try:
            prompt.encode("utf-8")
        except UnicodeEncodeError:
            raise RequestError(
                "'prompt' holds a lone surrogate (\\ud800-\\udfff), which is no text.",
                param="prompt",
            ) from None
    max_tokens = body.get("max_tokens", MAX_NEW_TOKENS)
    if (
        isinstance(max_tokens, bool)
        or not isinstance(max_tokens, int)
        or not 0 <= max_tokens <= MAX_NEW_TOKENS
    ):
        raise RequestError(
            f"'max_tokens' must be an integer from 0 to {MAX_NEW_TOKENS}", param="max_tokens"
        )
    echo = body.get("echo", False)
    if not isinstance(echo, bool):
        raise RequestError("'echo' must be true or false.", param="echo")
    return CompletionRequest(tuple(prompts), max_tokens, echo, body.get("logprobs") is not None)


def prompt_lengths(
    request: CompletionRequest, model: CompletionModel, cost: ForwardCost, limits: Limits
) -> tuple[int, ...]:
    """Each prompt's tokens, once each fits the context, the token cap and, with the passes
    of the whole request, the time limit."""
    context, cap, max_tokens = model.context_length, limits.prompt_tokens, request.max_tokens
    lengths = []
    for index, prompt in enumerate(request.prompts):
        length = len(model.encode(prompt))
        asked = f"Prompt {index} has {length} tokens; with max_tokens = {max_tokens} that"
        if length + max_tokens > context:
            raise RequestError(
                f"{asked} exceeds the model's context of {context} tokens.",
                code="context_length_exceeded",
                param="prompt",
            )
        if length + max_tokens > cap:
            raise RequestError(
                f"{asked} is over this server's limit of {cap} tokens a prompt "
                "(--max-prompt-tokens).",
                413,
                code="prompt_too_long",
                param="prompt",
            )
        lengths.append(length)
    estimate = sum(cost.seconds(length + k) for length in lengths for k in range(max_tokens + 1))
    if estimate > limits.seconds:
        fits = cost.most_tokens(limits.seconds / (max_tokens + 1))
        raise RequestError(
            f"The request's {len(lengths) * (max_tokens + 1)} forward passes over "
            f"{sum(lengths)} prompt tokens would take about {estimate:.0f} s here, over the "
            f"server's time limit of {limits.seconds:g} s (--timeout), so it was not "
            f"begun; with max_tokens = {max_tokens}, about {fits} tokens fit in one "
            "request. Send fewer or shorter prompts.",
            413,
            code="over_time_limit",
            param="prompt",
        )
    return tuple(lengths)
