"""``heracles bench``: benchmarks that print figures; the logic lives in ``heracles_bench/``."""

from __future__ import annotations

import dataclasses
import json
from enum import StrEnum
from pathlib import Path
from typing import TYPE_CHECKING, Annotated

import typer
from rich.console import Console
from rich.table import Table

from core.errors import UserError
from heracles_tui.cli.options import (
    SHIPPED_SCENARIOS,
    DtypeOption,
    LocalModelOption,
    ServerModelOption,
    ThreadsOption,
    local_backend,
)

if TYPE_CHECKING:
    from core.llm.scoring_mode import ScoringMode
    from heracles_bench.ltl import BuildFigures

bench_app = typer.Typer(
    name="bench", help="Benchmarks (medians over repeats).", no_args_is_help=True
)


@bench_app.command("ltl")
def ltl_bench(
    as_json: bool = typer.Option(False, "--json", help="Print JSON instead of a table."),
    repeats: int = typer.Option(20, "--repeats", min=1, help="Runs per median."),
    queries: int = typer.Option(2000, "--queries", min=1, help="Planner queries per run."),
    widths: list[int] = typer.Option(  # noqa: B008
        [6, 8, 10],
        "--wide",
        min=1,
        help="Also build F a0 & ... & F a(N-1) for this N; repeatable.",
    ),
    wide_repeats: int = typer.Option(
        3, "--wide-repeats", min=1, help="Runs per median of each wide conjunction."
    ),
) -> None:
    """DFA build and planner query times for the paper's formula shapes, next to Spot's."""
    from core.ltl.examples import SHAPES
    from heracles_bench.ltl import PAPER_QUERY_SECONDS, measure, measure_builds, spot_module, wide

    figures = measure(repeats=repeats, queries=queries)
    builds = measure_builds([shape.formula for shape in SHAPES], repeats)
    builds += measure_builds([wide(width) for width in widths], wide_repeats)
    if as_json:
        document = {
            "repeats": repeats,
            "queries": queries,
            "paper_query_seconds": PAPER_QUERY_SECONDS,
            "spot": spot_module() is not None,
            "formulas": [dataclasses.asdict(row) for row in figures],
            "rows": [dataclasses.asdict(row) for row in builds],
        }
        typer.echo(json.dumps(document))
        return
    table = Table(title=f"LTL core, medians over {repeats} runs", title_justify="left")
    table.add_column("shape", no_wrap=True)
    for column in ("states", "build", "Spot", "÷Spot", "setup", "query", "÷paper"):
        table.add_column(column, justify="right", no_wrap=True)
    for row in figures:
        table.add_row(
            row.name,
            f"{row.states}" + ("" if row.spot_states is None else f" ({row.spot_states})"),
            _ms(row.build),
            "n/a" if row.spot is None else _ms(row.spot),
            "n/a" if row.spot is None else f"{row.build / row.spot:.1f}",
            _ms(row.first_query),
            f"{row.query * 1e6:.2f}",
            f"{row.query / PAPER_QUERY_SECONDS:.3f}",
        )
    console = Console()
    console.print(table)
    console.print(
        "states: ours (Spot's minimal WDBA, without the rejecting sink). build, Spot (ms): "
        "parse and translate; ÷Spot = build / Spot. setup (ms): a new planner's first answer, "
        "which precomputes the distances. query (µs): a cached answer; ÷paper = query / "
        f"{PAPER_QUERY_SECONDS:.2e} s, the paper's time per sub-task."
    )
    if spot_module() is None:
        console.print("Spot's Python bindings (spottl) are not installed: Spot columns skipped.")
    for row in figures:
        console.print(
            f"[bold]{row.name}[/bold] ({row.difficulty}, {row.atoms} atoms): {row.formula}"
        )
    console.print(_builds_table(builds[len(SHAPES) :], wide_repeats))
    console.print(
        "ours, Spot (s): parse and build the minimal automaton, ours and Spot's alternating "
        "in each run; guards (s): then every edge's guard as a formula, as `heracles ltl dfa` "
        "prints them."
    )


