"""Back end 2: an OpenAI-compatible completions server that echoes prompt log-probabilities.

Engines that do: ``heracles serve`` and vLLM. llama.cpp's ``llama-server`` and Ollama refuse
or ignore ``echo``, and llama-cpp-python's server (with ``logits_all``) echoes log-probabilities
shifted by one token, which are wrong (docs/reliability.md, "Past one machine", has the
evidence).

Each continuation is scored by one request for ``prompt + continuation`` with ``echo: true``,
``logprobs`` and ``max_tokens: 0``; servers that refuse zero new tokens, or take 0 for "no
limit" (llama-cpp-python), are asked for one, which is then ignored. The continuation's
tokens are found by the ``text_offset`` of each echoed token: a token belongs to the
continuation when it ends after the prompt and starts before the end of the request text,
which is the boundary rule of :mod:`core.llm.backend`.
Generation (:meth:`~core.llm.backend.ScoringBackend.generate`) is one request without
``echo``, at temperature 0, with the token limit and the stop strings (the first four, as
many as OpenAI's API takes; the text is cut before any of them here). A server honours them
and answers the text without the stop string; ``finish_reason`` ``"stop"`` says one ended it,
and ``stop_reason`` (``heracles serve``, vLLM) which one, or null for the model's end of
text; without ``stop_reason`` a ``"stop"`` is taken for a stop string.
This is how large models on a GPU server or a vLLM cluster are used; any prefix caching is
the server's business, so cached and naive sessions are the same here. The requests of one
decision are sent at once, at most ``concurrency`` in flight, so a server that batches
(vLLM) scores them together; results keep the order of the options.

With an API key (``HERACLES_API_KEY`` for :func:`core.llm.choice.backend_for`) every request
carries ``Authorization: Bearer <key>``, as OpenAI-compatible servers take it.

Requests have a timeout and are retried a bounded number of times with exponential back-off
on connection failures (refused, reset or dropped), timeouts, 429 and 5xx answers; then a
:class:`UserError` says what went wrong and what to do.
"""

from __future__ import annotations

import json
import threading
import time
import urllib.error
import urllib.request
from collections.abc import Sequence
from concurrent.futures import ThreadPoolExecutor
from functools import partial
from typing import Any

from core.errors import Setting, UserError
from core.llm.backend import ScoringBackend, ScoringSession
from core.llm.generation import stop_ending
from core.llm.serve.api_key import API_KEY_VARIABLE
from core.llm.serve.request import MAX_STOP_STRINGS

_RETRYABLE_STATUS = frozenset({429, 500, 502, 503, 504})
_REFUSED_STATUS = frozenset({400, 422})
DEFAULT_CONCURRENCY = 8
"""Requests in flight at once by default: enough to fill a batching server with one
decision's options, few enough not to swamp a small one."""


