"""A small OpenAI-compatible completions server for a local transformers model.

It answers ``POST /v1/completions`` with ``echo`` and ``logprobs`` (the subset HERACLEs'
OpenAI back end uses) and ``GET /v1/models``, so one machine can serve the embedded model to
consoles elsewhere (``heracles serve``) and the OpenAI back end can be tested against a real
server. Generation is greedy and meant for a few tokens; model calls are serialised.
"""

from __future__ import annotations

import json
import threading
import time
from http.server import BaseHTTPRequestHandler, ThreadingHTTPServer
from typing import Any

from core.llm.transformers_backend import TransformersBackend

MAX_NEW_TOKENS = 16


class CompletionsServer(ThreadingHTTPServer):
    """Serves one loaded :class:`TransformersBackend` under the model id ``model_id``."""

    daemon_threads = True

    def __init__(
        self, backend: TransformersBackend, model_id: str, host: str = "127.0.0.1", port: int = 0
    ) -> None:
        """Bind to ``host:port`` (port 0 picks a free one); ``backend`` must be loaded."""
        super().__init__((host, port), CompletionsHandler)
        self.backend = backend
        self.model_id = model_id
        self.model_lock = threading.Lock()

    @property
    def base_url(self) -> str:
        """The ``/v1`` URL clients use, e.g. ``http://127.0.0.1:8000/v1``."""
        host, port = self.server_address[:2]
        return f"http://{host!s}:{port}/v1"

    def complete(self, body: dict[str, Any]) -> dict[str, Any]:
        """The completions answer for a request body; raises ``ValueError`` on bad requests."""
        prompts = body.get("prompt")
        if isinstance(prompts, str):
            prompts = [prompts]
        if not isinstance(prompts, list) or not all(isinstance(p, str) and p for p in prompts):
            raise ValueError("'prompt' must be a non-empty string or a list of them")
        max_tokens = body.get("max_tokens", 16)
        if not isinstance(max_tokens, int) or not 0 <= max_tokens <= MAX_NEW_TOKENS:
            raise ValueError(f"'max_tokens' must be an integer from 0 to {MAX_NEW_TOKENS}")
        echo = bool(body.get("echo", False))
        want_logprobs = body.get("logprobs") is not None
        choices = []
        processed = 0
        with self.model_lock:
            for index, prompt in enumerate(prompts):
                generated = ""
                for _ in range(max_tokens):
                    generated += self.backend.next_token(prompt + generated)
                text = prompt + generated
                tokens = self.backend.token_logprobs(text)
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
                        "logprobs": logprobs if want_logprobs else None,
                        "finish_reason": "length",
                    }
                )
        return {
            "id": f"cmpl-{time.time_ns()}",
            "object": "text_completion",
            "created": int(time.time()),
            "model": self.model_id,
            "choices": choices,
            "usage": {"prompt_tokens": processed, "completion_tokens": 0},
        }


class CompletionsHandler(BaseHTTPRequestHandler):
    """HTTP front of :class:`CompletionsServer`; errors are JSON ``{"error": {...}}``."""

    server: CompletionsServer

    def do_GET(self) -> None:
        """``/v1/models`` lists the one model."""
        if self.path.rstrip("/") != "/v1/models":
            self._reply(404, {"error": {"message": f"no route {self.path}"}})
            return
        self._reply(200, {"object": "list", "data": [{"id": self.server.model_id}]})

    def do_POST(self) -> None:
        """``/v1/completions``."""
        if self.path.rstrip("/") != "/v1/completions":
            self._reply(404, {"error": {"message": f"no route {self.path}"}})
            return
        try:
            length = int(self.headers.get("Content-Length", "0"))
            body = json.loads(self.rfile.read(length))
            if not isinstance(body, dict):
                raise ValueError("the request body must be a JSON object")
            self._reply(200, self.server.complete(body))
        except ValueError as error:
            self._reply(400, {"error": {"message": str(error), "type": "invalid_request_error"}})

    def _reply(self, status: int, payload: dict[str, Any]) -> None:
        data = json.dumps(payload).encode()
        self.send_response(status)
        self.send_header("Content-Type", "application/json")
        self.send_header("Content-Length", str(len(data)))
        self.end_headers()
        self.wfile.write(data)

    def log_message(self, format: str, *args: Any) -> None:
        """Quiet: no access log on stderr."""
