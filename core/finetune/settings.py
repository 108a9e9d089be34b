"""How to train: the adapter's shape and the optimiser's schedule, for :mod:`core.finetune.train`.

Kept apart from torch so that ``heracles finetune`` shows these defaults without loading it.
"""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True, slots=True)
class Settings:
    """How to train: the adapter's shape and the optimiser's schedule."""

    rank: int = 16
    lora_alpha: int = 32
    first_layer: int = 0
    """LoRA on this layer and the ones above it. Every layer: with LoRA on the upper half only,
    the adapter never learned to act where the robot stands (docs/finetune.md)."""
    learning_rate: float = 1e-3
    warmup: int = 20
    final_lr_share: float = 0.1
    """The learning rate falls linearly to this share of its peak by the last step."""
    first_weight: float = 1.0
    """Loss weight of each walk's first decision's tokens, against 1 for every other decision.

    The first decision of a sub-task is the one that reads the task and the state; the rest
    mostly follow from the decision before. Weighted 4 (over 1,600 walks) it made the adapter
    surer of its first "go to" steps and left its first "pick up" steps at the class prior
    (docs/finetune.md), so the shipped recipe keeps 1."""
    seed: int = 0
    checkpoint_every: int = 50
    minutes: float | None = None
    """Stop (after a checkpoint) once this much wall time has passed; None: run to the end."""
