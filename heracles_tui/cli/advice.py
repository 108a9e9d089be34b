"""The command line's words for the settings an error advises changing: their flags.

Core errors speak of a setting by what it is (alpha, the session log file) and list it in
:attr:`core.errors.UserError.advice`; where such an error leaves a command, its message gets
the flags that change those settings, so a user at the command line reads what to type.
"""

from __future__ import annotations

from core.errors import Setting, UserError

FLAGS: dict[Setting, str] = {
    Setting.FORMULA: "--formula",
    Setting.PREDICATE: "--pred",
    Setting.ALPHA: "--alpha",
    Setting.CALIBRATION: "--calibration",
    Setting.MODEL: "--model",
    Setting.DTYPE: "--dtype",
    Setting.LOG: "--log",
    Setting.RESUME: "heracles run --resume",
    Setting.RECORDED: "heracles replay --recorded",
    Setting.VERIFY: "heracles replay --verify",
    Setting.PRACTICE: "heracles run {} --practice",
    Setting.MAX_STATES: "--max-states",
    Setting.MAX_APS: "--max-aps",
    Setting.SNAPSHOT: "--snapshot",
    Setting.SERVER_API_KEY: "heracles serve --api-key",
    Setting.SERVER_TIMEOUT: "heracles serve --timeout",
    Setting.SERVER_PROMPT_TOKENS: "heracles serve --max-prompt-tokens",
}
"""Every setting's flag (with its command, where other commands have none like it); the
advised value goes where ``{}`` stands, else after the flag."""


def with_flags(error: UserError) -> str:
    """The error's message with the flags of the settings it advises changing, in brackets
    before its final period: ``... or calibrate again (on the command line: --alpha 0.1).``"""
    if not error.advice:
        return error.message
    flags = ", ".join(_flag(FLAGS[a.setting], a.value) for a in error.advice)
    text = error.message
    end = len(text) - 1 if text.endswith(".") else len(text)
    return f"{text[:end]} (on the command line: {flags}){text[end:]}"


def _flag(flag: str, value: str) -> str:
    """``flag`` with ``value``: where ``{}`` stands in it, else after it."""
    return flag.format(value) if "{}" in flag else f"{flag} {value}".rstrip()
