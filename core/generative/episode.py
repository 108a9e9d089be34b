"""What the generative planners share: the setup, one mission's steps, and how it ended.

A generative plan is carried out step by step on an :class:`~core.world.executor.Executor`,
as the runner carries out SayCan's: a decision whose preconditions fail is a no-op with the
reason as perception, every step feeds the predicates it completed to the mission's DFA,
and the mission ends when the DFA accepts (success), when a step makes acceptance
impossible, when H = T_1 + ... + T_K actions have been taken, or when the world blocks an
action. What the model writes is mapped to a decision of S only by :func:`decision_named`;
anything else is a hallucinated action, and the plan fails there, as in the paper.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from enum import StrEnum

from core.grounding import GroundedMission
from core.llm.backend import ScoringBackend
from core.llm.generation import Generation
from core.ltl.planner import SymbolicPlanner
from core.prompt.builder import PromptBuilder
from core.scenario.model import Scenario
from core.world.decisions import Decision
from core.world.executor import Executor
from core.world.outcome import Blocked, Done
from core.world.state import SymbolicState
from core.world.symbolic import events


@dataclass(frozen=True, slots=True)
class GenerativeSetup:
    """Everything a generative planner needs for one mission."""

    scenario: Scenario
    mission: GroundedMission
    decisions: Sequence[Decision]
    """The decision set S the written actions must name."""
    executor: Executor
    builder: PromptBuilder
    """The shared prompt parts (CMAS writes after them; ProgPrompt has its own prompt)."""
    backend: ScoringBackend
    """Loaded, or loading itself on first use (a cached back end)."""


class Failure(StrEnum):
    """Why a generative plan failed."""

    HALLUCINATED = "hallucinated"
    """The model wrote something that is not an action of S."""
    WRONG = "wrong"
    """Every action was one of S, but they did not accomplish the mission."""
    BLOCKED = "blocked"
    """The world's geometry prevented an action."""


@dataclass(frozen=True, slots=True)
class Step:
    """One line of a plan: what the model wrote, the action taken (None when none was), and
    what the robot perceived or why nothing was done."""

    written: str
    action: str | None
    perception: str


@dataclass(frozen=True, slots=True)
class GenerativeOutcome:
    """How one generative plan ended."""

    success: bool
    failure: Failure | None
    reason: str
    actions: int
    """Actions executed (at most H)."""
    steps: tuple[Step, ...]
    seconds: float
    """The model's time for this plan's generations (as measured when each was computed)."""
    generations: int


def normalised(text: str) -> str:
    """``text`` in lower case with its runs of spaces made one and its ends stripped."""
    return " ".join(text.split()).lower()


def decision_named(text: str, decisions: Sequence[Decision]) -> Decision | None:
    """The decision whose text ``text`` is, case and spacing aside, with at most one full stop
    after it; None for anything else (a near miss such as "go to fridge" included)."""
    wanted = normalised(text)
    wanted = wanted[:-1].rstrip() if wanted.endswith(".") else wanted
    for decision in decisions:
        if normalised(decision.text) == wanted:
            return decision
    return None


class Episode:
    """One mission's run under a generative planner: its steps, its DFA state, its end."""

    def __init__(self, setup: GenerativeSetup) -> None:
        self.setup = setup
        mission = setup.mission
        self.horizon = sum(mission.horizons[atom] for atom in mission.dfa.aps)
        """H = T_1 + ... + T_K over the mission's predicates, the whole-mission baselines'."""
        self._planner = SymbolicPlanner(mission.dfa)
        self._dfa_state = mission.dfa.initial
        self._steps: list[Step] = []
        self._actions = 0
        self._seconds = 0.0
        self._generations = 0
        self.outcome: GenerativeOutcome | None = None
        """Set when the mission has ended."""

    def generate(self, prompt: str, max_tokens: int, stop: Sequence[str]) -> Generation:
        """The back end's greedy continuation of ``prompt``, its time added to the plan's."""
        generation = self.setup.backend.generate(prompt, max_tokens=max_tokens, stop=stop)
        self._seconds += generation.seconds
        self._generations += 1
        return generation

    def act(self, decision: Decision, written: str) -> tuple[SymbolicState, Done] | None:
        """Carry ``decision`` out; the state before and what happened, or None when the
        mission ended with it."""
        executor = self.setup.executor
        before = executor.state
        outcome = executor.execute(decision)
        if isinstance(outcome, Blocked):
            self._steps.append(Step(written, decision.text, outcome.reason))
            self.end(Failure.BLOCKED, f"The world blocked {decision.text!r}: {outcome.reason}")
            return None
        self._actions += 1
        self._steps.append(Step(written, decision.text, outcome.perception))
        mission = self.setup.mission
        letter = events(mission.predicates, before, outcome.state)
        self._dfa_state = mission.dfa.step(self._dfa_state, letter)
        if mission.dfa.is_accepting(self._dfa_state):
            self.end(None, "The DFA accepted: the mission is accomplished.")
        elif self._planner.plan(self._dfa_state).distance is None:
            done = ", ".join(sorted(letter))
            self.end(Failure.WRONG, f"Completing {done} made the mission impossible.")
        elif self._actions == self.horizon:
            self.end(Failure.WRONG, f"The mission was not accomplished in {self.horizon} steps.")
        else:
            return before, outcome
        return None

    def refuse(self, written: str, why: str) -> None:
        """Record a line that led to no action (a failed assertion's refused step)."""
        self._steps.append(Step(written, None, why))

    def hallucinated(self, written: str) -> GenerativeOutcome:
        """End the mission at a text that names no action of S."""
        self._steps.append(Step(written, None, "Not an action of the robot."))
        return self.end(Failure.HALLUCINATED, f"{written.strip()!r} is not an action of the robot.")

    def end(self, failure: Failure | None, reason: str) -> GenerativeOutcome:
        """Close the episode: a success when ``failure`` is None."""
        self.outcome = GenerativeOutcome(
            success=failure is None,
            failure=failure,
            reason=reason,
            actions=self._actions,
            steps=tuple(self._steps),
            seconds=self._seconds,
            generations=self._generations,
        )
        return self.outcome
