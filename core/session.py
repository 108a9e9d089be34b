"""A mission session: everything a run needs, assembled from a scenario and a few choices.

Front ends (the headless CLI, the TUI) describe a run with :class:`RunConfig`; this module
loads the scenario and mission, builds the DFA, the prompts, the world, the scorer and the
calibration (computing and saving one when none is given), and runs the chosen planner,
writing every event to the session log before handing it on. Loading the model and
calibrating are slow: call these from a worker thread.
"""

from __future__ import annotations

import time
from collections.abc import Iterator, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path

from pydantic import ValidationError

from core import __version__
from core.calibration import CalibrationFile, Provenance, file_digest
from core.calibration import scenario_digest as digest_of
from core.calibration_cache import CalibrationDraw, CalibrationRequest
from core.choices import HelpPolicy, WorldKind
from core.errors import Advice, Setting, UserError
from core.events import Event
from core.grounding import Grounding, ground, ground_scenario
from core.help import ExpertHelp, HelpProvider, NoHelp, OracleHelp
from core.llm.backend import DEFAULT_MODE, ScoringBackend
from core.ltl.ast import atoms
from core.ltl.parser import parse
from core.planners import planner
from core.prompt.builder import PromptBuilder, PromptTemplates, load_templates, option_text
from core.runner import Run, Setup
from core.scenario.model import Mission as ScenarioMission
from core.scenario.model import Predicate, Scenario
from core.session_header import STARTED_FORMAT, GroundingNote, SessionHeader
from core.session_log import SessionLogWriter
from core.terminal_text import clip, name_reason
from core.truth.coverage import covering_distribution
from core.truth.executor import SymbolicExecutor
from core.world.decisions import Decision, decisions
from core.world.executor import Executor


@dataclass(frozen=True, slots=True)
class RunConfig:
    """The choices that define a run (what the command line or the TUI asks for)."""

    scenario: Scenario
    mission: ScenarioMission
    planner: str = "heracles"
    """The registered planner to run (:mod:`core.planners`)."""
    alpha: float = 0.1
    calibration: Path | None = None
    """A calibration file to use; None calibrates first (and saves to ``calibration_out``)."""
    calibration_out: Path | None = None
    """Where a calibration made or reused for this run is written; never over another file."""
    calibration_m: int = 20
    distribution: str | None = None
    """The mission distribution D to calibrate on; None: the one that holds every kind of
    sub-task the mission has (:func:`core.truth.coverage.covering_distribution`)."""
    seed: int = 0
    use_conformal: bool = True
    """False: no prediction sets at all (the "without help" variants)."""
    world: WorldKind = WorldKind.SYMBOLIC
    """Where decisions are carried out; recorded so a replay rebuilds the same world."""
    padded: bool = True
    """The paper's sub-tasks of T steps each; False finishes each at its goal (the
    console's default). Calibration builds the same sequences."""
    groundings: tuple[GroundingNote, ...] = ()
    """How the goals of the mission's free-text predicates were found, for the log header."""

    @property
    def drawn_from(self) -> str:
        """The distribution the calibration missions are drawn from."""
        return self.distribution or covering_distribution(self.mission)


