"""The one error type that reaches users, and the settings its advice names.

Every failure caused by what a user wrote or asked for (a formula, a scenario file, a
setting) is raised as a :class:`UserError` whose message is a complete sentence that says
what was wrong and how to fix it, with the file, line or formula position. The message
speaks of the mission, the files and the settings by what they are (alpha, the session log
file), never by one front end's controls for them: an error that advises changing a setting
also lists it in :attr:`UserError.advice`, and each front end says how it is changed there
(the command line names its flag). Front ends print the message and exit with status 2;
they never show a traceback for these.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from enum import StrEnum


@dataclass(frozen=True, slots=True)
class Advice:
    """A setting an error's message advises changing, with the value to give it ("" when
    the message advises none in particular)."""

    setting: Setting
    value: str = ""


class Setting(StrEnum):
    """A choice the user makes for a command, named by what it is."""

    FORMULA = "formula"
    """The mission's formula, instead of one of the scenario's missions."""
    PREDICATE = "predicate"
    """A formula's atom given by its sub-task's text."""
    ALPHA = "alpha"
    """1 - alpha is the mission success rate to reach."""
    CALIBRATION = "calibration"
    """The calibration file a run reads."""
    MODEL = "model"
    """The model that scores decisions: a local one or a server's URL."""
    DTYPE = "dtype"
    """What a local model computes in."""
    LOG = "log"
    """The session log file a run writes."""
    RESUME = "resume"
    """The session log of a killed run to continue."""
    RECORDED = "recorded"
    """Replaying a session log on its recorded scores."""
    VERIFY = "verify"
    """Replaying a session log with the model, re-scoring every decision."""
    PRACTICE = "practice"
    """The practice mission."""
    MAX_STATES = "max_states"
    """The most states a mission's automaton may have."""
    MAX_APS = "max_aps"
    """The most atoms a mission's formula may have."""
    SNAPSHOT = "snapshot"
    """The PNG file a picture of the world is written to."""
    SERVER_API_KEY = "server_api_key"
    """The API key a completions server was started with."""
    SERVER_TIMEOUT = "server_timeout"
    """The seconds a completions server gives a request."""
    SERVER_PROMPT_TOKENS = "server_prompt_tokens"
    """The most tokens a completions server takes in a prompt."""


Advised = Sequence[Advice | Setting]
"""The settings an error advises changing (a bare :class:`Setting`: with no value)."""


class UserError(Exception):
    """A problem with the user's input, explained in ``message`` for the user to act on;
    ``advice`` lists the settings the message advises changing."""

    def __init__(self, message: str, advice: Advised = ()) -> None:
        super().__init__(message)
        self.message = message
        self.advice = tuple(a if isinstance(a, Advice) else Advice(a) for a in advice)

    def __str__(self) -> str:
        return self.message

    def reworded(self, message: str) -> None:
        """Say ``message`` instead, with the advice in it (a front end words the settings as
        its own controls where the error reaches it)."""
        self.message = message
        self.args = (message,)
        self.advice = ()
