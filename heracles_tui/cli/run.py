"""``heracles calibrate`` and ``heracles run``: calibrate on sample missions, run a mission.

``run`` opens the operator console over the mission (:func:`operate`); with ``--headless`` it
prints each step and a summary, and the operator answers help requests at a plain terminal
prompt. Both build the run the same way, and either is followed by a live Foxglove view
(``--foxglove``) and an MCAP recording (``--mcap``) when asked (:mod:`heracles_tui.cli.live_view`).
Exit status of ``run``: 0 mission accomplished, 1 failed or quit, 2 bad input.
"""

from __future__ import annotations

import shlex
import sys
from collections.abc import Iterator
from contextlib import contextmanager
from dataclasses import replace
from pathlib import Path
from typing import TYPE_CHECKING, Annotated, NoReturn

import typer
from typer._types import TyperChoice

from core.choices import DEFAULT_DISTRIBUTION, HelpPolicy, WorldKind
from core.planners import PLANNERS
from heracles_tui.cli.live_view import FoxgloveOption
from heracles_tui.cli.options import DtypeOption, ModelOption, ScenarioArgument, ServerModelOption

if TYPE_CHECKING:
    from core.calibration import CalibrationFile
    from core.events import Event
    from core.foxglove.request import ViewRequest
    from core.goal_grounding.confirm import WrittenMission
    from core.llm.backend import ScoringBackend
    from core.operation.driver import MissionSession
    from core.operation.run_view import RunView
    from core.operation.stages import Happening, Stage
    from core.operation.summary import RunSummary
    from core.scenario.model import Mission, Scenario
    from core.session import RunConfig
    from core.signing import Signature

DEFAULT_SCENARIO = "kitchen"

AlphaOption = Annotated[
    float, typer.Option("--alpha", help="1 - alpha is the mission success rate to reach.")
]
MAX_CALIBRATION_MISSIONS = 10_000
"""The largest --m: the paper calibrates on 20 missions; 10,000 take hours to score."""
MOption = Annotated[
    int,
    typer.Option("--m", min=1, max=MAX_CALIBRATION_MISSIONS, help="Calibration missions M."),
]
PlannerOption = Annotated[str, typer.Option("--planner", click_type=TyperChoice(list(PLANNERS)))]
"""The registered scoring planners (:mod:`core.planners`), as typer's own choice type, whose
errors typer reports (typer is pinned below 0.29 in pyproject.toml)."""
PadOption = Annotated[
    bool,
    typer.Option(
        "--pad-to-horizon",
        help="The paper's exact runs: each sub-task takes its T steps, idling after its goal "
        "(default: a sub-task ends at its goal, the mission when the DFA accepts).",
    ),
]


def calibrate(
    scenario: ScenarioArgument,
    out: Annotated[
        Path | None, typer.Option("--out", help="Calibration file to write (JSON).")
    ] = None,
    verify: Annotated[
        Path | None,
        typer.Option(
            "--verify",
            help="Instead of writing one, re-score this calibration file's draw with its "
            "model and check every stored score.",
        ),
    ] = None,
    distribution: Annotated[
        str, typer.Option("--distribution", help="Mission distribution D to calibrate on.")
    ] = DEFAULT_DISTRIBUTION,
    m: MOption = 20,
    alpha: AlphaOption = 0.1,
    planner: PlannerOption = "heracles",
    model: ModelOption = None,
    server_model: ServerModelOption = "default",
    dtype: DtypeOption = "auto",
    seed: Annotated[int, typer.Option("--seed")] = 0,
    pad_to_horizon: PadOption = False,
) -> None:
    """Score M sample missions along their ground truth and save q_bar and the scores."""
    from rich.progress import Progress

    from core.calibration import check_new_file
    from core.calibration_cache import calibration_for
    from core.errors import UserError
    from core.scenario.loader import load
    from core.session import RunConfig, calibration_request, prompt_builder, select_mission

    if verify is not None:
        verify_file(scenario, verify, model, server_model, dtype)
        return
    if out is None:
        raise UserError(
            "heracles calibrate needs --out FILE, the calibration file to write (or --verify "
            "FILE to check one)."
        )
    check_new_file(out, "choose another --out or remove it first.")
    loaded = load(scenario)
    config = RunConfig(
        scenario=loaded,
        mission=select_mission(loaded, None, None),
        planner=planner,
        alpha=alpha,
        calibration_out=out,
        calibration_m=m,
        distribution=distribution,
        seed=seed,
        padded=pad_to_horizon,
    )
    check_before_loading(config)
    from core.llm.choice import backend_for

    scorer = backend_for(model, server_model=server_model, dtype=dtype)
    with Progress(transient=True) as progress:
        task = progress.add_task("Loading the model", total=None)
        scorer.load()
        progress.update(task, description="Calibrating", total=m, completed=0)
        builder = prompt_builder(config, scorer)
        result = calibration_for(
            calibration_request(config, scorer, builder.digest),
            scorer,
            builder,
            progress=lambda done, total: progress.update(task, completed=done),
            cache=False,
        )
    c = result.calibration
    typer.echo(
        f"Calibrated on {c.m} missions from {distribution!r}: q_bar = {c.q_bar:.4f}, "
        f"threshold 1 - q_bar = {c.threshold:.4f} (alpha = {alpha}). Wrote {out}."
    )


