"""A completions request, checked before any forward pass: its fields, then its prompts
against the model's context, the token caps and the time limit."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from core.llm.serve.cost import ForwardCost
from core.llm.serve.errors import RequestError
from core.llm.serve.limits import Limits
from core.llm.serve.model import CompletionModel

DEFAULT_MAX_TOKENS = 16
"""New tokens when a request does not say, as in OpenAI's API."""
MAX_STOP_STRINGS = 4
"""Stop strings a request may give, as in OpenAI's API."""


@dataclass(frozen=True, slots=True)
class CompletionRequest:
    """What a request asks for."""

    prompts: tuple[str, ...]
    max_tokens: int
    stop: tuple[str, ...]
    """Generation ends before the first of these (each non-empty)."""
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
        _check_text(prompt, "prompt")
    most = limits.most_new_tokens
    max_tokens = body.get("max_tokens", DEFAULT_MAX_TOKENS)
    if isinstance(max_tokens, bool) or not isinstance(max_tokens, int) or max_tokens < 0:
        raise RequestError(f"'max_tokens' must be an integer from 0 to {most}.", param="max_tokens")
    if max_tokens > most:
        raise RequestError(
            f"'max_tokens' is {max_tokens}; this server writes at most {most} new tokens a "
            "prompt (--max-new-tokens). Ask for fewer.",
            param="max_tokens",
        )
    echo = body.get("echo", False)
    if not isinstance(echo, bool):
        raise RequestError("'echo' must be true or false.", param="echo")
    return CompletionRequest(
        tuple(prompts),
        max_tokens,
        _stop_strings(body.get("stop")),
        echo,
        body.get("logprobs") is not None,
    )


def _stop_strings(given: Any) -> tuple[str, ...]:
    """The request's ``stop``: absent or null, one string, or a list of up to four."""
    if given is None:
        return ()
    stop = [given] if isinstance(given, str) else given
    if not isinstance(stop, list) or not all(isinstance(s, str) for s in stop):
        raise RequestError("'stop' must be a string or a list of up to 4 strings.", param="stop")
    if len(stop) > MAX_STOP_STRINGS:
        raise RequestError(
            f"'stop' holds {len(stop)} strings; at most {MAX_STOP_STRINGS} are taken.",
            param="stop",
        )
    if not all(stop):
        raise RequestError("'stop' holds an empty string; each needs some text.", param="stop")
    for text in stop:
        _check_text(text, "stop")
    return tuple(stop)


def _check_text(text: str, param: str) -> None:
    """Refuse a text that cannot be encoded (a lone surrogate, which JSON can carry)."""
    try:
        text.encode("utf-8")
    except UnicodeEncodeError:
        raise RequestError(
            f"'{param}' holds a lone surrogate (\\ud800-\\udfff), which is no text.",
            param=param,
        ) from None


def prompt_seconds(request: CompletionRequest, length: int, cost: ForwardCost) -> float:
    """The estimated seconds of the work on one prompt of ``length`` tokens: the generation
    of ``max_tokens`` (the prompt's pass and the cached steps), then, when log-probabilities
    are asked for, one pass over the prompt and what was written."""
    seconds = cost.generation_seconds(length, request.max_tokens) if request.max_tokens else 0.0
    if request.logprobs:
        seconds += cost.seconds(length + request.max_tokens)
    return seconds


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
    estimate = sum(prompt_seconds(request, length, cost) for length in lengths)
    if estimate > limits.seconds:
        fits = _most_prompt_tokens(request, cost, limits)
        prompts = f"{len(lengths)} prompt{'s' if len(lengths) > 1 else ''}"
        advice = (
            f"about {fits} prompt tokens fit in one request. Send fewer or shorter prompts, "
            "or ask for fewer tokens."
            if fits
            else "no prompt fits. Ask for fewer tokens."
        )
        raise RequestError(
            f"The request's {prompts} of {sum(lengths)} tokens, with max_tokens = "
            f"{max_tokens}, would take about {estimate:.0f} s here, over the server's time "
            f"limit of {limits.seconds:g} s (--timeout), so it was not begun; with "
            f"max_tokens = {max_tokens}, {advice}",
            413,
            code="over_time_limit",
            param="prompt",
        )
    return tuple(lengths)


def _most_prompt_tokens(request: CompletionRequest, cost: ForwardCost, limits: Limits) -> int:
    """The longest single prompt whose work is estimated to fit the time limit (0: none)."""
    low, high = 0, limits.prompt_tokens
    while low < high:
        middle = (low + high + 1) // 2
        if prompt_seconds(request, middle, cost) <= limits.seconds:
            low = middle
        else:
            high = middle - 1
    return low
