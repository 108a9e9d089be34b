"""Text that is safe to show in a terminal: find, refuse and escape unprintable characters.

Atoms, predicate texts and scenario names come from files and command lines, and end up on
an operator's terminal. A control character there can move the cursor, recolour or clear the
screen (ESC sequences), or reorder what is shown (bidirectional overrides), so a line could
say something other than what the file says. Input is refused where it enters (formulas,
scenario files, ``--pred``) with :func:`unsafe_reason`; printers pass every such text through
:func:`printable` anyway, so a log or a file that slipped past still shows escapes, not effects.

Names and sub-task texts, which an operator tells apart by how they print, are held to more
(:func:`name_reason`): no invisible characters (a zero-width space, a byte order mark, a soft
hyphen, tag characters, a space other than U+0020) and no word whose letters mix scripts (a
Cyrillic a, U+0430, in a Latin "apple"), so two different decisions never print alike.
:func:`printable` writes invisible characters as escapes too.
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

_IGNORABLE = (
    (0x034F, 0x034F),  # COMBINING GRAPHEME JOINER
    (0x115F, 0x1160),  # HANGUL CHOSEONG and JUNGSEONG FILLER
    (0x17B4, 0x17B5),  # KHMER VOWEL INHERENT AQ and AA
    (0x180B, 0x180F),  # MONGOLIAN FREE VARIATION SELECTORS and VOWEL SEPARATOR
    (0x3164, 0x3164),  # HANGUL FILLER
    (0xFE00, 0xFE0F),  # VARIATION SELECTORS
    (0xFFA0, 0xFFA0),  # HALFWIDTH HANGUL FILLER
    (0xE0000, 0xE007F),  # TAG CHARACTERS (U+E0000 itself is unassigned)
    (0xE0100, 0xE01EF),  # VARIATION SELECTORS SUPPLEMENT
)
"""Unicode's default-ignorable code points that are not format characters (category Cf):
they show as nothing, or as a blank."""

_SHARED_SCRIPT = {"CJK": "HAN", "HIRAGANA": "HAN", "KATAKANA": "HAN", "HANGUL": "HAN"}
"""Scripts that are written mixed in one word (Japanese: kanji and kana; Korean: hanja and
hangul), counted as one."""


def is_unsafe(char: str) -> bool:
    """Whether ``char`` can change what a terminal shows rather than show itself."""
    return char in BIDI_CONTROLS or unicodedata.category(char) in _UNSAFE_CATEGORIES


def is_invisible(char: str) -> bool:
    """Whether ``char`` shows as nothing, or as a plain space though it is not one: a format
    character (zero-width space and joiners, byte order mark, soft hyphen, tag characters,
    bidirectional controls), another default-ignorable code point, or a space other than
    U+0020 (no-break, en, ideographic, ...)."""
    if char == " ":
        return False
    if unicodedata.category(char) in ("Cf", "Zs"):
        return True
    code = ord(char)
    return any(low <= code <= high for low, high in _IGNORABLE)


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


def name_reason(text: str) -> str | None:
    """Why ``text`` may not be a name or a sub-task text, as the end of a sentence; None if
    it may be one. Besides :func:`unsafe_reason`'s characters: an invisible character
    (:func:`is_invisible`), or a word whose letters come from more than one script.

    For example ``"holds the invisible character U+200B (ZERO WIDTH SPACE) at character 3"``
    or ``"mixes Cyrillic and Latin letters in the word '...'"``; callers say what the text
    is and how to fix it.
    """
    unsafe = unsafe_reason(text)
    if unsafe is not None:
        return unsafe
    index = next((i for i, char in enumerate(text) if is_invisible(char)), None)
    if index is not None:
        return f"holds the invisible character {describe(text[index])} at character {index + 1}"
    for word in text.split():
        scripts = list(dict.fromkeys(s for s in map(_script, word) if s is not None))
        if len(scripts) > 1:
            names = " and ".join(s.title() for s in scripts[:2])
            return f"mixes {names} letters in the word {word!r}"
    return None


def _script(char: str) -> str | None:
    """The script of a letter as the first word of its Unicode name (``LATIN``,
    ``CYRILLIC``, ``GREEK``), Han for Chinese, Japanese and Korean; None for anything else,
    modifier letters (the kana length mark) and signs (MICRO SIGN, KELVIN SIGN) included."""
    category = unicodedata.category(char)
    if not category.startswith("L") or category == "Lm":
        return None
    name = unicodedata.name(char, "")
    if not name or name.endswith((" SIGN", " INDICATOR")):
        return None
    first = name.split(" ", 1)[0]
    return _SHARED_SCRIPT.get(first, first)


def printable(text: str) -> str:
    """``text`` with every unsafe or invisible character written as an escape (``\\x1b``,
    ``\\u202e``, ``\\u200b``).

    Everything else, accented letters and other scripts included, is kept as it is.
    """
    if first_unsafe(text) is None and not any(map(is_invisible, text)):
        return text
    return "".join(_escape(c) if is_unsafe(c) or is_invisible(c) else c for c in text)


def clip(text: str, limit: int = 80) -> str:
    """:func:`printable` ``text``, cut to at most ``limit`` characters with a final ``…``."""
    shown = printable(text)
    return shown if len(shown) <= limit else shown[: max(limit - 1, 0)] + ELLIPSIS


def _escape(char: str) -> str:
    code = ord(char)
    if code < 0x100:
        return f"\\x{code:02x}"
    return f"\\u{code:04x}" if code < 0x10000 else f"\\U{code:08x}"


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
