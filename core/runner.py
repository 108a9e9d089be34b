"""Algorithm 1 of the paper, and the whole-mission baselines, as generators of typed events.

HERACLEs: the symbolic planner proposes a sub-task (pi_next, Sigma_unsafe); for T steps the
LLM scores every decision, conformal prediction forms the set C, and the robot acts when C
holds one decision and asks its help provider otherwise. A halt puts pi_next into Sigma_unc
(until another sub-task completes) and a world that blocks the decision puts it there for
good; either way the symbolic planner proposes another sub-task, and none left is a failure.

The baselines (KnowNo with help, SayCan and KnowNo without) get the whole mission in English
and H = T_1 + ... + T_K steps over the K predicates (T x K when all share T); there is no
Sigma_unc, so a halt or a block ends the mission.

With ``Setup.padded`` (the paper's runs) each HERACLEs sub-task runs out its T steps, the
robot idling after the goal; without it ("finish at the goal", the console's default) a
sub-task ends as soon as its predicate is completed and the mission as soon as the DFA
accepts. Calibration must build the same sequences (``core.prompt.walk``).

Every executed step feeds its letter (the predicates it completed) to the DFA, so every
method is graded the same way: the DFA over the executed plan's events reaches acceptance.
A HERACLEs sub-task whose T steps bring the DFA no closer to acceptance ends the mission as
failed, which also bounds its length. The runner has no UI: it yields events and calls its
help provider, which may block (a person), so run it in a worker thread.
"""

from __future__ import annotations

from collections.abc import Generator, Iterator, Mapping, Sequence
from dataclasses import dataclass
from enum import Enum, auto
from typing import Protocol

from core.conformal import Calibration
from core.events import (
    ActionBlocked,
    ActionExecuted,
    DfaTransition,
    Event,
    HelpAnswered,
    HelpReason,
    HelpRequested,
    MissionEnded,
    PredictionSetFormed,
    PromptBuilt,
    Scored,
    SubtaskAssigned,
    UncChanged,
    UncReason,
)
from core.grounding import GroundedMission
from core.help import HelpProvider, HelpRequest
from core.llm.backend import ScoringBackend, ScoringSession
from core.ltl.planner import SubTask, SymbolicPlanner
from core.scenario.model import Goal
from core.set_rules import CONFORMAL, SetRule
from core.world.decisions import Decision
from core.world.executor import Executor
from core.world.outcome import Blocked
from core.world.state import SymbolicState
from core.world.symbolic import events as completed_predicates


class Prompter(Protocol):
    """Builds prompts and their growth, l(t+k+1) = l(t+k) + s + p."""

    def subtask_prompt(self, state: SymbolicState, task: str, forbidden: Sequence[str]) -> str:
        """The prompt l(t) when a sub-task starts (its text, Sigma_unsafe's texts)."""
        ...

    def mission_prompt(self, state: SymbolicState, mission: str) -> str:
        """The prompt for the whole-mission baselines."""
        ...

    def step_text(
        self,
        k: int,
        decision: Decision,
        perception: str,
        before: SymbolicState,
        after: SymbolicState,
        *,
        goal: Goal | None,
    ) -> str:
        """What step ``k`` appends: the decision taken, then the perception feedback (and,
        for a sub-task, what is left of its ``goal``)."""
        ...


@dataclass(frozen=True, slots=True)
class Setup:
    """Everything a run needs. ``calibration`` None means no conformal prediction: the set
    is the top-scored decision alone and the robot never asks."""

    mission: GroundedMission
    options: Sequence[Decision]
    option_texts: Sequence[str]
    """What is scored for each decision (its text as the prompt continues it)."""
    executor: Executor
    prompter: Prompter
    scorer: ScoringBackend
    helper: HelpProvider
    calibration: Calibration | None
    padded: bool = True
    """The paper's sub-tasks: T steps each, idling after the goal; False ends a sub-task
    at its goal and the mission when the DFA accepts."""
    sets: SetRule = CONFORMAL
    """The planner's rule for the prediction set of each step (:mod:`core.set_rules`);
    the conformal planners' by default."""


