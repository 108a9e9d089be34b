"""``heracles finetune``: train the scoring model's LoRA adapter on simulator ground truth."""

from __future__ import annotations

import shlex
import sys
from pathlib import Path
from typing import Annotated

import typer

from core.finetune.recipe import Recipe
from core.finetune.recipe import templates as recipe_templates
from core.finetune.settings import Settings
from core.seeds import TRAINING

RECIPE, SETTINGS = Recipe(), Settings()
"""The defaults the options show: the shipped recipe's and settings'."""


def finetune(
    out: Annotated[
        Path, typer.Option("--out", help="Directory the adapter, manifest and checkpoint go to.")
    ] = Path("out/adapter"),
    walks: Annotated[int, typer.Option("--walks", min=1, help="Training walks (steps).")] = (
        RECIPE.walks
    ),
    rooms: Annotated[int, typer.Option("--rooms", min=1, help="Generated rooms.")] = RECIPE.rooms,
    groundings: Annotated[
        int,
        typer.Option(
            "--groundings", min=0, help="Goal groundings learnt beside the walks (0: none)."
        ),
    ] = RECIPE.groundings,
    seed: Annotated[
        int,
        typer.Option("--seed", help=f"Training seed, in [{TRAINING.start}, {TRAINING.stop})."),
    ] = RECIPE.seed,
    minutes: Annotated[
        float | None,
        typer.Option("--minutes", min=0.1, help="Stop after this much training time."),
    ] = None,
    resume: Annotated[
        bool, typer.Option("--resume", help="Continue from the checkpoint in --out.")
    ] = False,
    rank: Annotated[int, typer.Option("--rank", min=1, help="LoRA rank r.")] = SETTINGS.rank,
    first_layer: Annotated[
        int, typer.Option("--first-layer", min=0, help="LoRA on this layer and above.")
    ] = SETTINGS.first_layer,
    learning_rate: Annotated[float, typer.Option("--lr", min=1e-7, help="Peak learning rate.")] = (
        SETTINGS.learning_rate
    ),
    first_weight: Annotated[
        float,
        typer.Option(
            "--first-weight", min=0.1, help="Loss weight of each walk's first decision (others 1)."
        ),
    ] = SETTINGS.first_weight,
    mission_share: Annotated[
        float,
        typer.Option("--mission-share", min=0.0, max=1.0, help="Share of whole-mission walks."),
    ] = RECIPE.mission_share,
    templates: Annotated[
        Path | None,
        typer.Option(
            "--templates", help="Templates to train with (default: core/finetune/templates)."
        ),
    ] = None,
    threads: Annotated[
        int | None,
        typer.Option(
            "--threads", min=1, help="torch CPU threads (1 is fastest on a busy 2-core machine)."
        ),
    ] = None,
    held_out_rooms: Annotated[
        int, typer.Option("--held-out-rooms", min=0, help="Held-out rooms checked after.")
    ] = 6,
) -> None:
    """Train a LoRA adapter for the embedded model on the simulator's ground-truth plans.

    The adapter goes to --out with its manifest; pass that directory as --model to use it.
    """
    from rich.progress import (
        BarColumn,
        Progress,
        TextColumn,
        TimeElapsedColumn,
        TimeRemainingColumn,
    )

    from core.finetune.pipeline import Job
    from core.finetune.pipeline import finetune as run_job
    from core.finetune.train import Progress as Step

    job = Job(
        out=out,
        recipe=Recipe(
            walks=walks,
            rooms=rooms,
            seed=seed,
            mission_share=mission_share,
            groundings=groundings,
        ),
        settings=Settings(
            rank=rank,
            lora_alpha=2 * rank,
            first_layer=first_layer,
            learning_rate=learning_rate,
            first_weight=first_weight,
            seed=seed,
            minutes=minutes,
        ),
        templates=templates or recipe_templates(),
        resume=resume,
        threads=threads,
        held_out_rooms=held_out_rooms,
        command=shlex.join(["heracles", *sys.argv[1:]]),
    )
    columns = (
        TextColumn("training"),
        BarColumn(),
        TextColumn("{task.completed}/{task.total} steps, loss {task.fields[loss]}"),
        TimeElapsedColumn(),
        TextColumn("ETA"),
        TimeRemainingColumn(),
    )
    with Progress(*columns, transient=False) as bar:
        task = bar.add_task("train", total=walks + groundings, loss="-")

        def update(progress: Step) -> None:
            loss = f"{progress.loss:.3f}"
            bar.update(task, completed=progress.step, total=progress.total, loss=loss)
            if not bar.console.is_terminal and progress.step % 50 == 0:
                bar.console.print(
                    f"step {progress.step}/{progress.total}, loss {loss}, "
                    f"{progress.elapsed / 60:.1f} min"
                )

        manifest = run_job(job, update, bar.console.print)
    held = manifest.held_out
    typer.echo(
        f"Wrote the adapter to {out} ({manifest.steps} of {manifest.steps_planned} steps, "
        f"final loss {manifest.final_loss:.3f}, {manifest.train_seconds:.0f} s of training). "
        f"Held-out top-1: {held['top1']:.1%} over {held['steps']} steps. "
        f"Use it with --model {out}."
    )
