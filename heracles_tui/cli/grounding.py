"""Grounding a run's free-text sub-tasks at the terminal, before the run starts.

Every predicate of the mission without a goal (a ``--pred`` text that is not one of the
scenario's, or a scenario predicate written without a goal) is grounded
(:mod:`core.goal_grounding`): its prediction set of goals is printed, and the operator takes
a goal by its number, types the text anew, or declines. ``--yes`` takes a set of one goal
without asking; a larger or empty set is always asked. A declined scenario predicate stays
without a goal, for an operator to judge, as before grounding existed; a declined ``--pred``
text is refused, since the world cannot judge free text.
"""

from __future__ import annotations

import sys
from collections.abc import Collection
from dataclasses import dataclass
from typing import TYPE_CHECKING

import typer

from core.errors import UserError

if TYPE_CHECKING:
    from core.goal_grounding.confirm import Grounder, Taken
    from core.goal_grounding.grounder import GoalGrounding
    from core.llm.backend import ScoringBackend
    from core.scenario.model import Goal, Mission, Scenario
    from core.session_header import GroundingNote


class Terminal:
    """Where the questions go and the answers come from: the process's standard output and
    input (a test gives its own)."""

    def read(self) -> str:
        """One line of the answer, with its line break; empty at the end of the input."""
        return sys.stdin.readline()

    def write(self, text: str) -> None:
        """Show ``text`` on a line of its own."""
        typer.echo(text)


@dataclass(frozen=True, slots=True)
class Rewritten:
    """The operator typed the text anew; it is grounded again."""

    text: str


def ground_mission(
    scenario: Scenario,
    mission: Mission,
    free: Collection[str],
    scorer: ScoringBackend,
    *,
    alpha: float,
    yes: bool,
    terminal: Terminal | None = None,
) -> tuple[Mission, tuple[GroundingNote, ...]]:
    """``mission`` with a confirmed goal for each predicate it has without one, and the
    header's notes of them; ``free`` names the ``--pred`` free texts among them. The scorer
    is loaded here when there is anything to ground."""
    from core.goal_grounding.confirm import prepare_grounder
    from core.goal_grounding.mission import grounded_mission

    names = mission.operator_judged
    if not names:
        return mission, ()
    asked = terminal or Terminal()
    err = _err
    err(f"Loading {scorer.model} to ground {', '.join(names)} ...")
    err("Calibrating goal grounding (cached after the first run in a scenario) ...")
    grounder = prepare_grounder(scenario, scorer, alpha)
    calibration = grounder.calibration
    err(f"Grounding: q_bar = {calibration.q_bar:.4f}, threshold {calibration.threshold:.4f}.")
    texts: dict[str, str] = {}
    goals: dict[str, Goal] = {}
    notes: list[GroundingNote] = []
    for name in names:
        text = mission.predicates[name].text
        answer = _confirmed(grounder, name, text, yes, asked)
        while isinstance(answer, Rewritten):
            text = texts[name] = answer.text
            answer = _confirmed(grounder, name, text, yes, asked)
        if answer is not None:
            goals[name] = answer.goal
            notes.append(answer.note)
        elif name in free:
            raise UserError(
                f"--pred {name}: no goal was taken for {text!r}, and the world cannot judge "
                "free text; run again and choose a goal, or write the text so that it names "
                "the scenario's objects and places."
            )
        else:
            err(f"{name} keeps no goal: an operator judges it, as the scenario file says.")
    return grounded_mission(scenario, mission, texts, goals), tuple(notes)


def _confirmed(
    grounder: Grounder, name: str, text: str, yes: bool, terminal: Terminal
) -> Taken | Rewritten | None:
    """The operator's answer for one text; None when declined."""
    from core.goal_grounding.confirm import take

    try:
        grounding = grounder.ground(text)
    except UserError as error:
        terminal.write(f"{name}: {error.message}")
        new = _ask(terminal, "Type the text anew, or an empty line to give up: ", name)
        if not new.strip():
            return None
        return Rewritten(new.strip())
    count = len(grounding.offered)
    terminal.write(_shown(name, text, grounding))
    if yes and grounding.proposed is not None:
        taken = take(name, grounding, 1, by_flag=True)
        sentence = grounding.proposed.sentence
        terminal.write(f"{name}: taking {sentence!r} (--yes, a set of one goal).")
        return taken
    single = grounding.proposed is not None
    question = (
        f"Choose 1-{count}"
        + (" (Enter takes 1)" if single else "")
        + ", t to type the text anew, or n for no goal: "
    )
    while True:
        line = _ask(terminal, question, name).strip().lower()
        if line == "" and single:
            line = "1"
        if line.isdigit() and 1 <= int(line) <= count:
            return take(name, grounding, int(line))
        if line == "n":
            return None
        if line == "t":
            new = _ask(terminal, f"New text for {name}: ", name).strip()
            if new:
                return Rewritten(new)
        terminal.write(f"Please type a number from 1 to {count}, t or n.")


def _shown(name: str, text: str, grounding: GoalGrounding) -> str:
    """The prediction set (or the best candidates, when it is empty) as numbered lines."""
    from core.goal_grounding.confirm import offered_goals, set_heading

    lines = [f"\n{name} = {text!r}: {set_heading(grounding)}:"]
    for goal in offered_goals(grounding):
        outside = "" if goal.in_set else "  (outside the set)"
        lines.append(f"  {goal.number}. {goal.sentence}  {goal.score:.3f}{outside}")
    return "\n".join(lines)


def _ask(terminal: Terminal, question: str, name: str) -> str:
    terminal.write(question)
    line = terminal.read()
    if not line:
        raise UserError(
            f"Standard input ended before the goal of {name} was confirmed; answer at the "
            "prompt, or pass --yes to take a grounding whose set is one goal."
        )
    return line


def _err(message: str) -> None:
    typer.echo(message, err=True)