def verify_file(
    scenario: str, path: Path, model: str | None, server_model: str, dtype: str
) -> None:
    """Re-score a calibration file's draw with its own model, mode and padding, and say
    whether every stored score is the model's."""
    from rich.progress import Progress

    from core.calibration import CalibrationFile
    from core.calibration_verify import DEFAULT_TOLERANCE, verify
    from core.errors import UserError
    from core.llm.choice import backend_for
    from core.planners import calibrated_in
    from core.scenario.loader import load
    from core.session import RunConfig, prompt_builder, provenance, select_mission

    stored = CalibrationFile.read(path)
    loaded = load(scenario)
    config = RunConfig(
        scenario=loaded,
        mission=select_mission(loaded, None, None),
        planner=calibrated_in(stored.provenance.method).name,
        alpha=stored.calibration.alpha,
        calibration_m=stored.calibration.m,
        distribution=stored.distribution,
        seed=stored.seed,
        padded=stored.provenance.padded,
    )
    scorer = backend_for(model, server_model=server_model, dtype=dtype)
    with Progress(transient=True) as progress:
        task = progress.add_task("Loading the model", total=None)
        scorer.load()
        builder = prompt_builder(config, scorer)
        stored.check(provenance(config, scorer, builder.digest), path)
        progress.update(task, description="Re-scoring", total=stored.calibration.m, completed=0)
        verdict = verify(
            stored,
            loaded,
            scorer,
            builder,
            progress=lambda done, total: progress.update(task, completed=done),
        )
    if verdict.mismatch is not None:
        raise UserError(
            f"{path}: the stored scores are not this model's: {verdict.mismatch} (tolerance "
            f"{DEFAULT_TOLERANCE:g}; {verdict.missions} missions agreed before it). The file "
            "was edited or made by another model; make a new one with heracles calibrate."
        )
    typer.echo(
        f"{path}: every stored score is the model's: {verdict.missions} missions, "
        f"{verdict.steps} steps, largest difference {verdict.largest:.2g} "
        f"(tolerance {DEFAULT_TOLERANCE:g}); q_bar = {stored.calibration.q_bar:.4f}."
    )


