"""A small OpenAI-compatible completions server for a local transformers model.

It answers ``POST /v1/completions`` with ``echo`` and ``logprobs`` (the subset HERACLEs'
OpenAI back end scores with) and ``GET /v1/models``, so one machine can serve the embedded
model to consoles elsewhere (``heracles serve``) and the OpenAI back end can be tested against
a real server. It also writes, for the generative baselines: greedy decoding with the
key/value cache (the model's own :meth:`~core.llm.backend.ScoringBackend.generate`, so a
served generation is the one the local back end makes), at most ``max_tokens`` new tokens
(:attr:`Limits.new_tokens`, default 1024), cut before the first of up to four ``stop``
strings, with ``finish_reason`` ``"stop"`` (a stop string or the model's end of text) or
``"length"`` and, as vLLM answers, ``stop_reason`` (the stop string that ended it, else
null). Model calls are serialised.

No client can tie it up or crash it. Every answer that is not a completion is a JSON error in
the OpenAI format (``{"error": {"message", "type", "param", "code"}}``): 400 for a malformed
body (bad UTF-8, lone surrogates, nesting too deep for the parser, wrong fields), 401
``invalid_api_key`` when the server has an API key and the request does not carry it, 404
``model_not_found`` for another model id and for unknown paths, 405 for a wrong method, 408
for a request not sent in time, 411 and 413 for a missing or too large body, 431 for too
many header bytes.

Time. A request holds the model for at most :attr:`Limits.seconds`. A forward pass, and a
generation, cannot be stopped half-way, so the server estimates what each costs
(:class:`ForwardCost`: a pass over the prompt, then one cached step a further token, measured
once at start and kept up to date by the work it runs) and refuses up front, with 413
``over_time_limit``, a request whose work would not fit the limit; while a request runs, a
generation or pass that would end past its deadline is not begun (504 ``timeout``). A prompt
has at most :attr:`Limits.prompt_tokens` tokens, the new ones included (413
``prompt_too_long``), and must fit the model's context (400 ``context_length_exceeded``).

Connections. One thread (the caller of :meth:`CompletionsServer.serve_forever`) accepts
connections and reads their request line and headers with a selector, so a client that
drips its headers or sends nothing holds no thread; a request whose headers are complete
goes to a worker thread (started when none is free, never more than
:attr:`Limits.connections`). At most that many connections are open at once: the next one
is answered 503 with ``Retry-After`` at once and closed. A client has
:attr:`Limits.read_seconds` from connecting to send its whole request, body included (408
after that). At most :attr:`Limits.queue` requests are admitted to the model at once:
the next one is answered 503 with ``Retry-After`` at once instead of waiting. The listen
backlog holds :attr:`Limits.backlog` connections, so a burst is queued by the kernel, not
reset.

The modules, from the outside in: :mod:`~core.llm.serve.server` (the server: binds, runs,
admits requests to the model), :mod:`~core.llm.serve.acceptor` (the selector thread),
:mod:`~core.llm.serve.workers` (the worker threads and the connection cap),
:mod:`~core.llm.serve.handler` (HTTP, one request on one connection) with
:mod:`~core.llm.serve.deadline_reader`, :mod:`~core.llm.serve.request` (a request's fields
and what it may ask), :mod:`~core.llm.serve.generation` (the model's work),
:mod:`~core.llm.serve.cost`, :mod:`~core.llm.serve.limits`, :mod:`~core.llm.serve.errors`,
:mod:`~core.llm.serve.model` and :mod:`~core.llm.serve.api_key`.
"""
