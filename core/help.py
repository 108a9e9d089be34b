"""Help providers: who answers when the prediction set is not a single decision.

The runner hands a :class:`HelpRequest` to a provider and waits for a :class:`HelpAnswer`:
a decision (from the set, or any decision for a provider that sees them all), or a halt.
Providers:

- :class:`OracleHelp`, the paper's evaluation user: knows the ground truth, picks it when
  it is in the set, halts otherwise;
- :class:`ExpertHelp`, an operator who knows the answer: the oracle's ground truth over
  every decision, so it also answers from an empty set or outside a set that misses it;
- :class:`NoHelp`: never helps, the robot takes its top-scored decision;
- :class:`ReplayHelp`: answers from a recorded session, in order;
- the operator, a person at a terminal or in the TUI, lives in ``heracles_tui`` since it
  needs a user interface; it implements the same :class:`HelpProvider`.
"""

from __future__ import annotations

import time
from abc import ABC, abstractmethod
from collections.abc import Iterable, Sequence
from dataclasses import dataclass

from core.errors import UserError
from core.events import HelpReason
from core.scenario.model import Predicate, Scenario
from core.truth.alternatives import first_decisions
from core.world.decisions import Decision, idle
from core.world.state import SymbolicState


@dataclass(frozen=True, slots=True)
class HelpRequest:
    """What the robot asks: the sub-task, the step, every decision's score and the set."""

    subtask: str
    subtask_text: str
    unsafe: frozenset[str]
    k: int
    options: tuple[str, ...]
    probabilities: tuple[float, ...]
    members: tuple[int, ...]
    reason: HelpReason
    state: SymbolicState
    remaining_steps: int
    completed: bool
    """Whether the sub-task's predicate already became true in this sub-task's steps."""
    halt_ends_mission: bool = False
    """Whether a halt would leave no sub-task to try (or the planner has no Sigma_unc), so
    that halting fails the mission; an operator should be asked to confirm it."""


@dataclass(frozen=True, slots=True)
class HelpAnswer:
    """A decision index from the set, or ``None`` to halt; who answered and how fast."""

    decision: int | None
    who: str
    seconds: float

    @property
    def halted(self) -> bool:
        """Whether the answer is a halt."""
        return self.decision is None


class HelpProvider(ABC):
    """Answers help requests. Called from the runner's thread; may block (a person)."""

    name: str
    """Recorded as ``who`` in every answer."""

    @abstractmethod
    def answer(self, request: HelpRequest) -> HelpAnswer:
        """Pick one of ``request.members`` or halt."""


class NoHelp(HelpProvider):
    """Never helps: the top-scored decision is taken, also from an empty set."""

    name = "none"

    def answer(self, request: HelpRequest) -> HelpAnswer:
        """The highest-scoring decision of all."""
        probabilities = request.probabilities
        best = max(range(len(probabilities)), key=lambda i: (probabilities[i], -i))
        return HelpAnswer(best, self.name, 0.0)


class OracleHelp(HelpProvider):
    """The paper's evaluation user: picks a correct decision when the set holds one.

    A decision is correct when it starts a shortest plan that completes the sub-task
    within the steps left, avoiding Sigma_unsafe, from the current state (with several
    shortest plans, any of their first decisions is correct: the paper's "multiple feasible
    plans" appendix). Once the sub-task is complete, "remain idle" (the ground truth's
    padding) is correct.
    """

    name = "oracle"

    def __init__(
        self,
        scenario: Scenario,
        predicates: dict[str, Predicate],
        options: Sequence[Decision],
        unreachable: frozenset[str],
    ) -> None:
        self._scenario = scenario
        self._predicates = predicates
        self._options = tuple(options)
        self._unreachable = unreachable

    def correct(self, request: HelpRequest) -> frozenset[int]:
        """Indices of the decisions the oracle considers right for this request."""
        if request.completed:
            return frozenset(i for i, d in enumerate(self._options) if d == idle(self._scenario))
        firsts = first_decisions(
            self._scenario,
            self._predicates,
            request.state,
            request.subtask,
            request.unsafe,
            unreachable=self._unreachable,
            steps_left=request.remaining_steps,
        )
        return frozenset(i for i, d in enumerate(self._options) if d in firsts)

    def answer(self, request: HelpRequest) -> HelpAnswer:
        """The decision :meth:`choose` makes among the correct ones, or a halt."""
        start = time.perf_counter()
        chosen = self.choose(request, self.correct(request))
        return HelpAnswer(chosen, self.name, time.perf_counter() - start)

    def choose(self, request: HelpRequest, correct: frozenset[int]) -> int | None:
        """The first correct decision in the set; None (a halt) when the set holds none."""
        return next((i for i in request.members if i in correct), None)


class ExpertHelp(OracleHelp):
    """An operator who knows the answer and sees every decision, as a person at the console.

    Judges decisions as :class:`OracleHelp` does, and answers as it does when the set holds
    a correct decision; otherwise (an empty set, or one that misses the truth) it picks the
    correct decision the model scored highest, wherever it is. It halts only when no
    decision at all is correct: the sub-task is infeasible on the true map, or too few
    steps are left for it.
    """

    name = "expert"

    def choose(self, request: HelpRequest, correct: frozenset[int]) -> int | None:
        """The oracle's choice from the set, else the best-scored correct decision of all."""
        inside = super().choose(request, correct)
        if inside is not None or not correct:
            return inside
        return max(sorted(correct), key=lambda i: request.probabilities[i])


class ReplayHelp(HelpProvider):
    """Answers from a session log's recorded help answers, in the order they were given.

    With ``then``, a request past the last recorded answer goes to that provider: a resumed
    run replays the answers it logged, then asks for help live.
    """

    name = "replay"

    def __init__(self, answers: Iterable[HelpAnswer], then: HelpProvider | None = None) -> None:
        self._answers = list(answers)
        self._next = 0
        self._then = then

    def answer(self, request: HelpRequest) -> HelpAnswer:
        """The next recorded answer; it must fit the request: a decision of the set, or any
        decision for an empty set or from :class:`ExpertHelp`, who sees every decision."""
        if self._next >= len(self._answers):
            if self._then is not None:
                return self._then.answer(request)
            raise UserError(
                "The session log has no more recorded help answers, but the run asked for "
                f"help again (sub-task {request.subtask}, step {request.k}); the log does not "
                "match this run. Check the scenario, model and calibration it was made with."
            )
        recorded = self._answers[self._next]
        self._next += 1
        if (
            recorded.decision is not None
            and request.members
            and recorded.who != ExpertHelp.name
            and (recorded.decision not in request.members)
        ):
            raise UserError(
                f"The recorded help answer (decision {recorded.decision}) is not in this run's "
                f"prediction set {list(request.members)} (sub-task {request.subtask}, step "
                f"{request.k}); the log does not match this run."
            )
        return recorded