def run(
    scenario: ScenarioArgument = DEFAULT_SCENARIO,
    mission: Annotated[
        str | None, typer.Option("--mission", help="Mission id in the scenario (default: first).")
    ] = None,
    formula: Annotated[
        str | None,
        typer.Option("--formula", help="An LTL-NL formula over the scenario's predicates."),
    ] = None,
    pred: Annotated[
        list[str] | None,
        typer.Option(
            "--pred",
            metavar="NAME=TEXT",
            help="A --formula atom given by its text, e.g. --pred a='Bring the apple over to "
            "location A' (repeatable). A sub-task text of the scenario takes its goal; any "
            "other text is grounded: the model finds the goal it means, and you confirm it "
            "before the run starts (docs/grounding.md).",
        ),
    ] = None,
    yes: Annotated[
        bool,
        typer.Option(
            "--yes",
            help="Take a text's grounding without asking when its prediction set is one goal "
            "(for scripts); a set of several goals, or none, is still asked.",
        ),
    ] = False,
    grounding_alpha: Annotated[
        float,
        typer.Option(
            "--grounding-alpha",
            help="1 - alpha is the probability that a text's grounding set holds the goal "
            "it means (separate from the mission's --alpha).",
        ),
    ] = 0.05,
    alpha: AlphaOption = 0.1,
    calibration: Annotated[
        Path | None,
        typer.Option(
            "--calibration",
            help="Calibration file to read (default: the one cached or shipped for this "
            "model, scenario and draw of --distribution, --seed and --m; only if there is "
            "none, calibrate on that draw first and cache it).",
        ),
    ] = None,
    help_policy: Annotated[
        HelpPolicy,
        typer.Option(
            "--help-policy",
            help="Who answers help requests: operator (you), oracle (the ground truth if the "
            "prediction set holds it, else a halt), expert (the ground truth from every "
            "decision, a halt only when none is right), none (the top-scored decision).",
        ),
    ] = HelpPolicy.OPERATOR,
    planner: PlannerOption = "heracles",
    model: ModelOption = None,
    server_model: ServerModelOption = "default",
    dtype: DtypeOption = "auto",
    log: Annotated[
        Path | None, typer.Option("--log", help="Session log to write (JSON Lines).")
    ] = None,
    headless: Annotated[
        bool, typer.Option("--headless", help="No TUI: print steps and a summary.")
    ] = False,
    seed: Annotated[int, typer.Option("--seed", help="Seed of the calibration draw.")] = 0,
    m: MOption = 20,
    distribution: Annotated[
        str | None,
        typer.Option(
            "--distribution",
            help="Mission distribution D to calibrate on (default: paper for a mission of "
            "single deliveries, mixed when it has sub-tasks of other kinds).",
        ),
    ] = None,
    world: Annotated[
        WorldKind,
        typer.Option(
            "--world",
            help="physical: pybullet with mapping, blocks found by sensing; symbolic: blocks "
            "decided on the true map.",
        ),
    ] = WorldKind.PHYSICAL,
    resume: Annotated[
        Path | None,
        typer.Option(
            "--resume",
            help="Continue the killed run in this session log: replay what it recorded, then "
            "go on live, appending to it. The scenario, mission, planner, calibration, world "
            "and help policy come from the log; other options are ignored.",
        ),
    ] = None,
    pad_to_horizon: PadOption = False,
    no_bell: Annotated[
        bool,
        typer.Option(
            "--no-bell",
            help="The console does not ring the terminal bell when the robot asks for help "
            "(its title still says so).",
        ),
    ] = False,
    practice: Annotated[
        bool,
        typer.Option(
            "--practice",
            help="A practice mission over the kitchen whose sub-tasks do not name their "
            "objects, so the robot asks for help: meet the help box (pick, halt, confirm) "
            "before a real mission.",
        ),
    ] = False,
    foxglove: FoxgloveOption = None,
    mcap: Annotated[
        Path | None,
        typer.Option(
            "--mcap",
            help="Record the run as it goes to this MCAP file for Foxglove, written when the "
            "run ends, however it ends (docs/foxglove.md).",
        ),
    ] = None,
) -> None:
    """Run a mission: plan with the LLM, ask for help when the prediction set says so.

    Opens the operator console; with --headless, prints the steps here instead.
    """
    if not headless:
        require_terminal()
    from core.goal_grounding.confirm import WRITTEN_MISSION_ID
    from core.operation.driver import MissionSession
    from core.operation.worlds import world_opener
    from core.planners import PLANNERS
    from core.scenario.loader import load
    from core.scenario.practice import NOTE
    from core.session import RunConfig, automatic_helper, provenance
    from core.session_log import default_log_path
    from heracles_tui.cli.live_view import view_request, watched

    view = view_request(foxglove, mcap)
    if resume is not None:
        resume_run(resume, model, server_model, headless, bell=not no_bell, view=view)
    from core.conformal import check_alpha

    check_alpha(grounding_alpha)
    loaded = load(scenario)
    named = named_predicates(pred or [])
    chosen = chosen_mission(loaded, mission, formula, named, practice=practice, headless=headless)
    log_path = log or default_log_path(loaded.name, chosen.id if chosen else WRITTEN_MISSION_ID)
    use_conformal = help_policy is not HelpPolicy.NONE and PLANNERS[planner].conformal
    calibration_out = calibration_beside(calibration, log_path)
    given = check_options(
        alpha, distribution, calibration, calibration_out, use_conformal, log_path
    )
    from core.llm.choice import backend_for
    from heracles_tui.cli.grounding import ground_mission

    scorer = backend_for(model, server_model=server_model, dtype=dtype)
    if chosen is None:
        written = write_first_mission(loaded, scorer, grounding_alpha)
        grounded, notes = written.mission, written.groundings
    else:
        free = {n for n in named if chosen.predicates[n].goal is None}
        grounded, notes = ground_mission(
            loaded, chosen, free, scorer, alpha=grounding_alpha, yes=yes
        )
    config = RunConfig(
        scenario=loaded,
        mission=grounded,
        planner=planner,
        alpha=alpha,
        calibration=calibration,
        calibration_out=calibration_out,
        calibration_m=m,
        distribution=distribution,
        seed=seed,
        use_conformal=use_conformal,
        world=world,
        padded=pad_to_horizon,
        groundings=notes,
    )
    automatic = automatic_helper(help_policy, loaded, grounded, planner)
    if given is not None and calibration is not None:
        from core.prompt.builder import load_templates

        expected = provenance(config, scorer, load_templates(scorer.templates).digest)
        given.check(expected, calibration, alpha)
        report_calibration(calibration, given.signature)
    session = MissionSession(config, scorer, log_path, world_opener(world), automatic)
    with watched(session, view) as session:
        if not headless:
            operate(
                session,
                bell=not no_bell,
                practice=NOTE if practice else "",
                grounding_alpha=grounding_alpha,
            )
        if practice:
            typer.echo(f"Practice run: {NOTE}", err=True)
        _headless(session)