def _builds_table(rows: list[BuildFigures], repeats: int) -> Table:
    table = Table(
        title=f"Wide conjunctions F a0 & ... & F a(n-1), medians over {repeats} runs",
        title_justify="left",
    )
    for column in ("atoms", "states", "ours s", "Spot s", "÷Spot", "guards s"):
        table.add_column(column, justify="right", no_wrap=True)
    for row in rows:
        table.add_row(
            str(row.atoms),
            str(row.states),
            f"{row.ours_s:.3f}",
            "n/a" if row.spot_s is None else f"{row.spot_s:.3f}",
            "n/a" if row.spot_s is None else f"{row.ours_s / row.spot_s:.2f}",
            f"{row.guards_s:.3f}",
        )
    return table


@bench_app.command("startup")
def startup_bench(
    as_json: bool = typer.Option(False, "--json", help="Print JSON instead of a table."),
    repeats: int = typer.Option(5, "--repeats", min=1, help="Runs per median."),
) -> None:
    """Start-up time of each command that loads no model, each in a fresh interpreter."""
    from heracles_bench import startup

    rows = startup.measure(repeats)
    if as_json:
        typer.echo(json.dumps({"repeats": repeats, "rows": [dataclasses.asdict(r) for r in rows]}))
        return
    table = Table(title=f"Start-up, medians over {repeats} runs", title_justify="left")
    table.add_column("command", no_wrap=True)
    for column in ("wall s", "CPU s", "heavy imports"):
        table.add_column(column, justify="right", no_wrap=True)
    for row in rows:
        table.add_row(
            row.command, f"{row.wall_s:.3f}", f"{row.cpu_s:.3f}", ", ".join(row.heavy) or "-"
        )
    console = Console()
    console.print(table)
    console.print(
        "wall: until the command exits; CPU: user + system time of the command's process, "
        "which a busy machine inflates less. heavy imports: which of "
        f"{', '.join(startup.HEAVY)} the command loaded (python -X importtime)."
    )


@bench_app.command("ground-truth")
def ground_truth_bench_command(
    repeats: int = typer.Option(5, "--repeats", min=1, help="Runs per median."),
    samples: int = typer.Option(20, "--samples", min=1, help="Mission samples for uniqueness."),
) -> None:
    """Reachability, whole-mission ground truth and uniqueness checks on each shipped
    scenario."""
    from heracles_bench import ground_truth as ground_truth_bench

    typer.echo(ground_truth_bench.table(ground_truth_bench.measure(repeats, samples)))


@bench_app.command("world")
def world_bench_command(
    as_json: bool = typer.Option(False, "--json", help="Print JSON instead of a table."),
    repeats: int = typer.Option(3, "--repeats", min=1, help="Runs of each whole plan."),
    scans: int = typer.Option(36, "--scans", min=1, help="Depth scans timed per scenario."),
) -> None:
    """Depth scan, map integration, "go to" and whole-plan times in each shipped scenario."""
    from heracles_bench import world as world_bench

    rows = world_bench.measure(repeats=repeats, scans=scans)
    if as_json:
        typer.echo(json.dumps([dataclasses.asdict(row) for row in rows]))
        return
    typer.echo(world_bench.render(rows))


def _ms(seconds: float) -> str:
    return f"{seconds * 1e3:.2f}"


class ModeName(StrEnum):
    """Scoring modes selectable from the command line."""

    option_likelihood = "option-likelihood"
    length_normalised = "length-normalised"
    letter = "letter"


def _scoring_mode(name: ModeName) -> ScoringMode:
    """The mode object of a command-line mode name (default parameters otherwise)."""
    from core.llm.letter_mcqa import LetterMcqa
    from core.llm.option_likelihood import OptionLikelihood

    if name is ModeName.letter:
        return LetterMcqa()
    return OptionLikelihood(length_normalised=name is ModeName.length_normalised)


ModeOption = Annotated[ModeName, typer.Option("--mode", help="Scoring mode.")]


class Prompts(StrEnum):
    """Which prompt styles the accuracy benchmark measures."""

    both = "both"
    subtask = "subtask"
    mission = "mission"


class Source(StrEnum):
    """Where the accuracy benchmark's missions come from."""

    distribution = "distribution"
    file = "file"