class OpenAICompletionsBackend(ScoringBackend):
    """Scores through ``POST {base_url}/completions`` of an OpenAI-compatible server."""

    def __init__(
        self,
        base_url: str,
        model: str,
        *,
        api_key: str | None = None,
        timeout: float = 60.0,
        retries: int = 2,
        backoff: float = 0.5,
        concurrency: int = DEFAULT_CONCURRENCY,
    ) -> None:
        """Remember the server; nothing is sent until :meth:`load`.

        ``base_url`` ends with the API version, e.g. ``http://127.0.0.1:8000/v1``; ``model`` is
        the server's model id. ``timeout`` is per request in seconds; ``retries`` is how many
        times a failed request is repeated, waiting ``backoff`` seconds, then twice as long.
        ``concurrency`` is how many requests may be in flight at once (1 sends them in turn).
        """
        if concurrency < 1:
            raise UserError(
                f"The server concurrency must be at least 1 (got {concurrency}); "
                "use 1 to send requests one after another."
            )
        self._url = base_url.rstrip("/") + "/completions"
        self._base_url = base_url
        self._model_id = model
        self._api_key = api_key
        self._timeout = timeout
        self._retries = retries
        self._backoff = backoff
        self.concurrency = concurrency
        self._counter = threading.Lock()
        self._loading = threading.Lock()
        self._max_tokens: int | None = None
        self._load_seconds: float | None = None
        self.requests_sent = 0

    @property
    def model(self) -> str:
        """``"<model id> @ <base url>"``."""
        return f"{self._model_id} @ {self._base_url}"

    @property
    def load_seconds(self) -> float | None:
        """Seconds the probe request took, or ``None`` before :meth:`load`."""
        return self._load_seconds

    def load(self) -> None:
        """Probe the server once: it must answer, echo the prompt and give log-probabilities.

        The probe also finds out whether the server takes ``max_tokens: 0`` as "none".
        Threads that call this at once wait for the one probe.
        """
        with self._loading:
            if self._load_seconds is not None:
                return
            start = time.perf_counter()
            self._max_tokens = 0
            try:
                self._echo("Robots can", " open doors", probing=True)
            except _ZeroTokensRefusedError:
                self._max_tokens = 1
                self.echo_logprobs("Robots can", " open doors")
            except BaseException:
                self._max_tokens = None
                raise
            self._load_seconds = time.perf_counter() - start

    def open_session(self, prompt: str, *, cached: bool = True) -> ScoringSession:
        """A session that sends one request per continuation."""
        if self._max_tokens is None:
            raise RuntimeError("OpenAICompletionsBackend.load() must be called before scoring.")
        if not prompt:
            raise UserError("The prompt is empty; scoring needs some context before the options.")
        return _RemoteSession(self, prompt)

    def echo_logprobs(self, context: str, continuation: str) -> tuple[tuple[float, ...], int]:
        """Log-probabilities of the tokens of ``continuation`` after ``context``.

        Also returns the number of prompt tokens the server processed (its ``usage`` figure,
        or the number of echoed tokens when it reports none).
        """
        return self._echo(context, continuation, probing=False)

    def _echo(
        self, context: str, continuation: str, *, probing: bool
    ) -> tuple[tuple[float, ...], int]:
        """:meth:`echo_logprobs`; when ``probing``, a refusal of ``max_tokens: 0`` (or tokens
        generated all the same) is :class:`_ZeroTokensRefusedError`, for :meth:`load`."""
        text = context + continuation
        answer = self._post(
            {
                "model": self._model_id,
                "prompt": text,
                "max_tokens": self._max_tokens or 0,
                "echo": True,
                "logprobs": 1,
                "temperature": 0.0,
            },
            probing=probing,
        )
        selected = _continuation_logprobs(answer, len(context), len(text), self._base_url)
        usage = answer.get("usage") if isinstance(answer, dict) else None
        generated = usage.get("completion_tokens") if isinstance(usage, dict) else None
        if probing and self._max_tokens == 0 and isinstance(generated, int) and generated > 0:
            raise _ZeroTokensRefusedError(f"max_tokens 0 generated {generated} tokens")
        processed = usage.get("prompt_tokens") if isinstance(usage, dict) else None
        count = (
            processed
            if isinstance(processed, int)
            else len(answer["choices"][0]["logprobs"]["tokens"])
        )
        return selected, count

    def _greedy(self, prompt: str, max_tokens: int, stop: tuple[str, ...]) -> tuple[str, int]:
        """One request at temperature 0 with ``stop``; the text as the model wrote it, with
        the stop string that ended it put back (:func:`_written`), and the positions computed
        by the server's ``usage``: the prompt's tokens and every written token but the last
        (0 when it reports none)."""
        if self._max_tokens is None:
            raise RuntimeError("OpenAICompletionsBackend.load() must be called before generating.")
        body: dict[str, Any] = {
            "model": self._model_id,
            "prompt": prompt,
            "max_tokens": max_tokens,
            "temperature": 0.0,
        }
        if stop:
            body["stop"] = list(stop[:MAX_STOP_STRINGS])
        answer = self._post(body, probing=False)
        try:
            choice = answer["choices"][0]
            text = choice["text"]
        except (KeyError, IndexError, TypeError):
            choice, text = None, None
        if not isinstance(choice, dict) or not isinstance(text, str):
            raise UserError(
                f"The completions server at {self._base_url} returned no text for a "
                "generation request; it must answer `choices[0].text` as OpenAI's completions "
                "API does."
            )
        usage = answer.get("usage") if isinstance(answer, dict) else None
        prompt_tokens, written = (
            [usage.get(k) for k in ("prompt_tokens", "completion_tokens")]
            if isinstance(usage, dict)
            else [None, None]
        )
        forwarded = (prompt_tokens if isinstance(prompt_tokens, int) else 0) + (
            max(written - 1, 0) if isinstance(written, int) else 0
        )
        return _written(text, choice, stop), forwarded

    def _post(self, body: dict[str, Any], *, probing: bool) -> Any:
        data = json.dumps(body).encode()
        headers = {"Content-Type": "application/json"}
        if self._api_key:
            headers["Authorization"] = f"Bearer {self._api_key}"
        failure = ""
        for attempt in range(self._retries + 1):
            if attempt:
                time.sleep(self._backoff * 2 ** (attempt - 1))
            request = urllib.request.Request(self._url, data=data, headers=headers, method="POST")
            with self._counter:
                self.requests_sent += 1
            try:
                with urllib.request.urlopen(request, timeout=self._timeout) as response:
                    return json.loads(response.read())
            except urllib.error.HTTPError as error:
                detail = _server_message(error.read())
                if probing and error.code in _REFUSED_STATUS and body.get("max_tokens") == 0:
                    raise _ZeroTokensRefusedError(detail) from error
                if error.code == 401:
                    raise UserError(
                        f"The completions server at {self._url} wants an API key "
                        f"({'the one sent is not its key' if self._api_key else 'none was sent'}"
                        f"): set {API_KEY_VARIABLE} to the key it was started with (its API key, "
                        f"or {API_KEY_VARIABLE} where it runs).",
                        [Setting.SERVER_API_KEY],
                    ) from error
                if error.code not in _RETRYABLE_STATUS:
                    hint, settings = _refusal_hint(error.code, self._model_id)
                    raise UserError(
                        f"The completions server at {self._url} refused the request with HTTP "
                        f"{error.code}: {detail}. {hint}",
                        settings,
                    ) from error
                failure = f"answered HTTP {error.code}"
            except TimeoutError:
                failure = f"did not answer within {self._timeout:g} s"
            except urllib.error.URLError as error:
                if isinstance(error.reason, TimeoutError):
                    failure = f"did not answer within {self._timeout:g} s"
                else:
                    failure = f"could not be reached ({error.reason})"
            except ConnectionError as error:
                failure = f"dropped the connection ({error})"
            except json.JSONDecodeError as error:
                raise UserError(
                    f"The completions server at {self._url} did not answer with JSON ({error}); "
                    "check that the model's server URL points at an OpenAI-compatible /v1 "
                    "endpoint.",
                    [Setting.MODEL],
                ) from error
        raise UserError(
            f"The completions server at {self._url} {failure}, {self._retries + 1} attempts. "
            "Start the server (for example `heracles serve`), check the model's server URL, "
            "or raise the server's time limit for a slow model.",
            [Setting.MODEL, Setting.SERVER_TIMEOUT],
        )


