"""The ``heracles`` command: a thin shell over ``core`` (and the TUI for interactive runs).

Each subcommand group lives in its own module and is registered here. Every
:class:`core.errors.UserError` becomes a one-paragraph message on stderr and exit status 2;
no traceback reaches a user.
"""

from __future__ import annotations

import os
import sys

import typer

from core import __version__
from core.errors import UserError
from core.terminal_text import printable
from heracles_tui.cli.bench import bench_app
from heracles_tui.cli.demo import demo
from heracles_tui.cli.finetune import finetune
from heracles_tui.cli.ltl import ltl_app
from heracles_tui.cli.replay import replay
from heracles_tui.cli.run import calibrate, run
from heracles_tui.cli.scenario import scenario_app
from heracles_tui.cli.serve import serve
from heracles_tui.cli.world import world

app = typer.Typer(
    name="heracles",
    help="HERACLEs: conformal LTL-NL planning with an LLM and a human in the loop.",
    no_args_is_help=True,
    add_completion=False,
    pretty_exceptions_enable=False,
)


def _version(value: bool) -> None:
    if value:
        typer.echo(f"heracles {__version__}")
        raise typer.Exit()


@app.callback()
def _root(
    version: bool = typer.Option(
        False, "--version", callback=_version, is_eager=True, help="Print the version and exit."
    ),
) -> None:
    """HERACLEs: conformal LTL-NL planning with an LLM and a human in the loop."""


app.add_typer(scenario_app)
app.add_typer(ltl_app)
app.add_typer(bench_app)
app.command("demo")(demo)
app.command()(world)
app.command("serve")(serve)
app.command("calibrate")(calibrate)
app.command("run")(run)
app.command("replay")(replay)
app.command("finetune")(finetune)


def main() -> None:
    """Entry point of the ``heracles`` console script."""
    try:
        app()
    except UserError as error:
        print(f"heracles: {_shown(error.message)}", file=sys.stderr)
        sys.exit(2)
    except KeyboardInterrupt:
        print("heracles: interrupted.", file=sys.stderr)
        sys.exit(130)
    except Exception as error:
        if os.environ.get("HERACLES_DEBUG"):
            raise
        print(
            f"heracles: internal error ({type(error).__name__}: {_shown(str(error))}). This is "
            "a bug in heracles, not in your input; run again with HERACLES_DEBUG=1 to see "
            "where it happened, and report it.",
            file=sys.stderr,
        )
        sys.exit(70)


def _shown(message: str) -> str:
    """A message as printed: line by line, with anything that would act on a terminal (an
    echoed escape sequence, a lone surrogate that cannot even be encoded) escaped."""
    return "\n".join(printable(line) for line in message.split("\n"))
