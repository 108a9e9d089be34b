"""The operator at a plain terminal, for headless runs: the prediction set by number, or halt."""

from __future__ import annotations

import sys
import time

from core.errors import UserError
from core.help import HelpAnswer, HelpProvider, HelpRequest
from core.scenario.model import Mission, Scenario

INPUT_ENDED = (
    "Standard input ended while the run waited for the operator's answer to a help request, "
    "so the run stops here and records no answer (an end of input is not a halt). Continue it "
    "with heracles run --resume and the session log named above, with an operator at the "
    "terminal, or pipe in every answer."
)


class TerminalOperator(HelpProvider):
    """The operator at a plain terminal: picks a decision from the set by number, or halts.

    With an empty set, every decision is offered, best first. Each row says why it may be
    wrong, as the console does; a halt that ends the mission is asked about first. When
    standard input ends before an answer, nothing is answered: :data:`INPUT_ENDED` is raised
    as a UserError, and the log, which ends at the help request, can be resumed.
    """

    name = "operator"

    def __init__(self, scenario: Scenario, mission: Mission) -> None:
        from core.world.decisions import decisions

        self._scenario = scenario
        self._predicates = dict(mission.predicates)
        self._options = decisions(scenario)

    def answer(self, request: HelpRequest) -> HelpAnswer:
        """Show the set with scores and read a choice from standard input."""
        from core.operation.offer import halt_text, rows
        from heracles_tui.event_text import on_screen

        start = time.perf_counter()
        why = "no decision is confident enough" if not request.members else "the LLM is unsure"
        print(f"\nHelp needed for {request.subtask_text!r}, step {request.k + 1}: {why}.")
        offered = [
            r for r in rows(request, self._scenario, self._predicates, self._options) if r.number
        ]
        for row in offered:
            marker = "" if row.member else "  (outside the set)"
            doubt = f"  ! {on_screen(row.caution)}" if row.caution else ""
            print(f"  {row.number}. {row.text}  {row.score:.3f}{marker}{doubt}")
        print(f"h: {halt_text(request)}")
        while True:
            print("Choose a number, or h to halt: ", end="", flush=True)
            line = _read_line()
            if line.strip().lower() == "h" and self._halt_confirmed(request):
                return HelpAnswer(None, self.name, time.perf_counter() - start)
            if line.strip().isdigit() and 1 <= int(line) <= len(offered):
                chosen = offered[int(line) - 1].index
                return HelpAnswer(chosen, self.name, time.perf_counter() - start)
            if line.strip().lower() != "h":
                print(f"Please type a number from 1 to {len(offered)}, or h.")

    def _halt_confirmed(self, request: HelpRequest) -> bool:
        """Whether to halt: at once, or, when a halt ends the mission, after a yes."""
        if not request.halt_ends_mission:
            return True
        print("Halting ends the mission: no other sub-task is left. Halt? [y/N] ", end="")
        return _read_line().strip().lower() in ("y", "yes")


def _read_line() -> str:
    """The operator's next line; the end of standard input is no answer at all."""
    line = sys.stdin.readline()
    if not line:
        print()
        raise UserError(INPUT_ENDED)
    return line