def select_mission(
    scenario: Scenario,
    mission_id: str | None,
    formula: str | None,
    named: Mapping[str, str] | None = None,
) -> ScenarioMission:
    """The scenario's mission ``mission_id``, or a formula over the scenario's predicates.

    A formula may use the predicates of every mission in the scenario by name, provided
    they agree; ``named`` maps further names to predicate texts: the
    text of a scenario predicate takes its goal, any other text is left without a goal for
    goal grounding to find (see :func:`predicate_by_text`). Without a formula, the
    scenario's first mission is used.
    """
    if formula is None:
        if named:
            raise UserError(
                "Sub-task texts were given for the atoms of a formula, but no formula was "
                "given; give the formula as well.",
                [Setting.FORMULA],
            )
        if mission_id is not None:
            return scenario.mission(mission_id)
        if not scenario.missions:
            raise UserError(
                f"Scenario {scenario.name!r} has no missions; give a formula.", [Setting.FORMULA]
            )
        return scenario.missions[0]
    named = dict(named or {})
    for name, text in named.items():
        for part, value in (("name", name), ("text", text)):
            reason = name_reason(value)
            if reason is not None:
                raise UserError(
                    f"The predicate {clip(name, 20)}=...: the {part} {reason}; names and "
                    "sub-task texts are plain text, without control characters, "
                    "bidirectional overrides or invisible characters, and each word in one "
                    "script.",
                    [Setting.PREDICATE],
                )
    known, clashing = scenario_predicates(scenario)
    used = sorted(atoms(parse(formula)))
    unused = sorted(set(named) - set(used))
    if unused:
        raise UserError(
            f"Sub-task texts were given for {', '.join(unused)}, which the formula "
            f"{clip(formula)!r} does not use; give texts only for the formula's atoms.",
            [Setting.PREDICATE],
        )
    given = {name: predicate_by_text(scenario, text) for name, text in named.items()}
    ambiguous = [a for a in used if a in clashing and a not in given]
    if ambiguous:
        raise UserError(
            f"The formula uses {', '.join(ambiguous)}, which the missions of scenario "
            f"{scenario.name!r} define differently; say which you mean by giving the "
            f"sub-task text of {ambiguous[0]}, or add a mission with this formula to the "
            "scenario file.",
            [Advice(Setting.PREDICATE, f"{ambiguous[0]}=TEXT")],
        )
    missing = [a for a in used if a not in known and a not in given]
    if missing:
        raise UserError(
            f"The formula uses {', '.join(missing)}, which no mission of scenario "
            f"{scenario.name!r} defines; use the predicates {', '.join(sorted(known))}, give "
            f"the sub-task text of {missing[0]}, or add a mission with them to the scenario "
            "file.",
            [Advice(Setting.PREDICATE, f"{missing[0]}=TEXT")],
        )
    try:
        return ScenarioMission(
            id=mission_id or "cli",
            formula=formula,
            predicates={a: given.get(a) or known[a] for a in used},
        )
    except ValidationError as error:
        names = ", ".join(str(e["loc"][-1]) for e in error.errors())
        raise UserError(
            f"{names}: not a predicate name; names are letters, digits and underscores, "
            "starting with a letter."
        ) from None


def scenario_predicates(scenario: Scenario) -> tuple[dict[str, Predicate], frozenset[str]]:
    """The predicates the scenario's missions define, by name, and the names that some of
    them define differently (a formula must say which of those it means)."""
    known: dict[str, Predicate] = {}
    clashing: set[str] = set()
    for mission in scenario.missions:
        for name, predicate in mission.predicates.items():
            if known.setdefault(name, predicate) != predicate:
                clashing.add(name)
    return known, frozenset(clashing)


def predicate_by_text(scenario: Scenario, text: str) -> Predicate:
    """The scenario predicate whose text is ``text`` (case, spacing and a final period aside),
    when exactly one with a goal has it; else a predicate of ``text`` without a goal, for
    goal grounding (:mod:`core.goal_grounding`) to find its goal."""
    wanted = _plain(text)
    found = {
        p for m in scenario.missions for p in m.predicates.values() if _plain(p.text) == wanted
    }
    if len(found) == 1:
        (predicate,) = found
        if predicate.goal is not None:
            return predicate
    return Predicate(text=text)


def _plain(text: str) -> str:
    """A text as compared: case-folded, single-spaced, without a final period."""
    return " ".join(text.split()).rstrip(".").casefold()


def provenance(config: RunConfig, scorer: ScoringBackend, templates: str) -> Provenance:
    """What this run's calibration must have been made for."""
    return Provenance(
        method=planner(config.planner).prompts,
        model=scorer.model,
        mode=DEFAULT_MODE.name,
        templates=templates,
        scenario=config.scenario.name,
        scenario_digest=digest_of(config.scenario),
        padded=config.padded,
    )


def calibration_request(
    config: RunConfig, scorer: ScoringBackend, templates: str
) -> CalibrationRequest:
    """What this run's calibration must be (:mod:`core.calibration_cache` finds or makes it):
    the configured draw, made for this run's set-up, at its alpha, from the given file if
    one is."""
    return CalibrationRequest(
        draw=CalibrationDraw(config.scenario, config.drawn_from, config.seed, config.calibration_m),
        provenance=provenance(config, scorer, templates),
        alpha=config.alpha,
        given=config.calibration,
        out=config.calibration_out,
    )


