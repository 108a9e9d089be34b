"""ProgPrompt (Singh et al., 2023): the model writes the whole plan as a Python-like program.

The prompt (``templates/progprompt.txt``, apart from the planning templates and their
digest) imports the robot's actions as functions (``go_to(place)``, ``pick_up(object)``,
``put_down()``, ``open(container)``, ``remain_idle()``) and the checks its assertions use,
lists the places, objects and containers as string values, says where every object is, and
gives two example programs, in another room, with comments and assertions, as the original
work does; it ends with the header of the mission's function. The model writes the body in
one greedy generation, which ends at the first blank line.

The program is never run by Python. Each line is parsed on its own with :mod:`ast` and must
be one of:

- a comment or nothing;
- an action call, ``go_to('the fridge')``, with string literals only: the call read as text
  (``go to the fridge``) must name a decision of S
  (:func:`core.generative.episode.decision_named`);
- an assertion, ``assert CHECK('name')`` or ``assert CHECK('name'), ACTION(...)``, with
  CHECK one of ``at(place)``, ``holding(object)``, ``is_open(container)`` (the robot's
  belief: a container it has not seen counts as not open). ProgPrompt writes
  ``assert(...) else: recovery``, which is not Python; the assertion's message is where
  the recovery action goes here. A check that holds does nothing; one that fails runs the
  recovery action as a step, and without one the step it guards (the next action) is
  refused: recorded and not carried out.

Anything else (another statement, an unknown function or name, a line cut off by the token
limit) is a hallucinated action, and the plan fails there. Actions are carried out as the
world does them (a failed precondition is a no-op with the reason as perception); the plan
ends when the DFA accepts, after H actions, or when the program ends.
"""

from __future__ import annotations

import ast
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from importlib import resources
from string import Template

from core.generative.episode import (
    Episode,
    Failure,
    GenerativeOutcome,
    GenerativeSetup,
    decision_named,
    normalised,
)
from core.scenario.model import (
    Container,
    ContainerStatus,
    Location,
    Scenario,
    SemanticObject,
    Skill,
)
from core.world.decisions import Decision
from core.world.state import SymbolicState
from core.world.symbolic import where_is

STOP = ("\n\n",)
"""A blank line ends the function, as it ends each example."""
TOKENS_PER_ACTION = 16
"""What the token limit allows each of the H actions: an action line with its comment or
assertion."""
_ARGUMENTS = {
    Skill.GO_TO: "<place>",
    Skill.PICK_UP: "<object>",
    Skill.OPEN: "<container>",
    Skill.PUT_DOWN: "",
    Skill.REMAIN_IDLE: "",
}


@dataclass(frozen=True, slots=True)
class Action:
    """A program line that calls an action."""

    decision: Decision


@dataclass(frozen=True, slots=True)
class Assertion:
    """A program line that checks a condition, with the action that recovers from its
    failure (None: the next action is refused)."""

    check: str
    holds: Callable[[SymbolicState], bool]
    recovery: Decision | None


Line = Action | Assertion | None
"""A parsed program line; None is a comment or a blank."""


def prompt(scenario: Scenario, state: SymbolicState, mission: str) -> str:
    """The ProgPrompt prompt for ``mission`` (in English) from ``state``, ending with the
    function's docstring and no line break, so that the blank line that ends the program
    lies wholly in what the model writes (transformers' stop criterion also looks at the
    prompt's last tokens; a server's looks only at the new text)."""
    text = (resources.files("core.generative") / "templates" / "progprompt.txt").read_text(
        encoding="utf-8"
    )

    def values(names: Sequence[str]) -> str:
        return ", ".join(repr(name) for name in names)

    return (
        Template(text)
        .substitute(
            actions=", ".join(f"{s.value} {_ARGUMENTS[s]}".rstrip() for s in scenario.skills),
            places=values([loc.name for loc in scenario.locations]),
            objects=values([obj.name for obj in scenario.objects]),
            containers=values([c.name for c in scenario.containers]),
            environment="\n".join(f"# {where_is(scenario, state, o.id)}" for o in scenario.objects),
            mission=mission.strip(),
        )
        .rstrip("\n")
    )