def _written(text: str, choice: dict[str, Any], stop: tuple[str, ...]) -> str:
    """``text`` with the stop string that ended it after it, so that the caller's cut finds
    it: ``stop_reason`` when it is one of ``stop``; with ``finish_reason`` ``"stop"`` and no
    ``stop_reason`` at all, a stop string that ends the text where it was cut (a null
    ``stop_reason`` is the model's end of text)."""
    reason = choice.get("stop_reason")
    if isinstance(reason, str) and reason in stop:
        return text + reason
    if choice.get("finish_reason") == "stop" and "stop_reason" not in choice:
        return text + (stop_ending(text, stop) or "")
    return text


class _ZeroTokensRefusedError(Exception):
    """The server refused ``max_tokens: 0``, or generated tokens all the same."""


def _refusal_hint(status: int, model_id: str) -> tuple[str, tuple[Setting, ...]]:
    """What to do about a request the server refused with HTTP ``status`` (not 401), and the
    settings that sentence advises changing."""
    if status == 413:
        return (
            "Shorten the prompt (fewer or shorter options), or start the server with higher "
            "limits on a prompt's tokens or a request's time.",
            (Setting.SERVER_PROMPT_TOKENS, Setting.SERVER_TIMEOUT),
        )
    if status in _REFUSED_STATUS:
        return (
            "Check that the prompt fits the model's context and that the server supports "
            "echo with logprobs.",
            (),
        )
    return (
        f"Check the model id ({model_id}) and that the server supports echo with logprobs.",
        (),
    )


def _server_message(raw: bytes) -> str:
    """What an error answer says, without a closing full stop: the message of an OpenAI
    error body (``{"error": {"message": ...}}``), else the start of the body."""
    try:
        answer = json.loads(raw)
    except (ValueError, RecursionError):
        answer = None
    error = answer.get("error") if isinstance(answer, dict) else None
    message = error.get("message") if isinstance(error, dict) else error
    text = message if isinstance(message, str) else raw.decode(errors="replace")
    return text[:300].rstrip(".")


def _continuation_logprobs(answer: Any, start: int, end: int, where: str) -> tuple[float, ...]:
    """The logprobs of the echoed tokens that end after ``start`` and begin before ``end``."""
    try:
        logprobs = answer["choices"][0]["logprobs"]
        tokens, values = logprobs["tokens"], logprobs["token_logprobs"]
        offsets = logprobs["text_offset"]
    except (KeyError, IndexError, TypeError) as error:
        raise UserError(
            f"The completions server at {where} returned no log-probabilities. It must support "
            "`echo: true` with `logprobs` for prompt tokens (`heracles serve` or vLLM; not "
            "llama-server or Ollama)."
        ) from error
    selected: list[float] = []
    for token, value, offset in zip(tokens, values, offsets, strict=False):
        if offset + len(token) > start and offset < end:
            if value is None:
                raise UserError(
                    f"The completions server at {where} gave no log-probability for the "
                    f"token {token!r}; it must return logprobs for echoed prompt tokens."
                )
            selected.append(float(value))
    if not selected:
        raise UserError(
            f"The completions server at {where} echoed no tokens for the option; it must "
            "return the prompt's tokens with `echo: true`."
        )
    return tuple(selected)


class _RemoteSession(ScoringSession):
    def __init__(self, backend: OpenAICompletionsBackend, prompt: str) -> None:
        super().__init__(backend.model, prompt)
        self._backend = backend

    def continuation_logprobs(
        self, continuations: Sequence[str], *, suffix: str = ""
    ) -> tuple[tuple[float, ...], ...]:
        context = self._text + suffix
        workers = min(self._backend.concurrency, len(continuations))
        if workers <= 1:
            answers = [self._backend.echo_logprobs(context, c) for c in continuations]
        else:
            with ThreadPoolExecutor(workers, thread_name_prefix="completions") as pool:
                answers = list(
                    pool.map(partial(self._backend.echo_logprobs, context), continuations)
                )
        self._forwarded += sum(processed for _, processed in answers)
        return tuple(logprobs for logprobs, _ in answers)