def build_setup(
    config: RunConfig,
    scorer: ScoringBackend,
    helper: HelpProvider,
    calibration: CalibrationFile | None,
    executor: Executor | None = None,
    *,
    grounding: Grounding | None = None,
    templates: PromptTemplates | None = None,
) -> Setup:
    """The runner's inputs for this configuration (``grounding``: the configuration's
    scenario and mission as already grounded; by default they are grounded here;
    ``templates``: the prompt templates, by default those the scorer's model wants)."""
    grounded = grounding or ground(config.scenario, config.mission)
    options = grounded.scenario.decisions
    chosen = planner(config.planner)
    return Setup(
        mission=grounded.mission,
        options=options,
        option_texts=tuple(option_text(d) for d in options),
        executor=(
            executor
            if executor is not None
            else SymbolicExecutor(config.scenario, unreachable=grounded.scenario.unreachable)
        ),
        prompter=prompt_builder(config, scorer, options, templates),
        scorer=scorer,
        helper=helper,
        calibration=(
            calibration.calibration
            if calibration is not None and config.use_conformal and chosen.conformal
            else None
        ),
        padded=config.padded,
        sets=chosen.sets,
    )


def prompt_builder(
    config: RunConfig,
    scorer: ScoringBackend,
    options: Sequence[Decision] | None = None,
    templates: PromptTemplates | None = None,
) -> PromptBuilder:
    """The prompt builder of the configured scenario, on ``templates`` or else the templates
    the model wants (``options``: the scenario's decisions, when already computed)."""
    scenario = config.scenario
    chosen = decisions(scenario) if options is None else options
    used = load_templates(scorer.templates) if templates is None else templates
    return PromptBuilder(scenario, chosen, used)


def _calibration_file(config: RunConfig, calibration: CalibrationFile | None) -> Path | None:
    """The calibration file the run read or wrote, if it used one."""
    path = config.calibration or config.calibration_out
    return path if calibration is not None and path is not None and path.is_file() else None


def automatic_helper(
    policy: HelpPolicy, scenario: Scenario, mission: ScenarioMission, name: str
) -> HelpProvider | None:
    """The help provider a policy names, or None for the operator (who needs a front end).

    A planner that never asks (SayCan) gets :class:`NoHelp` whatever the policy.
    """
    if policy == HelpPolicy.NONE or not planner(name).asks:
        return NoHelp()
    if policy in (HelpPolicy.ORACLE, HelpPolicy.EXPERT):
        knowing = ExpertHelp if policy == HelpPolicy.EXPERT else OracleHelp
        grounded = ground_scenario(scenario)
        return knowing(scenario, dict(mission.predicates), grounded.decisions, grounded.unreachable)
    return None


def session_header(
    config: RunConfig, setup: Setup, calibration: CalibrationFile | None
) -> SessionHeader:
    """The log header: everything a replay needs to rebuild this run without guessing.

    The scenario and the prompt templates are embedded whole (with their digests), so a log
    replays anywhere, also where the scenario file or an adapter's templates are gone or
    have changed.
    """
    conformal = setup.calibration
    used = _calibration_file(config, calibration)
    templates = load_templates(setup.scorer.templates)
    return SessionHeader(
        program_version=__version__,
        scenario=config.scenario.name,
        scenario_digest=digest_of(config.scenario),
        scenario_model=config.scenario,
        mission=config.mission,
        planner=config.planner,
        alpha=config.alpha,
        q_bar=None if conformal is None else conformal.q_bar,
        nonconformity=None if conformal is None else conformal.nonconformity,
        calibration=None if used is None else str(used),
        calibration_digest=None if used is None else file_digest(used),
        model=setup.scorer.model,
        mode=DEFAULT_MODE.name,
        templates=templates.digest,
        template_texts=dict(templates.texts),
        world=config.world,
        padded=config.padded,
        help=HelpPolicy(setup.helper.name),
        seed=config.seed,
        started=time.strftime(STARTED_FORMAT),
        groundings=config.groundings,
    )


def planned_events(config: RunConfig, setup: Setup) -> Iterator[Event]:
    """The configured planner's events (:mod:`core.planners`)."""
    return planner(config.planner).events(Run(setup))


def logged_run(
    config: RunConfig, setup: Setup, log: Path, calibration: CalibrationFile | None
) -> Iterator[Event]:
    """Run the configured planner, appending each event to ``log`` before yielding it."""
    header = session_header(config, setup, calibration)
    with SessionLogWriter.create(log, header.record()) as writer:
        for event in planned_events(config, setup):
            writer.append(event.to_record())
            yield event