def _headless(session: MissionSession) -> NoReturn:
    """The run without the console: progress on stderr, each step on stdout, help asked on
    the terminal (or answered by the automatic helper), then the summary."""
    from core.operation.driver import drive
    from heracles_tui.terminal_operator import TerminalOperator

    config = session.config
    helper = session.helper or TerminalOperator(config.scenario, config.mission)
    typer.echo(f"Session log: {session.log}", err=True)
    with log_named_on_exit(session.log):
        summary = drive(session, helper, [HeadlessPrinter(session)])
    summarise(summary)


class HeadlessPrinter:
    """The headless run's subscriber: what a person following it wants to see, with the
    preparation on stderr and the run's steps on stdout."""

    def __init__(self, session: MissionSession) -> None:
        from core.operation.run_view import RunView

        self.session = session
        self.view = RunView(dfa_state="")
        """The run so far, which names what a line of the event log is about."""

    def __call__(self, happening: Happening) -> None:
        from core.events import Event
        from core.operation.run_view import advance

        if isinstance(happening, Event):
            line = describe(happening, self.view)
            self.view = advance(self.view, happening)
            if line:
                typer.echo(line)
            return
        said = self.stage_text(happening)
        if said:
            typer.echo(said, err=True)

    def stage_text(self, stage: Stage) -> str:
        """The stderr line for a stage of preparation; "" for those it does not name. A new
        run says how it plans and that it builds the physical world; a resumed one, what it
        replays."""
        from core.operation.stages import (
            Calibrated,
            CalibrationStarted,
            ModelLoading,
            Prepared,
            WorldOpening,
        )
        from core.planners import PLANNERS
        from heracles_tui.event_text import ending_text

        config, new = self.session.config, self.session.resume is None
        match stage:
            case WorldOpening(world=WorldKind.PHYSICAL) if new:
                return "Building the pybullet world ..."
            case ModelLoading(model=model):
                planning = PLANNERS[config.planner].subtask_prompts and new
                how = f"\nPlanning sub-task by sub-task: {ending_text(config.padded)}."
                return f"Loading {model} ...{how if planning else ''}"
            case CalibrationStarted(source=None):
                return (
                    f"Calibrating on {config.calibration_m} missions drawn from "
                    f"{config.drawn_from!r} ..."
                )
            case CalibrationStarted(source=found):
                return f"Reading the calibration file {found} ..."
            case Calibrated(calibration=result, source=found):
                source = ""
                if found is not None and config.calibration is None:
                    report_calibration(found, result.signature)
                    source = f" (read from {found})"
                c = result.calibration
                return f"q_bar = {c.q_bar:.4f}, threshold {c.threshold:.4f}{source}."
            case Prepared(replayed=replayed) if not new:
                return f"Replaying the {replayed} events {self.session.log} recorded ..."
            case Prepared(uncovered=warning) if warning:
                return f"heracles: warning: {warning}"
            case _:
                return ""


