"""The ``heracles`` command: a thin shell over ``core`` (and the TUI for interactive runs).

Each subcommand (or group) lives in its own module, listed in :data:`COMMANDS` and imported
only when that command is run or asked for its own help: the modules pull in the model, the
physics, the scenario schema and the plotting stack, and ``heracles --help`` or ``heracles
ltl dfa`` should start at once. Every :class:`core.errors.UserError` becomes a one-paragraph
message on stderr, with the flags of the settings it advises changing
(:mod:`heracles_tui.cli.advice`), and exit status 2; no traceback reaches a user. Ctrl-C
(SIGINT) prints one line and exits with status 130 (typer itself would exit 130 without a
word).
"""

from __future__ import annotations

import importlib
import os
import sys
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import typer
from typer.core import TyperCommand, TyperGroup

from core import __version__
from core.errors import UserError
from core.terminal_text import printable
from heracles_tui.cli.advice import with_flags

if TYPE_CHECKING:
    from typer._click import Command as ClickCommand
    from typer._click import Context as ClickContext
    from typer._click import HelpFormatter


class Interrupted(BaseException):
    """A command stopped by Ctrl-C, carried past typer, which turns a KeyboardInterrupt into
    a silent exit; ``remark`` ends the line printed for it (what was kept, how to go on)."""

    def __init__(self, remark: str = "") -> None:
        super().__init__(remark)
        self.remark = remark


@dataclass(frozen=True, slots=True)
class Command:
    """Where a subcommand lives (``module:attribute``, a function or a ``typer.Typer``)
    and the one line ``heracles --help`` shows for it without importing the module."""

    target: str
    summary: str


COMMANDS: dict[str, Command] = {
    "demo": Command(
        "heracles_tui.cli.demo:demo",
        "Walk through the paper's Example 1 with the DFA and the symbolic planner.",
    ),
    "world": Command(
        "heracles_tui.cli.world:world",
        "Simulate a scenario headless and draw locations, objects, obstacles, robot and map.",
    ),
    "serve": Command(
        "heracles_tui.cli.serve:serve",
        "Serve /v1/completions with echo and logprobs for consoles on other machines, and "
        "greedy generation with stop strings for the generative baselines.",
    ),
    "calibrate": Command(
        "heracles_tui.cli.run:calibrate",
        "Score M sample missions along their ground truth and save q_bar and the scores.",
    ),
    "run": Command(
        "heracles_tui.cli.run:run",
        "Run a mission: plan with the LLM, ask for help when the prediction set says so.",
    ),
    "replay": Command(
        "heracles_tui.cli.replay:replay",
        "Step through a session log on the operator screen (→ ← one event, n p one "
        "decision); with --verify or --recorded, re-run it and check that every event "
        "matches; with --mcap, --snapshot or --foxglove, draw it.",
    ),
    "sessions": Command(
        "heracles_tui.cli.sessions:sessions",
        "List session logs, newest first: scenario, mission, start, steps, help requests and "
        "whether the run finished or can be resumed.",
    ),
    "scenario": Command(
        "heracles_tui.cli.scenario:scenario_app",
        "Check scenario files, list their decisions, sample missions, compute ground truth.",
    ),
    "ltl": Command(
        "heracles_tui.cli.ltl:ltl_app",
        "Translate co-safe LTL missions into automata and ask the symbolic planner.",
    ),
    "bench": Command("heracles_tui.cli.bench:bench_app", "Benchmarks (medians over repeats)."),
    "finetune": Command(
        "heracles_tui.cli.finetune:finetune",
        "Train a LoRA adapter for the embedded model on the simulator's ground-truth plans.",
    ),
}
"""Every subcommand, in the order ``heracles --help`` lists them."""


def load_command(name: str) -> ClickCommand:
    """The click command of subcommand ``name``, importing its module."""
    module, attribute = COMMANDS[name].target.split(":")
    found = getattr(importlib.import_module(module), attribute)
    if not isinstance(found, typer.Typer):
        found = typer.Typer(add_completion=False)
        found.command(name)(getattr(importlib.import_module(module), attribute))
    return typer.main.get_command(found)


class _LazyGroup(TyperGroup):
    """The root group: each subcommand stands in as a placeholder with its
    :attr:`Command.summary` (for the listing in ``--help`` and "did you mean") until used."""

    def __init__(self, **attrs: Any) -> None:
        super().__init__(**attrs)
        for name, command in COMMANDS.items():
            self.commands.setdefault(name, TyperCommand(name, help=command.summary))
        self._listing = False
        self._loaded: dict[str, ClickCommand] = {}

    def get_command(self, ctx: ClickContext, cmd_name: str) -> ClickCommand | None:
        if self._listing or cmd_name not in COMMANDS:
            return super().get_command(ctx, cmd_name)
        if cmd_name not in self._loaded:
            self._loaded[cmd_name] = load_command(cmd_name)
        return self._loaded[cmd_name]

    def invoke(self, ctx: ClickContext) -> Any:
        try:
            return super().invoke(ctx)
        except UserError as error:
            error.reworded(with_flags(error))
            raise
        except KeyboardInterrupt:
            raise Interrupted() from None
        except Exception as error:
            if _caused_by_interrupt(error):  # a C extension's import: "initialization failed"
                raise Interrupted() from None
            raise

    def format_help(self, ctx: ClickContext, formatter: HelpFormatter) -> None:
        self._listing = True
        try:
            super().format_help(ctx, formatter)
        finally:
            self._listing = False


app = typer.Typer(
    name="heracles",
    cls=_LazyGroup,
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


def _caused_by_interrupt(error: BaseException) -> bool:
    """Whether ``error`` was raised because of a Ctrl-C (an extension module whose import was
    interrupted reports an ImportError caused by the KeyboardInterrupt)."""
    seen: set[int] = set()
    cause: BaseException | None = error
    while cause is not None and id(cause) not in seen:
        if isinstance(cause, KeyboardInterrupt):
            return True
        seen.add(id(cause))
        cause = cause.__cause__ or cause.__context__
    return False


def main() -> None:
    """Entry point of the ``heracles`` console script."""
    try:
        app()
    except UserError as error:
        print(f"heracles: {_shown(error.message)}", file=sys.stderr)
        sys.exit(2)
    except Interrupted as stop:
        print(f"heracles: interrupted{stop.remark}.", file=sys.stderr)
        sys.exit(130)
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
