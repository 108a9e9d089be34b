"""LoRA fine-tuning of the scoring model on training walks, on the CPU or any accelerator.

One walk is one sequence: a single forward and backward pass covers all its decisions, and
the loss is the weighted mean cross-entropy of the decision tokens only (each option's text
after "Step k:", the tokens the scorer scores; the first decision weighted as
:attr:`Settings.first_weight` says). Logits are computed at those positions only, which
spares the vocabulary projection of every other token. LoRA adapters (peft) sit on the
attention and MLP projections of every layer from :attr:`Settings.first_layer` up (by default
all of them: on the upper half only, which let the backward pass stop half-way down, the
adapter never learned to act where the robot stands).

The loop runs under Hugging Face Accelerate: on a 2-core CPU as it is, and unchanged on one
GPU or several with ``accelerate launch``. bf16 autocast is used where the CPU (or GPU) has
native bf16 matrix support. Training is deterministic for a given seed and data: the data
order is fixed by the recipe, the adapter's initialisation by the seed. A checkpoint
(adapter, optimiser, schedule, step) is written every few steps, so a killed run resumes
where it was with ``resume=True``.
"""

from __future__ import annotations

import hashlib
import json
import math
import time
from collections.abc import Callable, Sequence
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Any

import torch

from core import atomic_file
from core.errors import UserError
from core.finetune.data import Walk
from core.finetune.groundings import TrainingGrounding
from core.finetune.settings import Settings
from core.llm.dtype import native_bf16

TARGET_MODULES = ("q_proj", "k_proj", "v_proj", "o_proj", "gate_proj", "up_proj", "down_proj")
CHECKPOINT = "checkpoint"


@dataclass(frozen=True, slots=True)
class TokenWalk:
    """A walk as token ids, and the positions the loss is taken on with their weights."""

    ids: tuple[int, ...]
    targets: tuple[tuple[int, float], ...]
    """``(position, weight)`` of every decision token, in order."""


@dataclass(frozen=True, slots=True)
class Progress:
    """Where training stands, for a progress bar."""

    step: int
    total: int
    loss: float
    """Mean loss over the last steps."""
    elapsed: float
    """Seconds of this process's training so far."""


@dataclass(frozen=True, slots=True)
class Result:
    """What a training run did."""

    steps: int
    total: int
    final_loss: float
    seconds: float


def encode(
    tokenizer: Any, walk: Walk | TrainingGrounding, first_weight: float = 1.0
) -> TokenWalk | None:
    """The walk's tokens, and the tokens that make up its decisions, the first decision's
    weighted ``first_weight``.

    Each decision's span must start and end on token boundaries, as it does when the scorer
    scores the option after the prompt; a walk where one does not is returned as None.
    """
    encoded = tokenizer(walk.text, return_offsets_mapping=True)
    ids: list[int] = encoded["input_ids"]
    offsets: list[tuple[int, int]] = encoded["offset_mapping"]
    starts = {start: i for i, (start, _) in enumerate(offsets)}
    ends = {end: i for i, (_, end) in enumerate(offsets)}
    targets: list[tuple[int, float]] = []
    for index, (start, end) in enumerate(walk.targets):
        if start not in starts or end not in ends or starts[start] == 0:
            return None
        weight = first_weight if index == 0 else 1.0
        targets.extend((position, weight) for position in range(starts[start], ends[end] + 1))
    return TokenWalk(tuple(ids), tuple(targets))


def lora_config(settings: Settings, layers: int) -> Any:
    """The peft LoRA configuration of these settings for a model of ``layers`` layers."""
    from peft import LoraConfig

    if not 0 <= settings.first_layer < layers:
        raise UserError(
            f"--first-layer {settings.first_layer} is not a layer of this model, which has "
            f"layers 0 to {layers - 1}."
        )
    return LoraConfig(
        r=settings.rank,
        lora_alpha=settings.lora_alpha,
        lora_dropout=0.0,
        bias="none",
        target_modules=list(TARGET_MODULES),
        layers_to_transform=list(range(settings.first_layer, layers)),
        task_type="CAUSAL_LM",
    )