def check_before_loading(config: RunConfig, log: Path | None = None) -> CalibrationFile | None:
    """:func:`check_options` of ``config``, whose session log is ``log``."""
    return check_options(
        config.alpha,
        config.drawn_from,
        config.calibration,
        config.calibration_out,
        config.use_conformal,
        log,
    )


def check_options(
    alpha: float,
    distribution: str | None,
    calibration: Path | None,
    calibration_out: Path | None,
    use_conformal: bool,
    log: Path | None = None,
) -> CalibrationFile | None:
    """Refuse every argument and file that can be checked before the model's code is even
    imported (torch alone takes seconds), let alone the model loaded, or a mission written in
    the console: alpha, the distribution's name (when one is given), ``log`` and the
    calibration the run writes next to it, and the calibration file's ranges and q_bar. The
    file, when the run uses one (it forms prediction sets, ``use_conformal``), is returned
    for the caller to check against the model's name. The installation's signing key is made
    or checked here too."""
    from core.calibration import CalibrationFile, check_new_file
    from core.conformal import check_alpha
    from core.errors import UserError
    from core.session_log import check_new_log
    from core.signing import installation_key
    from core.truth.distributions import DISTRIBUTIONS

    check_alpha(alpha)
    installation_key()  # what the run writes is signed: a key that cannot be had stops it now
    if calibration is None and distribution is not None and distribution not in DISTRIBUTIONS:
        raise UserError(
            f"--distribution {distribution!r}: there is no such mission distribution; "
            f"choose one of {', '.join(DISTRIBUTIONS)}."
        )
    if log is not None:
        check_new_log(log)
        if calibration_out is not None and use_conformal:
            check_new_file(
                calibration_out,
                f"the run writes its calibration there, next to its log {log.name}; choose "
                "another --log file, or move that one away.",
            )
    if calibration is None or not use_conformal:
        return None
    return CalibrationFile.read(calibration)


def chosen_mission(
    scenario: Scenario,
    mission: str | None,
    formula: str | None,
    named: dict[str, str],
    *,
    practice: bool,
    headless: bool,
) -> Mission | None:
    """The mission ``heracles run``'s options choose (:func:`core.session.select_mission`,
    or the practice mission); None when the scenario has no missions and none is given, for
    the console to write one. Headless, that is a :class:`UserError` saying how to give one,
    with a sub-task of the scenario's own for an example."""
    from core.errors import UserError
    from core.goal_grounding.candidates import canonical_sentence, example_goal
    from core.scenario.practice import practice_mission
    from core.session import select_mission

    if practice and (mission or formula or named):
        raise UserError(
            "--practice runs a mission of its own; leave out --mission, --formula and --pred."
        )
    if practice:
        return practice_mission(scenario)
    if scenario.missions or mission or formula or named:
        return select_mission(scenario, mission, formula, named)
    if not headless:
        return None
    goal = example_goal(scenario)
    text = "TEXT" if goal is None else shlex.quote(canonical_sentence(scenario, goal))
    raise UserError(
        f"Scenario {scenario.name!r} has no missions of its own, and none was given. Give one "
        f"with --formula and a --pred for each of its atoms, e.g. --formula 'F a' --pred "
        f"a={text}; or run without --headless to write it in the console; or add one to the "
        "file's missions (docs/scenarios.md)."
    )


def write_first_mission(
    scenario: Scenario, scorer: ScoringBackend, grounding_alpha: float
) -> WrittenMission:
    """The mission the operator writes in the console over ``scenario``, which has none of
    its own; quitting instead ends the command (exit status 1)."""
    from core.simulation.quiet import terminal_reserved
    from heracles_tui.first_mission_app import first_mission_app

    app = first_mission_app(scenario, scorer, grounding_alpha)
    with terminal_reserved():
        written = app.run()
    if written is None:
        typer.echo("Quit before writing a mission; nothing ran and no session log was written.")
        raise typer.Exit(1)
    return written


