"""What a stub completions server answers: the prompt echoed a character a token, with
the log-probabilities the test chose, in the OpenAI completions shape; and the stub server
itself, on a free port in a thread."""

from __future__ import annotations

import json
import threading
from collections.abc import Iterator, Sequence
from contextlib import contextmanager
from http.server import BaseHTTPRequestHandler, ThreadingHTTPServer
from typing import Any


@contextmanager
def serving(
    handler: type[BaseHTTPRequestHandler], server: type[ThreadingHTTPServer] = ThreadingHTTPServer
) -> Iterator[str]:
    """A stub server answering with ``handler`` on 127.0.0.1, while the block runs: its
    ``/v1`` base URL."""
    httpd = server(("127.0.0.1", 0), handler)
    thread = threading.Thread(target=httpd.serve_forever, daemon=True)
    thread.start()
    try:
        yield f"http://127.0.0.1:{httpd.server_address[1]}/v1"
    finally:
        httpd.shutdown()
        httpd.server_close()
        thread.join()


def send_json(handler: BaseHTTPRequestHandler, payload: Any) -> None:
    """Answer ``handler``'s request with ``payload`` as JSON, status 200."""
    data = json.dumps(payload).encode()
    handler.send_response(200)
    handler.send_header("Content-Length", str(len(data)))
    handler.end_headers()
    handler.wfile.write(data)


def send_echo(handler: BaseHTTPRequestHandler, text: str, logprobs: Sequence[float | None]) -> None:
    """Answer ``handler``'s request with ``text`` echoed and ``logprobs`` per character."""
    payload = {
        "choices": [
            {
                "index": 0,
                "text": text,
                "logprobs": {
                    "tokens": list(text),
                    "token_logprobs": list(logprobs),
                    "text_offset": list(range(len(text))),
                },
            }
        ],
        "usage": {"prompt_tokens": len(text)},
    }
    send_json(handler, payload)