@bench_app.command("accuracy")
def accuracy_bench_command(
    scenario: str = typer.Option(
        "kitchen", "--scenario", help=f"Scenario file or shipped name ({SHIPPED_SCENARIOS})."
    ),
    source: Annotated[
        Source,
        typer.Option("--source", help="Draws from the distributions, or the file's missions."),
    ] = Source.distribution,
    missions: int = typer.Option(10, "--missions", min=1, help="Missions per difficulty."),
    seed: int = typer.Option(1000, "--seed", help="Seed of the evaluation draw."),
    model: str | None = typer.Option(
        None, "--model", help="Model (default: embedded, adapted; embedded-base: pre-trained)."
    ),
    dtype: DtypeOption = "auto",
    templates: Annotated[
        Path | None,
        typer.Option("--templates", help="Prompt template directory (default: the model's)."),
    ] = None,
    json_output: Annotated[bool, typer.Option("--json", help="Print JSON only.")] = False,
    prompts: Annotated[
        Prompts,
        typer.Option("--prompts", help="Sub-task prompts, whole-mission prompts, or both."),
    ] = Prompts.both,
    mode: ModeOption = ModeName.option_likelihood,
) -> None:
    """Per-step top-1 accuracy of the LLM along ground-truth plans, by difficulty."""
    from core.llm.choice import backend_for
    from core.prompt.builder import load_templates
    from core.prompt.style import PromptStyle
    from core.scenario.loader import load
    from core.seeds import ACCURACY
    from heracles_bench import accuracy

    if seed not in ACCURACY:
        raise UserError(
            f"--seed {seed} is not an accuracy seed; the accuracy benchmark draws with seeds in "
            f"[{ACCURACY.start}, {ACCURACY.stop}) (core/seeds.py), apart from calibration, "
            "validation, tuning and training."
        )
    methods = {
        Prompts.both: accuracy.METHODS,
        Prompts.subtask: (PromptStyle.SUBTASKS,),
        Prompts.mission: (PromptStyle.MISSION,),
    }[prompts]
    world = load(scenario)
    groups = accuracy.missions_of(world, source.value, missions, seed)
    scorer = backend_for(model, dtype=dtype)
    chosen = load_templates(templates if templates is not None else scorer.templates)
    scorer.load()
    rows = accuracy.measure(
        scorer, world, groups, templates=chosen, methods=methods, mode=_scoring_mode(mode)
    )
    if json_output:
        typer.echo(json.dumps(accuracy.to_json(rows, scorer.model, world.name, source.value)))
        return
    typer.echo(accuracy.table(rows, scorer.model, world.name))


@bench_app.command("grounding")
def grounding_bench_command(
    scenario: Annotated[
        str | None,
        typer.Option(
            "--scenario",
            help=f"Scenario file or shipped name (default: {SHIPPED_SCENARIOS} and every "
            "held-out file of heracles_bench/heldout).",
        ),
    ] = None,
    texts: int = typer.Option(200, "--texts", min=1, help="Held-out texts per scenario."),
    calibration_m: int = typer.Option(
        100, "--m", min=1, help="(text, goal) pairs the grounding is calibrated on."
    ),
    model: str | None = typer.Option(
        None, "--model", help="Model (default: embedded, adapted; embedded-base: pre-trained)."
    ),
    dtype: DtypeOption = "auto",
    json_output: Annotated[bool, typer.Option("--json", help="Print JSON only.")] = False,
) -> None:
    """Goal grounding of held-out phrasings of every kind: top-1, single-goal sets at 0.95."""
    from core.goal_grounding.calibration import DEFAULT_GROUNDING_ALPHA
    from core.llm.choice import backend_for
    from core.scenario.loader import load
    from heracles_bench import grounding

    worlds = [load(s) for s in grounding.scenarios_of(scenario)]
    scorer = backend_for(model, dtype=dtype)
    scorer.load()
    rows = [
        row
        for world in worlds
        for row in grounding.measure(world, scorer, texts, calibration_m=calibration_m)
    ]
    if json_output:
        document = {
            "model": scorer.model,
            "alpha": DEFAULT_GROUNDING_ALPHA,
            "rows": [dataclasses.asdict(r) for r in rows],
        }
        typer.echo(json.dumps(document))
        return
    typer.echo(grounding.table(rows, scorer.model, DEFAULT_GROUNDING_ALPHA))