def train(
    model: Any,
    sequences: Sequence[TokenWalk],
    settings: Settings,
    out: Path,
    *,
    resume: bool = False,
    progress: Callable[[Progress], None] | None = None,
) -> tuple[Any, Result]:
    """Train LoRA adapters on ``model`` over ``sequences`` in order; the peft model and result.

    Checkpoints go to ``out / "checkpoint"``; with ``resume`` the run continues from the one
    there (which must have been made with the same settings and data).
    """
    from accelerate import Accelerator
    from peft import get_peft_model

    torch.manual_seed(settings.seed)
    accelerator = Accelerator(mixed_precision="bf16" if native_bf16() else "no")
    model.config.use_cache = False
    peft_model = get_peft_model(model, lora_config(settings, model.config.num_hidden_layers))
    parameters = [p for p in peft_model.parameters() if p.requires_grad]
    optimizer = torch.optim.AdamW(parameters, lr=settings.learning_rate, weight_decay=0.0)
    total = len(sequences)
    schedule = torch.optim.lr_scheduler.LambdaLR(optimizer, _shape(settings, total))
    peft_model, optimizer, schedule = accelerator.prepare(peft_model, optimizer, schedule)
    fingerprint = _data_fingerprint(sequences, settings)
    start = _load_checkpoint(out, fingerprint, peft_model, optimizer, schedule) if resume else 0
    peft_model.train()
    began, step = time.monotonic(), start
    recent: list[float] = []
    for step in range(start, total):
        loss = _step(accelerator, peft_model, optimizer, schedule, sequences[step])
        recent = [*recent[-49:], loss]
        elapsed = time.monotonic() - began
        if progress is not None:
            progress(Progress(step + 1, total, sum(recent) / len(recent), elapsed))
        over = settings.minutes is not None and elapsed > settings.minutes * 60
        if (step + 1) % settings.checkpoint_every == 0 or over:
            _save_checkpoint(out, fingerprint, step + 1, peft_model, optimizer, schedule)
        if over:
            break
    done = min(step + 1, total) if total else 0
    final = sum(recent) / len(recent) if recent else math.nan
    unwrapped = accelerator.unwrap_model(peft_model)
    return unwrapped, Result(done, total, final, time.monotonic() - began)


def _shape(settings: Settings, total: int) -> Callable[[int], float]:
    """Linear warm-up, then a linear fall to ``final_lr_share`` at the last step."""
    warmup = max(1, min(settings.warmup, total // 4))

    def share(step: int) -> float:
        if step < warmup:
            return (step + 1) / warmup
        remaining = max(1, total - warmup)
        done = min(1.0, (step - warmup) / remaining)
        return 1.0 - (1.0 - settings.final_lr_share) * done

    return share


def walk_loss(model: Any, sequence: TokenWalk, device: Any = "cpu") -> torch.Tensor:
    """The weighted mean cross-entropy of a walk's decision tokens, each predicted from the
    position before it; logits are computed at those positions only."""
    ids = torch.tensor([sequence.ids], device=device)
    positions = torch.tensor([p for p, _ in sequence.targets], device=device)
    weights = torch.tensor([w for _, w in sequence.targets], device=device)
    logits = model(input_ids=ids, logits_to_keep=positions - 1).logits[0]
    losses = torch.nn.functional.cross_entropy(logits.float(), ids[0, positions], reduction="none")
    return (losses * weights).sum() / weights.sum()


def _step(
    accelerator: Any, model: Any, optimizer: Any, schedule: Any, sequence: TokenWalk
) -> float:
    with accelerator.autocast():
        loss = walk_loss(model, sequence, accelerator.device)
    accelerator.backward(loss)
    optimizer.step()
    schedule.step()
    optimizer.zero_grad(set_to_none=True)
    return float(loss.detach())


def _data_fingerprint(sequences: Sequence[TokenWalk], settings: Settings) -> str:
    """What a checkpoint must have been made with: the settings (less the time budget) and
    every sequence."""
    digest = hashlib.sha256(json.dumps(asdict(settings) | {"minutes": None}).encode())
    for sequence in sequences:
        digest.update(json.dumps([sequence.ids, sequence.targets]).encode())
    return digest.hexdigest()


def _save_checkpoint(  # noqa: PLR0917 (what a checkpoint holds)
    out: Path, fingerprint: str, step: int, model: Any, optimizer: Any, schedule: Any
) -> None:
    """Write the checkpoint beside the last one, then swap it in (a kill leaves one whole)."""
    from peft import get_peft_model_state_dict

    directory = out / CHECKPOINT
    directory.mkdir(parents=True, exist_ok=True)
    state = {
        "adapter": get_peft_model_state_dict(model),
        "optimizer": optimizer.state_dict(),
        "schedule": schedule.state_dict(),
        "rng": torch.get_rng_state(),
    }
    with atomic_file.replacing(directory / "state.pt") as temporary:
        torch.save(state, temporary)
    meta = {"step": step, "fingerprint": fingerprint}
    atomic_file.write_text(directory / "meta.json", json.dumps(meta))


def _load_checkpoint(out: Path, fingerprint: str, model: Any, optimizer: Any, schedule: Any) -> int:
    """Restore the checkpoint in ``out``; the step it was taken after."""
    from peft import set_peft_model_state_dict

    directory = out / CHECKPOINT
    try:
        meta = json.loads((directory / "meta.json").read_text(encoding="utf-8"))
        state = torch.load(directory / "state.pt", weights_only=True)
    except (OSError, ValueError, RuntimeError) as error:
        raise UserError(
            f"{directory}: no usable checkpoint to resume from ({error}); start afresh without "
            "--resume."
        ) from None
    if meta.get("fingerprint") != fingerprint:
        raise UserError(
            f"{directory}: this checkpoint was made with other data or settings; resume with "
            "the same options as the run that wrote it, or start afresh without --resume."
        )
    set_peft_model_state_dict(model, state["adapter"])
    optimizer.load_state_dict(state["optimizer"])
    schedule.load_state_dict(state["schedule"])
    torch.set_rng_state(state["rng"])
    return int(meta["step"])