@contextmanager
def log_named_on_exit(log: Path) -> Iterator[None]:
    """Name the session log on stderr when the run stops early (Ctrl-C, an error), so that
    ``--resume`` can be given it; the normal end names it in the summary. Ctrl-C names it in
    the one line :func:`heracles_tui.cli.main` prints for an interrupt."""
    from heracles_tui.cli import Interrupted

    try:
        yield
    except KeyboardInterrupt:
        if log.exists():
            raise Interrupted(f"; heracles run --resume {log} continues the run") from None
        raise
    except Exception:
        if log.exists():
            typer.echo(f"Session log: {log} (heracles run --resume {log} continues it)", err=True)
        raise


def named_predicates(given: list[str]) -> dict[str, str]:
    """``--pred NAME=TEXT`` options as a name-to-text map; a malformed one is a UserError."""
    from core.errors import UserError

    named: dict[str, str] = {}
    for item in given:
        name, sep, text = item.partition("=")
        if not sep or not name.strip() or not text.strip():
            raise UserError(
                f"--pred {item!r}: write NAME=TEXT, e.g. --pred a='Deliver the apple to "
                "location A'."
            )
        if name.strip() in named:
            raise UserError(f"--pred names {name.strip()} twice; give each name once.")
        named[name.strip()] = text.strip()
    return named


def resume_run(
    log: Path,
    model: str | None,
    server_model: str,
    headless: bool,
    *,
    bell: bool = True,
    view: ViewRequest | None = None,
) -> NoReturn:
    """Continue the killed run in ``log``: replay what it recorded, then go on live,
    followed by the Foxglove ``view`` if one is asked for."""
    from core.foxglove.request import ViewRequest
    from core.operation.driver import MissionSession
    from core.operation.worlds import world_opener
    from core.replay.recording import model_backend
    from core.replay.resume import resumable
    from core.session import automatic_helper
    from heracles_tui.cli.live_view import watched

    recording = resumable(log)
    report_log(log, recording.chained, recording.signature)
    config = recording.config
    scorer = model_backend(recording, model, server_model)
    automatic = automatic_helper(
        recording.help_policy, config.scenario, config.mission, config.planner
    )
    session = MissionSession(
        config, scorer, log, world_opener(config.world), automatic, resume=recording
    )
    with watched(session, view or ViewRequest()) as session:
        if not headless:
            operate(session, bell=bell)
        _headless(session)


def report_log(log: Path, chained: bool, signature: Signature) -> None:
    """Say on stderr whose key signed a session log (its signatures already verified), or
    warn that an unsigned one could have been rewritten, an older unchained one edited."""
    from core.session_log import UNCHAINED_WARNING
    from core.signing import Origin

    if not chained:
        typer.echo(f"heracles: warning: {log}: {UNCHAINED_WARNING}", err=True)
    elif signature.origin is Origin.THIS_INSTALLATION:
        typer.echo(f"{log}: {signature.describe()}.", err=True)
    else:
        typer.echo(f"heracles: warning: {log}: {signature.describe()}.", err=True)


def report_calibration(path: Path, signature: Signature) -> None:
    """Say on stderr where a calibration file read came from, as :func:`report_log` does."""
    from core.signing import Origin

    mine = signature.origin in (Origin.THIS_INSTALLATION, Origin.SHIPPED)
    typer.echo(f"{'' if mine else 'heracles: warning: '}{path}: {signature.describe()}.", err=True)


def summarise(summary: RunSummary) -> NoReturn:
    """How the run ended, on stdout, for the console and the headless run alike; exit 0 if
    the mission was accomplished, 1 otherwise."""
    text, status = ending(summary)
    typer.echo(text)
    raise typer.Exit(status)


def ending(summary: RunSummary) -> tuple[str, int]:
    """What became of a run's mission, and the exit status it gives."""
    from heracles_tui.event_text import counted, outcome_text

    log, end = summary.log, summary.end
    if end is None and not log.exists():
        return "Quit before the mission started; no session log was written.", 1
    if end is None:
        return (
            f"Mission not finished: quit after {counted(summary.steps, 'step')}.\n"
            f"Session log: {log} (heracles run --resume {log} continues it)",
            1,
        )
    timed = "" if summary.seconds is None else f", {summary.seconds:.1f} s"
    return (
        f"{outcome_text(end)} {counted(end.steps, 'step')}, "
        f"{counted(end.help_requests, 'help request')}{timed}.\nSession log: {log}",
        0 if end.success else 1,
    )


