"""``heracles finetune``: make the data, train, write the adapter and its manifest, check it.

The adapter directory gets the tensors, the config, the templates it was trained with and a
manifest: the base model's fingerprint, the data recipe and seeds, the templates' digest,
the settings, steps, final loss, the held-out accuracy, the wall time and the command line.
The held-out accuracy is the per-step top-1 of the adapted model, loaded from the written
directory exactly as a run loads it, on rooms and phrasings that never enter training.
"""

from __future__ import annotations

import os
import platform
import shutil
import time
from collections.abc import Callable
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Any

from core import atomic_file
from core.calibration import GroundTruthStep, ground_truth_steps
from core.errors import UserError
from core.finetune import rooms, train
from core.finetune.data import training_walks
from core.finetune.groundings import interleaved, training_groundings
from core.finetune.manifest import Manifest
from core.finetune.recipe import Recipe
from core.finetune.settings import Settings
from core.goal_grounding.calibration import draw_pairs
from core.goal_grounding.grounder import load_grounding_template, score_text
from core.llm import adapter
from core.llm.dtype import native_bf16
from core.llm.transformers_backend import TransformersBackend
from core.prompt.builder import PromptBuilder, PromptTemplates, load_templates
from core.seeds import ACCURACY, GROUNDING_BENCH
from core.truth.distributions import draw
from core.truth.vocabulary import phrasings
from core.world.decisions import decisions

HELD_OUT = phrasings(held_out=True)


@dataclass(frozen=True, slots=True)
class Job:
    """One ``heracles finetune`` run."""

    out: Path
    recipe: Recipe
    settings: Settings
    templates: Path
    """The templates to train with (copied into the adapter)."""
    resume: bool = False
    threads: int | None = None
    """torch CPU threads; None: the back end's default (one per core but one)."""
    held_out_rooms: int = 6
    """Held-out rooms checked after training, one mission of each difficulty each."""
    command: str = ""


Report = Callable[[str], None]


def finetune(job: Job, progress: Callable[[train.Progress], None] | None, say: Report) -> Manifest:
    """Run ``job``; the manifest it wrote."""
    began = time.monotonic()
    templates = load_templates(job.templates)
    job.out.mkdir(parents=True, exist_ok=True)
    base = TransformersBackend(None, threads=job.threads)
    say("Loading the base model ...")
    base.load()
    model, tokenizer = base.loaded()
    say(f"Making {job.recipe.walks} training walks over {job.recipe.rooms} rooms ...")
    walks = training_walks(job.recipe, templates)
    grounding = load_grounding_template(job.templates)
    if job.recipe.groundings:
        say(f"Making {job.recipe.groundings} training groundings ...")
    groundings = training_groundings(job.recipe, grounding)
    examples = interleaved(walks, groundings, job.recipe.seed)
    encoded = [train.encode(tokenizer, e, job.settings.first_weight) for e in examples]
    sequences = [s for s in encoded if s is not None]
    tokens = sum(len(s.ids) for s in sequences)
    learnt = f", {len(groundings)} of them groundings" if groundings else ""
    say(f"{len(sequences)} sequences{learnt}, {tokens} tokens; training ...")
    peft_model, result = train.train(
        model, sequences, job.settings, job.out, resume=job.resume, progress=progress
    )
    write_adapter(job.out, peft_model, base, job.settings, job.templates)
    say("Checking the written adapter on held-out rooms and phrasings ...")
    checked = TransformersBackend(None, adapter=job.out, threads=job.threads)
    held_out = held_out_accuracy(checked, job.held_out_rooms)
    if groundings:
        held_out |= held_out_grounding(checked, job.held_out_rooms)
    manifest = Manifest(
        model=adapter.model_name(base.base_model, job.out),
        base_model=base.base_model,
        base_fingerprint=base.base_fingerprint(),
        recipe=job.recipe.as_json(),
        templates_digest=templates.digest,
        settings=asdict(job.settings) | {"targets": list(train.TARGET_MODULES)},
        bf16_autocast=native_bf16(),
        walks=len(sequences),
        walks_skipped=len(encoded) - len(sequences),
        tokens=tokens,
        steps=result.steps,
        steps_planned=result.total,
        final_loss=result.final_loss,
        train_seconds=round(result.seconds, 1),
        wall_seconds=round(time.monotonic() - began, 1),
        held_out=held_out,
        command=job.command,
        machine=f"{platform.machine()}, {os.cpu_count() or 1} cores",
    )
    manifest.write(job.out)
    return manifest


