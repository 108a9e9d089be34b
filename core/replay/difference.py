"""Where two texts first differ, with a short window of each around that character.

A divergence message shows this rather than both texts cut at one length: two long texts
that differ late (a prompt, a blocked reason listing obstacles in another order) would look
alike in their first words.
"""

from __future__ import annotations

import json

WINDOW = 30
"""Characters shown on either side of the first difference."""


def first_difference(a: str, b: str) -> int:
    """The 0-based index of the first character where ``a`` and ``b`` differ (the shorter
    one's length if it is a prefix of the other)."""
    return next(
        (i for i, (x, y) in enumerate(zip(a, b, strict=False)) if x != y), min(len(a), len(b))
    )


def text_difference(recorded: str, rerun: str) -> str:
    """Where the log's text and the re-run's first differ and what each has there, as a
    clause: 'they first differ at character 95 (counting from 1): ...'."""
    at = first_difference(recorded, rerun)
    return (
        f"they first differ at character {at + 1} (counting from 1), where the log has "
        f"{_around(recorded, at)} and the re-run {_around(rerun, at)}"
    )


def _around(text: str, at: int) -> str:
    """``text`` within :data:`WINDOW` characters of ``at``, as JSON, "..." marking the cuts."""
    start, end = max(0, at - WINDOW), at + WINDOW
    shown = json.dumps(text[start:end], ensure_ascii=False)
    return ("..." if start > 0 else "") + shown + ("..." if end < len(text) else "")