def parse_line(line: str, scenario: Scenario, decisions: Sequence[Decision]) -> Line:
    """One program line as an action, an assertion or nothing; raises ValueError for a
    line that is none of them (see the module docstring)."""
    text = line.strip()
    if not text or text.startswith("#"):
        return None
    try:
        body = ast.parse(text).body
    except SyntaxError as error:
        raise ValueError(f"not Python: {error.msg}") from None
    if len(body) != 1:
        raise ValueError("not one statement")
    statement = body[0]
    if isinstance(statement, ast.Expr):
        return Action(_action(statement.value, decisions))
    if isinstance(statement, ast.Assert):
        name, argument = _call(statement.test)
        recovery = None if statement.msg is None else _action(statement.msg, decisions)
        return Assertion(f"{name}({argument!r})", _check(scenario, name, argument), recovery)
    raise ValueError("neither an action nor an assertion")


def plan(setup: GenerativeSetup) -> GenerativeOutcome:
    """Run ProgPrompt on ``setup``'s mission: write the program, then carry it out."""
    episode = Episode(setup)
    text = prompt(setup.scenario, setup.executor.state, setup.mission.english)
    program = episode.generate(text, TOKENS_PER_ACTION * episode.horizon, STOP).text
    refused: str | None = None
    for written in program.splitlines():
        try:
            line = parse_line(written, setup.scenario, setup.decisions)
        except ValueError:
            return episode.hallucinated(written)
        if isinstance(line, Assertion) and not line.holds(setup.executor.state):
            if line.recovery is None:
                refused = f"The assertion {line.check} failed; the next step is refused."
                episode.refuse(written, refused)
            elif episode.act(line.recovery, written) is None:
                break
        elif isinstance(line, Action):
            if refused is not None:
                episode.refuse(written, refused)
                refused = None
            elif episode.act(line.decision, written) is None:
                break
    if episode.outcome is not None:
        return episode.outcome
    return episode.end(Failure.WRONG, "The program ended before the mission was accomplished.")


def _call(node: ast.expr) -> tuple[str, str | None]:
    """A call of a plain name with at most one string literal: the name and the string."""
    if (
        not isinstance(node, ast.Call)
        or not isinstance(node.func, ast.Name)
        or node.keywords
        or len(node.args) > 1
        or not all(isinstance(a, ast.Constant) and isinstance(a.value, str) for a in node.args)
    ):
        raise ValueError("not a call of a name with a string")
    strings = [str(a.value) for a in node.args if isinstance(a, ast.Constant)]
    return node.func.id, strings[0] if strings else None


def _action(node: ast.expr, decisions: Sequence[Decision]) -> Decision:
    """The decision an action call names: the call read as text, ``go to the fridge``."""
    name, argument = _call(node)
    if name not in {d.skill.value for d in decisions}:
        raise ValueError(f"{name} is not an action")
    text = name.replace("_", " ") if argument is None else f"{name.replace('_', ' ')} {argument}"
    decision = decision_named(text, decisions)
    if decision is None:
        raise ValueError(f"{text!r} is not an action of the robot")
    return decision


def _check(scenario: Scenario, name: str, argument: str | None) -> Callable[[SymbolicState], bool]:
    """What an assertion's check means on the robot's state."""
    if name == "at":
        place = _named(scenario.locations, argument)
        return lambda state: state.robot == place
    if name == "holding":
        held = _named(scenario.objects, argument)
        return lambda state: state.holding == held
    if name == "is_open":
        container = _named(scenario.containers, argument)
        return lambda state: state.belief(container) is ContainerStatus.OPEN
    raise ValueError(f"{name} is not a check of the robot")


def _named(items: Sequence[Location | SemanticObject | Container], name: str | None) -> str:
    """The id of the item called ``name``, case and spacing aside."""
    for item in items:
        if name is not None and normalised(item.name) == normalised(name):
            return item.id
    raise ValueError(f"{name!r} names nothing of that kind")