def operate(
    session: MissionSession,
    *,
    bell: bool = True,
    practice: str = "",
    grounding_alpha: float | None = None,
) -> NoReturn:
    """Run the mission in the operator console, then each mission written in it (``n``);
    exit 0 if the last was accomplished, 1 otherwise.

    ``bell`` False: no terminal bell when the robot asks for help (``--no-bell``);
    ``practice``: what the console says about a practice run at its start;
    ``grounding_alpha``: a written mission's texts are grounded at 1 - this (default
    :data:`~core.goal_grounding.calibration.DEFAULT_GROUNDING_ALPHA`)."""
    from core.errors import UserError
    from core.goal_grounding.calibration import DEFAULT_GROUNDING_ALPHA
    from core.operation.summary import summary_of
    from core.simulation.quiet import terminal_reserved
    from heracles_tui.app import operator_app

    require_terminal()
    alpha = DEFAULT_GROUNDING_ALPHA if grounding_alpha is None else grounding_alpha
    while True:
        app = operator_app(session, bell=bell, practice=practice, grounding_alpha=alpha)
        with terminal_reserved(), log_named_on_exit(session.log):
            app.run()
        if app.next_mission is None:
            break
        typer.echo(ending(summary_of(app.view, session.log))[0])
        session, practice = next_session(session, app.next_mission), ""
    if isinstance(app.error, UserError):
        raise app.error
    if app.error is not None:
        typer.echo(
            f"heracles: the run stopped: {app.error!r}.\nSession log: {session.log}", err=True
        )
        raise typer.Exit(1)
    summarise(summary_of(app.view, session.log))


def next_session(session: MissionSession, written: WrittenMission) -> MissionSession:
    """The session of a mission written in the console: the same scenario, model, world and
    choices as ``session``'s, a log of its own, and the goals grounded for its texts in the
    header as ``--pred`` records them."""
    from core.operation.driver import MissionSession
    from core.session import automatic_helper
    from core.session_log import default_log_path

    config = session.config
    log = default_log_path(config.scenario.name, written.mission.id)
    config = replace(
        config,
        mission=written.mission,
        groundings=written.groundings,
        calibration_out=calibration_beside(config.calibration, log),
    )
    check_before_loading(config, log)
    policy = HelpPolicy.OPERATOR if session.helper is None else HelpPolicy(session.helper.name)
    helper = automatic_helper(policy, config.scenario, config.mission, config.planner)
    return MissionSession(
        config, session.scorer, log, session.open_world, helper, observers=session.observers
    )


def calibration_beside(given: Path | None, log: Path) -> Path | None:
    """Where a run writes the calibration it made or reused: beside its log, unless it was
    given one."""
    return None if given else log.with_suffix(".calibration.json")


def require_terminal() -> None:
    """Refuse to open the console where it cannot be seen or driven: a piped or redirected
    standard input or output (Textual would draw at 80x24 over whatever is there)."""
    from core.errors import UserError

    if sys.stdin.isatty() and sys.stdout.isatty():
        return
    piped = "output" if sys.stdin.isatty() else "input"
    raise UserError(
        f"The operator console needs a terminal, but standard {piped} is piped or "
        "redirected. Run with --headless to print the run and answer help requests at a "
        "plain prompt (e.g. heracles run kitchen --headless | tee run.txt), or run the "
        "console without the pipe."
    )


def describe(event: Event, before: RunView) -> str:
    """The event log's line for the events a person following a headless run wants to see;
    ``before`` is the run so far."""
    from core.events import (
        ActionBlocked,
        ActionExecuted,
        HelpAnswered,
        HelpRequested,
        SubtaskAssigned,
        UncChanged,
    )
    from heracles_tui.event_text import log_line

    shown = (
        SubtaskAssigned,
        ActionExecuted,
        ActionBlocked,
        HelpRequested,
        HelpAnswered,
        UncChanged,
    )
    return log_line(event, before).plain if isinstance(event, shown) else ""
