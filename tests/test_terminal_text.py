"""core.terminal_text: which characters are unsafe on a terminal, and how they are shown."""

from __future__ import annotations

import pytest
from hypothesis import given
from hypothesis import strategies as st

from core.terminal_text import clip, first_unsafe, printable, unsafe_reason


@pytest.mark.parametrize(
    "char",
    [
        "\x1b",
        "\x00",
        "\x07",
        "\n",
        "\t",
        "\r",
        "\x7f",
        "\x85",
        "\x9b",
        "\u202e",
        "\u2066",
        "\u200f",
        "\u2028",
        "\ud800",
    ],
)
def test_controls_bidi_formatting_separators_and_surrogates_are_unsafe(char: str) -> None:
    assert first_unsafe(f"ab{char}c") == 2
    assert char not in printable(f"ab{char}c")


@pytest.mark.parametrize("text", ["deliver the coke", "café", "東京へ行く", "Ωμέγα", "a\u0301"])
def test_letters_of_every_script_are_kept(text: str) -> None:
    assert first_unsafe(text) is None
    assert printable(text) == text


def test_escapes_name_the_character() -> None:
    assert printable("a\x1b[31mb\u202ec") == "a\\x1b[31mb\\u202ec"
    assert unsafe_reason("ok\x1b") == "holds the control character U+001B (ESC) at character 3"
    assert "bidirectional" in (unsafe_reason("\u202e") or "")
    assert unsafe_reason("a\tb", allowed="\t") is None


@given(st.text())
def test_printable_text_is_always_safe_and_clip_respects_its_limit(text: str) -> None:
    assert first_unsafe(printable(text)) is None
    assert len(clip(text, 20)) <= 20
    assert first_unsafe(clip(text, 20)) is None
