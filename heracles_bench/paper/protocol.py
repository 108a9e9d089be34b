"""The paper's protocol on one scenario: draw validation scenarios, score, run, memoise.

Validation scenarios are drawn per difficulty with their own seed (2000 by default; seed 0
is the calibration default, 1000 the accuracy benchmark's and 7000 the prompt tuning's).
Each scenario's ground-truth plan is scored once per prompt style (sub-task prompts for
HERACLEs, the whole mission for KnowNo); the minimum over its steps gives its
non-conformity score, and the scenarios' scores are the calibration pool
(:func:`heracles_bench.paper.rates.calibration_subsets`).

A run with the oracle user (or the operator who knows the answer, :class:`ExpertHelp`)
depends on its calibration only through q_bar, so runs are memoised on (scenario, planner,
q_bar, help policy); with the score cache the repeated runs are cheap arithmetic on the
symbolic executor. The helpers' ground-truth searches are memoised too.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable, Mapping, Sequence
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass, replace
from typing import Any, Literal

from core.calibration import ground_truth_scores
from core.choices import HelpPolicy
from core.conformal import Calibration, sequence_nonconformity
from core.errors import UserError
from core.events import Event, MissionEnded, PromptBuilt, Scored, UncChanged
from core.grounding import Grounding, ground_mission, ground_scenario
from core.help import ExpertHelp, HelpProvider, HelpRequest, NoHelp, OracleHelp
from core.llm.backend import ScoringBackend
from core.planners import PLANNERS
from core.planners import planner as planner_spec
from core.prompt.builder import PromptBuilder, load_templates
from core.prompt.style import PromptStyle
from core.runner import Run, Setup
from core.scenario.model import Mission, Scenario
from core.session import RunConfig, build_setup
from core.truth.distributions import draw
from core.truth.executor import SymbolicExecutor
from core.truth.ground_truth import mission_truth
from core.truth.reachability import unreachable_locations
from heracles_bench.paper.rates import Outcome

DIFFICULTIES = ("easy", "medium", "hard")
METHODS: tuple[PromptStyle, ...] = tuple(
    dict.fromkeys(s.prompts for s in PLANNERS.values() if s.conformal)
)
"""The prompt styles of the planners with prediction sets, whose cases are scored."""

Progress = Callable[[int, int], None]
"""Called with (done, total) as work advances."""

Knowing = Literal[HelpPolicy.ORACLE, HelpPolicy.EXPERT]
"""The help policies the runs with help use: both know the ground truth."""


@dataclass(frozen=True, slots=True)
class Case:
    """One validation scenario: its mission, difficulty and non-conformity per method."""

    mission: Mission
    difficulty: str
    nonconformity: Mapping[PromptStyle, float]


def kitchen_missions(
    scenario: Scenario, counts: Mapping[str, int], seed: int
) -> list[tuple[str, Mission]]:
    """``counts[d]`` unique-plan missions of each difficulty ``d``, drawn with ``seed``."""
    return [
        (difficulty, d.sample.mission)
        for difficulty in DIFFICULTIES
        for d in draw(scenario, difficulty, seed, counts.get(difficulty, 0), unique_only=True)
    ]


def feasible_missions(scenario: Scenario, n: int, seed: int) -> list[tuple[str, Mission]]:
    """``n`` missions of the paper's mix whose ground truth completes them on the true map.

    For a scenario with unknown obstacles: several sub-task sequences are allowed (the
    paper's city experiment), so a blocked sub-task may have an alternative.
    """
    unreachable = unreachable_locations(scenario)
    kept: list[tuple[str, Mission]] = []
    batch = 0
    while len(kept) < n:
        for d in draw(scenario, "paper", seed + batch, 50):
            truth = mission_truth(scenario, d.sample.mission, unreachable=unreachable)
            if truth.accepted and len(kept) < n:
                kept.append((d.sample.category.value, d.sample.mission))
        batch += 1
        if batch > 20 and len(kept) < n:
            raise UserError(
                f"Only {len(kept)} of {50 * batch} missions drawn over {scenario.name!r} can be "
                f"completed on its true map, fewer than the {n} asked for; ask for fewer."
            )
    return kept


class _MemoOracle(OracleHelp):
    """The oracle user with its ground-truth searches remembered across runs."""

    def __init__(self, *args: Any, **kwargs: Any) -> None:
        super().__init__(*args, **kwargs)
        self._known: dict[tuple[object, ...], frozenset[int]] = {}

    def correct(self, request: HelpRequest) -> frozenset[int]:
        key = (
            request.state,
            request.subtask,
            request.unsafe,
            request.remaining_steps,
            request.completed,
        )
        if key not in self._known:
            self._known[key] = super().correct(request)
        return self._known[key]


class _MemoExpert(_MemoOracle, ExpertHelp):
    """The operator who knows the answer, with its ground-truth searches remembered."""


def outcome_of(events: Iterable[Event]) -> Outcome:
    """Count a run's decisions, help requests and model time, and whether it succeeded."""
    decisions_made, seconds, set_aside = 0, 0.0, False
    for event in events:
        if isinstance(event, Scored):
            decisions_made += 1
            seconds += event.seconds
        elif isinstance(event, UncChanged) and event.added:
            set_aside = True
        elif isinstance(event, MissionEnded):
            return Outcome(event.success, decisions_made, event.help_requests, seconds, set_aside)
    raise AssertionError("every run ends with MissionEnded")


class Bench:
    """Runs missions of one scenario with one scorer, remembering what it computed."""

    def __init__(
        self, scenario: Scenario, scorer: ScoringBackend, *, padded: bool = True, workers: int = 1
    ) -> None:
        self.scenario = scenario
        self.scorer = scorer
        self.padded = padded
        """HERACLEs sub-tasks of T steps each (the paper's), or finished at their goal."""
        self.workers = workers
        """Missions whose ground truth is scored at once, in threads: for a server back end,
        whose work is done on the server; the cases come back in mission order."""
        self.grounded = ground_scenario(scenario)
        """The scenario's decisions and unreachable places, shared by every run."""
        self.builder = PromptBuilder(
            scenario, self.grounded.decisions, load_templates(scorer.templates)
        )
        self._setups: dict[tuple[str, str], Setup] = {}
        self._oracles: dict[tuple[str, Knowing], _MemoOracle] = {}
        self._runs: dict[tuple[str, str, float, Knowing], Outcome] = {}
        self.seconds: dict[str, float] = {}
        """The model time of each distinct prompt's score in the runs, for the runtime table."""

    def case(self, difficulty: str, mission: Mission, methods: Sequence[PromptStyle]) -> Case:
        """Score the mission's ground truth in each method's prompt style."""
        nonconformity = {
            method: sequence_nonconformity(
                ground_truth_scores(
                    self.scenario,
                    mission,
                    self.scorer,
                    self.builder,
                    method=method,
                    padded=self.padded,
                )
            )
            for method in methods
        }
        return Case(mission, difficulty, nonconformity)

    def cases(
        self,
        missions: Sequence[tuple[str, Mission]],
        methods: Sequence[PromptStyle] = METHODS,
        progress: Progress | None = None,
    ) -> list[Case]:
        """:meth:`case` for every mission, reporting progress; :attr:`workers` at once."""
        found = []
        with ThreadPoolExecutor(self.workers, thread_name_prefix="bench") as pool:
            todo = pool.map(lambda m: self.case(m[0], m[1], methods), missions)
            for done, case in enumerate(todo):
                found.append(case)
                if progress is not None:
                    progress(done + 1, len(missions))
        return found

    def with_help(
        self,
        mission: Mission,
        planner: str,
        q_bar: float,
        policy: Knowing = HelpPolicy.ORACLE,
    ) -> Outcome:
        """The run at threshold ``q_bar`` (memoised), helped by the oracle user or, with
        ``policy`` expert, by the operator who knows the answer.

        The runner reads only q_bar from a calibration, so the one built here carries no
        scores and no level; the caller's draw decided q_bar.
        """
        key = (mission.id, planner, q_bar, policy)
        if key not in self._runs:
            calibration = Calibration(alpha=0.0, nonconformity=(), q_bar=q_bar)
            helper = self._oracle(mission, policy)
            self._runs[key] = self.run(mission, planner, calibration, helper)
        return self._runs[key]

    def without_help(
        self, mission: Mission, planner: str, calibration: Calibration | None
    ) -> Outcome:
        """The run where nobody helps: the robot takes its top-scored decision."""
        return self.run(mission, planner, calibration, NoHelp())

    def run(
        self,
        mission: Mission,
        planner: str,
        calibration: Calibration | None,
        helper: HelpProvider,
    ) -> Outcome:
        """One run of ``planner`` on ``mission`` on the symbolic executor."""
        setup = replace(
            self._setup(mission, planner),
            executor=SymbolicExecutor(self.scenario, unreachable=self.grounded.unreachable),
            helper=helper,
            calibration=calibration,
        )
        events = list(planner_spec(planner).events(Run(setup)))
        prompts = [e.prompt for e in events if isinstance(e, PromptBuilt)]
        scores = [e.seconds for e in events if isinstance(e, Scored)]
        self.seconds.update(zip(prompts, scores, strict=True))
        return outcome_of(events)

    def _setup(self, mission: Mission, planner: str) -> Setup:
        key = (mission.id, planner)
        if key not in self._setups:
            config = RunConfig(self.scenario, mission, planner=planner, padded=self.padded)
            grounding = Grounding(
                self.grounded, ground_mission(self.scenario, mission.formula, mission.predicates)
            )
            setup = build_setup(config, self.scorer, NoHelp(), None, grounding=grounding)
            self._setups[key] = replace(setup, prompter=self.builder)
        return self._setups[key]

    def _oracle(self, mission: Mission, policy: Knowing) -> _MemoOracle:
        """The mission's memoising helper of ``policy``: oracle or expert."""
        key = (mission.id, policy)
        if key not in self._oracles:
            knowing = _MemoExpert if policy is HelpPolicy.EXPERT else _MemoOracle
            self._oracles[key] = knowing(
                self.scenario,
                dict(mission.predicates),
                self.grounded.decisions,
                self.grounded.unreachable,
            )
        return self._oracles[key]
