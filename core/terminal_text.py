"""Text that is safe to show in a terminal: find, refuse and escape unprintable characters.

Atoms, predicate texts and scenario names come from files and command lines, and end up on
an operator's terminal. A control character there can move the cursor, recolour or clear the
screen (ESC sequences), or reorder what is shown (bidirectional overrides), so a line could
say something other than what the file says. Input is refused where it enters (formulas,
scenario files, ``--pred``) with :func:`unsafe_reason`; printers pass every such text through
:func:`printable` anyway, so a log or a file that slipped past still shows escapes, not effects.
"""

from __future__ import annotations

import unicodedata

BIDI_CONTROLS = frozenset(
    "\u061c\u200e\u200f\u202a\u202b\u202c\u202d\u202e\u2066\u2067\u2068\u2069"
)
"""Unicode's bidirectional formatting characters: marks, embeddings, overrides, isolates."""

_UNSAFE_CATEGORIES = frozenset({"Cc", "Cs", "Zl", "Zp"})
"""C0 and C1 controls and DEL (Cc), lone surrogates (Cs), line and paragraph separators."""

ELLIPSIS = "…"


def is_unsafe(char: str) -> bool:
    """Whether ``char`` can change what a terminal shows rather than show itself."""
    return char in BIDI_CONTROLS or unicodedata.category(char) in _UNSAFE_CATEGORIES


def first_unsafe(text: str, allowed: str = "") -> int | None:
    """The index of the first unsafe character of ``text`` not in ``allowed``, or None."""
    return next((i for i, char in enumerate(text) if char not in allowed and is_unsafe(char)), None)


def describe(char: str) -> str:
    """A character named for a message: ``U+001B (ESC)``, ``U+202E (RIGHT-TO-LEFT OVERRIDE)``."""
    name = _CONTROL_NAMES.get(char) or unicodedata.name(char, "")
    return f"U+{ord(char):04X}" + (f" ({name})" if name else "")


def unsafe_reason(text: str, allowed: str = "") -> str | None:
    """Why ``text`` may not be shown as it is, as the end of a sentence; None if it may.

    For example ``"holds the control character U+001B (ESC) at character 4"``; callers say
    what the text is and how to fix it.
    """
    index = first_unsafe(text, allowed)
    if index is None:
        return None
    char = text[index]
    kind = (
        "the bidirectional formatting character"
        if char in BIDI_CONTROLS
        else "the control character"
    )
    return f"holds {kind} {describe(char)} at character {index + 1}"


def printable(text: str) -> str:
    """``text`` with every unsafe character written as an escape (``\\x1b``, ``\\u202e``).

    Everything else, accented letters and other scripts included, is kept as it is.
    """
    if first_unsafe(text) is None:
        return text
    return "".join(_escape(char) if is_unsafe(char) else char for char in text)


def clip(text: str, limit: int = 80) -> str:
    """:func:`printable` ``text``, cut to at most ``limit`` characters with a final ``…``."""
    shown = printable(text)
    return shown if len(shown) <= limit else shown[: max(limit - 1, 0)] + ELLIPSIS


def _escape(char: str) -> str:
    code = ord(char)
    return f"\\x{code:02x}" if code < 0x100 else f"\\u{code:04x}"


_CONTROL_NAMES = {
    "\x00": "NUL",
    "\x07": "BEL",
    "\x08": "BACKSPACE",
    "\t": "TAB",
    "\n": "LINE FEED",
    "\r": "CARRIAGE RETURN",
    "\x1b": "ESC",
    "\x7f": "DELETE",
    "\x9b": "CSI",
}
"""Names of the common control characters, which :mod:`unicodedata` does not name."""