def write_adapter(
    out: Path,
    peft_model: Any,
    base: TransformersBackend,
    settings: Settings,
    templates: Path,
) -> None:
    """The LoRA tensors (keyed by module path), the config and a copy of the templates."""
    from peft import get_peft_model_state_dict
    from safetensors.torch import save_file

    state = get_peft_model_state_dict(peft_model)
    prefix = "base_model.model."
    tensors = {
        key.removeprefix(prefix): value.detach().float().contiguous()
        for key, value in state.items()
    }
    with atomic_file.replacing(out / adapter.TENSORS) as temporary:
        save_file(tensors, str(temporary))
    adapter.write_config(
        out,
        adapter.AdapterConfig(
            rank=settings.rank,
            alpha=settings.lora_alpha,
            base=base.base_model,
            base_fingerprint=base.base_fingerprint(),
        ),
    )
    target = out / adapter.TEMPLATES
    if target.resolve() != templates.resolve():
        shutil.rmtree(target, ignore_errors=True)
        shutil.copytree(templates, target)


HELD_OUT_DRAWS = (("easy", 1), ("medium", 1), ("hard", 1), ("mixed", 2))
"""What the held-out check draws in each room: one mission of each difficulty (deliveries),
and two of the paper's mix over every kind of predicate."""


def held_out_accuracy(scorer: TransformersBackend, count: int) -> dict[str, float | int]:
    """Per-step top-1 with sub-task prompts on ``count`` held-out rooms (the draws of
    :data:`HELD_OUT_DRAWS`, each with a unique plan, in the held-out phrasings), as the
    adapted model scores them."""
    scorer.load()
    steps: list[GroundTruthStep] = []
    templates: PromptTemplates = load_templates(scorer.templates)
    for index in range(count):
        room = rooms.room(ACCURACY.default + index, held_out=True)
        builder = PromptBuilder(room, decisions(room), templates)
        for distribution, n in HELD_OUT_DRAWS:
            try:
                drawn = draw(
                    room, distribution, ACCURACY.default, n, unique_only=True, phrasings=HELD_OUT
                )
            except UserError:
                continue
            for each in drawn:
                steps.extend(ground_truth_steps(room, each.sample.mission, scorer, builder))
    top1 = sum(s.top1 for s in steps) / len(steps) if steps else float("nan")
    return {"rooms": count, "steps": len(steps), "top1": round(top1, 4)}


HELD_OUT_GROUNDINGS = 10
"""Texts the held-out grounding check draws in each held-out room."""


def held_out_grounding(scorer: TransformersBackend, count: int) -> dict[str, float | int]:
    """Grounding top-1 (the best-scored candidate is the text's goal) on ``count`` held-out
    rooms, :data:`HELD_OUT_GROUNDINGS` texts each in the held-out phrasings, with the model's
    own grounding template."""
    scorer.load()
    template = load_grounding_template(scorer.templates)
    right = total = 0
    for index in range(count):
        room = rooms.room(ACCURACY.default + index, held_out=True)
        for pair in draw_pairs(room, GROUNDING_BENCH.default, HELD_OUT_GROUNDINGS, HELD_OUT):
            try:
                scores = score_text(room, pair.text, scorer, template)
            except UserError:
                scores = None
            total += 1
            right += scores is not None and scores.best_is(pair.goal)
    top1 = right / total if total else float("nan")
    return {"grounding_texts": total, "grounding_top1": round(top1, 4)}
