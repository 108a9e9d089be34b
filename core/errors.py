"""The one error type that reaches users.

Every failure caused by what a user wrote or asked for (a formula, a scenario file, a flag)
is raised as a :class:`UserError` whose message is a complete sentence that says what was
wrong and how to fix it, with the file, line or formula position. Front ends print the
message and exit with status 2; they never show a traceback for these.
"""


class UserError(Exception):
    """A problem with the user's input, explained in ``message`` for the user to act on."""

    def __init__(self, message: str) -> None:
        super().__init__(message)
        self.message = message

    def __str__(self) -> str:
        return self.message