@bench_app.command("scoring")
def scoring(
    json_output: Annotated[
        bool, typer.Option("--json", help="Print one JSON object only.")
    ] = False,
    model: LocalModelOption = None,
    mode: ModeOption = ModeName.option_likelihood,
    decisions: Annotated[
        int | None,
        typer.Option("--decisions", min=1, help="Stop after this many decisions (default: all)."),
    ] = None,
    threads: ThreadsOption = None,
    dtypes: Annotated[
        list[str] | None,
        typer.Option(
            "--dtype",
            help="A dtype to measure (repeat for several; default: both, the one auto picks "
            "first). The first one's figures are the JSON's top level.",
        ),
    ] = None,
) -> None:
    """Naive versus KV-cached scoring of kitchen decisions with 17 options, and the floor of
    one token's forward pass, for each dtype, in one run."""
    import torch

    from core.llm.dtype import AUTO, DTYPES, resolved
    from heracles_bench import scoring as bench

    default = resolved(AUTO)
    benches, notes = [], []
    for dtype in dtypes or sorted(DTYPES, key=lambda d: d != default):
        backend = local_backend(model, threads, dtype)
        backend.load()
        benches.append(bench.measure(backend, _scoring_mode(mode), decisions))
        notes.append(f"{backend.dtype} {backend.load_seconds:.1f} s ({backend.origin})")
    if json_output:
        typer.echo(json.dumps(bench.to_json(benches)))
        return
    note = (
        f"Model load: {', '.join(notes)}; device {backend.device}, torch threads "
        f"{torch.get_num_threads()}."
    )
    typer.echo(bench.report(benches, note))


@bench_app.command("paper")
def paper_bench_command(
    quick: bool = typer.Option(
        False, "--quick", help="A few scenarios and draws: a pipeline test (labelled QUICK)."
    ),
    model: str | None = typer.Option(
        None, "--model", help="Model (default: embedded, adapted; embedded-base: pre-trained)."
    ),
    dtype: DtypeOption = "auto",
    out: Annotated[
        Path, typer.Option("--out", help="Directory for the tables, figures and results.json.")
    ] = Path("paper-results"),
    score_cache: Annotated[
        Path | None,
        typer.Option(
            "--score-cache",
            help="SQLite file of cached scores (default: scores/scores.sqlite in the user's "
            "cache).",
        ),
    ] = None,
    threads: ThreadsOption = None,
    scenarios: int = typer.Option(
        111,
        "--scenarios",
        min=21,
        help="Validation scenarios, split as the paper's 25 easy, 15 medium, 71 hard (fewer "
        "than 111 is labelled a reduced run; at least 21, for 20 calibration sequences).",
    ),
    workers: int = typer.Option(
        1,
        "--workers",
        min=1,
        help="Missions scored at once, for a server --model (http://...); the figures do not "
        "depend on it.",
    ),
    server_model: ServerModelOption = "default",
) -> None:
    """The paper's experiments on this model: success, help, accuracy, granularity, runtime."""
    from rich.progress import (
        BarColumn,
        MofNCompleteColumn,
        Progress,
        TaskID,
        TextColumn,
        TimeElapsedColumn,
    )

    from core.cache_dir import cache_root
    from core.llm.cached_backend import CachedBackend, ScoreStore
    from core.llm.choice import backend_for, is_server
    from heracles_bench.paper import experiment, report

    if workers > 1 and not (model and is_server(model)):
        raise UserError(
            f"--workers {workers} needs a server --model (http://.../v1): a local model already "
            "uses every core for one mission (see --threads), so more workers would only "
            "contend for them. Leave --workers out, or start `heracles serve` and pass its URL."
        )
    path = score_cache or cache_root() / "scores" / "scores.sqlite"
    backend = backend_for(model, server_model=server_model, threads=threads, dtype=dtype)
    scorer = CachedBackend(backend, ScoreStore(path))
    settings = experiment.QUICK if quick else experiment.reduced(scenarios)
    console = Console(stderr=True)
    if quick:
        console.print("[bold]QUICK run[/bold]: a few scenarios and draws, to test the pipeline.")
    tasks: dict[str, TaskID] = {}
    with Progress(
        TextColumn("{task.description:<18}"),
        BarColumn(),
        MofNCompleteColumn(),
        TimeElapsedColumn(),
        console=console,
    ) as progress:

        def advance(phase: str, done: int, total: int) -> None:
            if phase not in tasks:
                tasks[phase] = progress.add_task(phase, total=total)
            progress.update(tasks[phase], completed=done, total=total)

        results = experiment.run(scorer, settings, advance, workers=workers)
    written = report.write(results, out)
    typer.echo(report.markdown(results))
    console.print("Wrote " + ", ".join(str(p) for p in written))