class _Stop(Enum):
    """How a stretch of steps ended."""

    FINISHED = auto()
    HALTED = auto()
    BLOCKED = auto()
    DEAD = auto()


class Run:
    """One mission run over the shared step loop; a planner (:mod:`core.planners`) iterates
    one of its loops, :meth:`heracles` or :meth:`whole_mission`, for the run's events."""

    def __init__(self, setup: Setup) -> None:
        self.setup = setup
        self.planner = SymbolicPlanner(setup.mission.dfa)
        self.dfa_state = setup.mission.dfa.initial
        self.unc: dict[str, UncReason] = {}
        self.t = 0
        self.help_requests = 0

    def heracles(self) -> Iterator[Event]:
        """Algorithm 1: sub-task by sub-task until the DFA accepts or nothing is left."""
        mission = self.setup.mission
        while not mission.dfa.is_accepting(self.dfa_state):
            subtask = self._plan(self.dfa_state)
            if subtask.next is None or subtask.distance is None:
                yield self._end(False, _no_subtask_reason(self.unc))
                return
            target = subtask.next
            yield SubtaskAssigned(
                self.t,
                target,
                mission.predicates[target].text,
                subtask.unsafe,
                subtask.candidates,
                self.dfa_state,
                subtask.distance,
            )
            start = self.dfa_state
            prompt = self.setup.prompter.subtask_prompt(
                self.setup.executor.state,
                mission.predicates[target].text,
                [mission.predicates[a].text for a in sorted(subtask.unsafe)],
            )
            stop = yield from self._steps(prompt, mission.horizons[target], subtask)
            if stop is _Stop.DEAD:
                return
            if stop is not _Stop.FINISHED:
                reason = UncReason.HALT if stop is _Stop.HALTED else UncReason.BLOCKED
                if self.unc.get(target) not in (reason, UncReason.BLOCKED):
                    self.unc[target] = reason
                    yield UncChanged(self.t, target, reason, True)
                continue
            for atom, why in list(self.unc.items()):
                if why is UncReason.HALT:
                    del self.unc[atom]
                    yield UncChanged(self.t, atom, UncReason.HALT, False)
            if not mission.dfa.is_accepting(self.dfa_state) and not self._closer(start):
                yield self._end(
                    False,
                    f"Sub-task {target} was not accomplished in {mission.horizons[target]} steps.",
                )
                return
        yield self._end(True, "The DFA accepted: the mission is accomplished.")

    def whole_mission(self) -> Iterator[Event]:
        """The baselines: the whole mission in one prompt, H = sum of T_n steps, no Sigma_unc."""
        mission = self.setup.mission
        horizon = sum(mission.horizons[atom] for atom in mission.dfa.aps)
        prompt = self.setup.prompter.mission_prompt(self.setup.executor.state, mission.english)
        stop = yield from self._steps(prompt, horizon, None)
        if stop is _Stop.DEAD:
            return
        if stop is not _Stop.FINISHED:
            yield self._end(False, f"The mission was {stop.name.lower()} and cannot go on.")
        elif mission.dfa.is_accepting(self.dfa_state):
            yield self._end(True, "The DFA accepted: the mission is accomplished.")
        else:
            yield self._end(False, f"The mission was not accomplished in {horizon} steps.")

    def _steps(
        self, prompt: str, horizon: int, subtask: SubTask | None
    ) -> Generator[Event, None, _Stop]:
        """Up to ``horizon`` decisions on one growing prompt; returns how it stopped."""
        session = self.setup.scorer.open_session(prompt)
        target = None if subtask is None else subtask.next
        goal = None if target is None else self.setup.mission.predicates[target].goal
        completed = False
        for k in range(horizon):
            choice = yield from self._decide(session, k, subtask, horizon - k, completed)
            if choice is None:
                return _Stop.HALTED
            decision = self.setup.options[choice]
            before = self.setup.executor.state
            outcome = self.setup.executor.execute(decision)
            if isinstance(outcome, Blocked):
                yield ActionBlocked(self.t, k, choice, decision.text, outcome.reason)
                return _Stop.BLOCKED
            letter = completed_predicates(self.setup.mission.predicates, before, outcome.state)
            completed = completed or (subtask is not None and subtask.next in letter)
            self.t += 1
            yield ActionExecuted(self.t, k, choice, decision.text, outcome.perception, letter)
            following = self.setup.mission.dfa.step(self.dfa_state, letter)
            yield DfaTransition(self.t, self.dfa_state, following, letter)
            self.dfa_state = following
            if self.planner.plan(following).distance is None:
                done = ", ".join(sorted(letter))
                yield self._end(False, f"Completing {done} made the mission impossible.")
                return _Stop.DEAD
            finishes = subtask is None or not self.setup.padded
            if finishes and (completed or self.setup.mission.dfa.is_accepting(following)):
                return _Stop.FINISHED
            if k + 1 < horizon:
                session.extend(
                    self.setup.prompter.step_text(
                        k, decision, outcome.perception, before, outcome.state, goal=goal
                    )
                )
        return _Stop.FINISHED

    def _decide(
        self,
        session: ScoringSession,
        k: int,
        subtask: SubTask | None,
        remaining: int,
        completed: bool,
    ) -> Generator[Event, None, int | None]:
        """Score, form the prediction set, ask for help if needed; the decision or None."""
        setup = self.setup
        yield PromptBuilt(self.t, k, session.text)
        score = session.score(setup.option_texts)
        yield Scored(
            self.t,
            k,
            tuple(d.text for d in setup.options),
            score.probabilities,
            score.logprobs,
            score.model,
            score.mode,
            score.seconds,
        )
        formed = setup.sets.form(score, setup.calibration)
        members = formed.members
        yield PredictionSetFormed(self.t, k, members, formed.threshold)
        if len(members) == 1:
            return members[0]
        self.help_requests += 1
        reason = HelpReason.EMPTY if not members else HelpReason.AMBIGUOUS
        yield HelpRequested(self.t, k, reason, members)
        # Whole-mission baselines have no sub-task; their helper judges by the next one the
        # symbolic planner would pick, which is what the mission's ground truth does next.
        current = subtask if subtask is not None else self.planner.plan(self.dfa_state)
        target = current.next or ""
        answer = setup.helper.answer(
            HelpRequest(
                subtask=target,
                subtask_text=setup.mission.predicates[target].text if target else "",
                unsafe=current.unsafe,
                k=k,
                options=tuple(d.text for d in setup.options),
                probabilities=score.probabilities,
                members=members,
                reason=reason,
                state=setup.executor.state,
                remaining_steps=remaining,
                completed=completed,
                halt_ends_mission=subtask is None or self._halt_ends_mission(target),
            )
        )
        yield HelpAnswered(self.t, k, answer.decision, answer.who, answer.seconds)
        return answer.decision

    def _plan(self, state: str, halted: frozenset[str] = frozenset()) -> SubTask:
        """The planner's answer avoiding Sigma_unc (and ``halted``) now, and blocked
        sub-tasks for good."""
        blocked = frozenset(a for a, why in self.unc.items() if why is UncReason.BLOCKED)
        return self.planner.plan(state, frozenset(self.unc) | halted, impossible=blocked)

    def _halt_ends_mission(self, target: str) -> bool:
        """Whether halting ``target`` now would leave the planner no sub-task to propose."""
        return self._plan(self.dfa_state, frozenset({target})).next is None

    def _closer(self, before: str) -> bool:
        """Whether the DFA is now strictly nearer acceptance than at ``before``."""
        now, then = self._plan(self.dfa_state).distance, self._plan(before).distance
        return now is not None and (then is None or now < then)

    def _end(self, success: bool, reason: str) -> MissionEnded:
        return MissionEnded(self.t, success, self.t, self.help_requests, reason)


def _no_subtask_reason(unc: Mapping[str, UncReason]) -> str:
    if not unc:
        return "No sub-task can make progress: the mission cannot be accomplished."
    listed = ", ".join(f"{atom} ({why.value})" for atom, why in sorted(unc.items()))
    return f"No sub-task is left to try; Sigma_unc holds {listed}."
