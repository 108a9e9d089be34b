"""The command line names its flags where a core error advises changing a setting."""

from __future__ import annotations

import pytest
from typer.testing import CliRunner

from core.errors import Advice, Setting, UserError
from heracles_tui.cli import app
from heracles_tui.cli.advice import FLAGS, with_flags


def test_every_setting_has_a_flag() -> None:
    assert set(FLAGS) == set(Setting)


@pytest.mark.parametrize(
    ("error", "shown"),
    [
        (
            UserError("Calibrated for alpha = 0.5; run at 0.5.", [Advice(Setting.ALPHA, "0.5")]),
            "Calibrated for alpha = 0.5; run at 0.5 (on the command line: --alpha 0.5).",
        ),
        (
            UserError(
                "Choose another log, or resume it", [Setting.LOG, Advice(Setting.RESUME, "x")]
            ),
            "Choose another log, or resume it "
            "(on the command line: --log, heracles run --resume x)",
        ),
        (
            UserError("Practise on the kitchen.", [Advice(Setting.PRACTICE, "kitchen")]),
            "Practise on the kitchen (on the command line: heracles run kitchen --practice).",
        ),
        (UserError("Nothing to change."), "Nothing to change."),
    ],
)
def test_the_flags_go_before_the_final_period(error: UserError, shown: str) -> None:
    assert with_flags(error) == shown


def test_a_command_words_a_core_error_with_its_flags() -> None:
    """select_mission says what is missing (a formula); ``heracles run`` adds its flag."""
    result = CliRunner().invoke(
        app, ["run", "kitchen", "--headless", "--pred", "a=Open the fridge"]
    )
    error = result.exception
    assert result.exit_code == 1 and isinstance(error, UserError), result.output
    assert error.message.endswith(
        "no formula was given; give the formula as well (on the command line: --formula)."
    )
    assert error.advice == ()
