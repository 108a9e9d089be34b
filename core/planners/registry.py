"""The planner registry: each planner is one object that carries its algorithm and its look.

A planner module builds one spec, which :mod:`core.planners` registers (:func:`register`);
nothing else in the program lists planners by name. A scoring planner
(:class:`ScoringPlanner`) scores the decisions of S at every step of the runner's shared
step loop (:class:`core.runner.Run`): it names the loop it runs, the prompt style its
scores and calibration use, its prediction-set rule (:mod:`core.set_rules`) and whether it
asks for help. A generative planner (:class:`GenerativePlanner`) writes its actions as new
tokens instead (:mod:`core.generative`), so it has no set and no help: it is one function
from a mission's set-up to how the mission ended, and only the paper benchmark runs it.
Both carry how tables and figures show them (:class:`Look`).

Naming a planner must stay cheap (the command line offers the names in its help, which loads
no model stack), so this module and the planner modules import the runner and the generative
planners only for their types; the generative planners' code is imported when one runs.
"""

from __future__ import annotations

from collections.abc import Callable, Iterator, Mapping
from dataclasses import dataclass
from types import MappingProxyType
from typing import TYPE_CHECKING, TypeVar

from core.errors import UserError
from core.prompt.style import PromptStyle
from core.set_rules import SetRule

if TYPE_CHECKING:
    from core.events import Event
    from core.generative.episode import GenerativeOutcome, GenerativeSetup
    from core.runner import Run


@dataclass(frozen=True, slots=True)
class Look:
    """How tables, figures and the console show a planner (or one of its variants)."""

    label: str
    colour: str
    """A matplotlib colour of its lines and bars."""
    hatch: str | None = None
    """A bar hatch that tells it from a variant of the same colour."""


@dataclass(frozen=True, slots=True)
class WithoutHelp:
    """The planner in the paper's table without help: its name in the record and its look."""

    key: str
    look: Look
    sets: bool
    """Whether it still forms prediction sets there (at the benchmark's level; nobody answers,
    so it takes its top-scored decision), or runs without a calibration."""


@dataclass(frozen=True, slots=True)
class ScoringPlanner:
    """A planner that scores every decision of S at each step of the shared step loop."""

    name: str
    """What ``--planner``, the run configuration and the session log call it."""
    look: Look
    prompts: PromptStyle
    """The prompt style its scores and its calibration use; it must be the style :attr:`loop`
    prompts in."""
    loop: Callable[[Run], Iterator[Event]]
    """Its algorithm over the runner's shared steps, e.g. ``Run.heracles`` (Algorithm 1)."""
    sets: SetRule
    asks: bool
    """Its help rule: True, it asks its help provider whenever the set is not one decision;
    False, nobody is asked whatever the help policy (the top-scored decision is taken)."""
    without_help: WithoutHelp

    @property
    def conformal(self) -> bool:
        """Whether its sets come from a calibration, which a run then needs."""
        return self.sets.calibrated

    @property
    def subtask_prompts(self) -> bool:
        """Whether it prompts sub-task by sub-task (so a run has sub-tasks, Sigma_unsafe and
        Sigma_unc to show)."""
        return self.prompts == PromptStyle.SUBTASKS

    def events(self, run: Run) -> Iterator[Event]:
        """The run's events under this planner."""
        return self.loop(run)


@dataclass(frozen=True, slots=True)
class GenerativePlanner:
    """A planner whose model writes its actions (:mod:`core.generative`), run without help."""

    name: str
    look: Look
    plan: Callable[[GenerativeSetup], GenerativeOutcome]


Spec = TypeVar("Spec", ScoringPlanner, GenerativePlanner)

_SCORING: dict[str, ScoringPlanner] = {}
_GENERATIVE: dict[str, GenerativePlanner] = {}

PLANNERS: Mapping[str, ScoringPlanner] = MappingProxyType(_SCORING)
"""The scoring planners by name, in the order they were registered."""
GENERATIVE: Mapping[str, GenerativePlanner] = MappingProxyType(_GENERATIVE)
"""The generative planners by name, in the order they were registered."""


def register(spec: Spec) -> Spec:
    """Add ``spec`` to the registry and return it; a name can be registered once."""
    if spec.name in _SCORING or spec.name in _GENERATIVE:
        raise ValueError(f"a planner called {spec.name!r} is registered already")
    if isinstance(spec, ScoringPlanner):
        _SCORING[spec.name] = spec
    else:
        _GENERATIVE[spec.name] = spec
    return spec


def planner(name: str) -> ScoringPlanner:
    """The scoring planner called ``name``."""
    found = _SCORING.get(name)
    if found is None:
        raise UserError(
            f"There is no planner called {name!r}; choose one of {', '.join(_SCORING)}."
        )
    return found


def calibrated_in(style: PromptStyle) -> ScoringPlanner:
    """The first registered planner whose sets come from a calibration scored in prompt style
    ``style``: the planner a calibration file's method (its prompt style) stands for."""
    found = next((s for s in _SCORING.values() if s.conformal and s.prompts == style), None)
    if found is None:
        raise UserError(
            f"No registered planner calibrates with {style.value!r} prompts; the calibration "
            "was made by a planner this heracles does not have."
        )
    return found


def look(key: str) -> Look:
    """How the benchmark's record key ``key`` is shown: a planner's name (with help, or a
    generative planner) or a planner's name in the table without help."""
    looks = {s.without_help.key: s.without_help.look for s in _SCORING.values()}
    looks.update({s.name: s.look for s in _SCORING.values()})
    looks.update({s.name: s.look for s in _GENERATIVE.values()})
    if key not in looks:
        raise KeyError(f"{key!r} names no registered planner")
    return looks[key]
