"""What a stub completions server answers: the prompt echoed a character a token, with
the log-probabilities the test chose, in the OpenAI completions shape."""

from __future__ import annotations

import json
from collections.abc import Sequence
from http.server import BaseHTTPRequestHandler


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
    data = json.dumps(payload).encode()
    handler.send_response(200)
    handler.send_header("Content-Length", str(len(data)))
    handler.end_headers()
    handler.wfile.write(data)
