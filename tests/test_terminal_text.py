"""core.terminal_text: which characters are unsafe on a terminal, and how they are shown."""

from __future__ import annotations

import unicodedata

import pytest
from hypothesis import given
from hypothesis import strategies as st

from core.terminal_text import clip, first_unsafe, name_reason, printable, unsafe_reason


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


@pytest.mark.parametrize(
    ("char", "shown"),
    [
        ("\u200b", "\\u200b"),
        ("\ufeff", "\\ufeff"),
        ("\u00ad", "\\xad"),
        ("\u00a0", "\\xa0"),
        ("\u2060", "\\u2060"),
        ("\u3164", "\\u3164"),
        ("\U000e0041", "\\U000e0041"),
        ("\U000e007f", "\\U000e007f"),
    ],
)
def test_invisible_characters_are_refused_in_names_and_shown_as_escapes(
    char: str, shown: str
) -> None:
    name = unicodedata.name(char, "")
    named = f"U+{ord(char):04X}" + (f" ({name})" if name else "")
    assert name_reason(f"ab{char}c") == f"holds the invisible character {named} at character 3"
    assert printable(f"ab{char}c") == f"ab{shown}c"


@pytest.mark.parametrize(
    ("text", "reason"),
    [
        ("pick up the \u0430pple", "mixes Cyrillic and Latin letters in the word '\u0430pple'"),
        ("go to the t\u03b1ble", "mixes Latin and Greek letters in the word 't\u03b1ble'"),
        ("f\uff55ll", "mixes Latin and Fullwidth letters in the word 'f\uff55ll'"),
    ],
)
def test_a_word_of_two_scripts_is_refused_in_names(text: str, reason: str) -> None:
    assert name_reason(text) == reason


@pytest.mark.parametrize(
    "text", ["deliver the coke", "café", "東京へ行く", "コーヒー", "Ωμέγα", "the Яблоко", "5µm"]
)
def test_names_in_one_script_a_word_are_accepted(text: str) -> None:
    assert name_reason(text) is None
