"""Every seed range of the project in one place, so that no two uses of draws ever meet.

A mission draw is fixed by (scenario, distribution, seed, index), and training data is fixed
by its own seed. Evaluation draws (calibration, accuracy, validation, tuning) and training
draws keep disjoint seed ranges; on top of that, training drops every mission and every
prompt that an evaluation draw contains (:mod:`core.finetune.split`), since two seeds can
draw the same small mission ("Deliver the apple to location A") by chance.
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass


@dataclass(frozen=True, slots=True)
class SeedRange:
    """A half-open range of seeds ``[start, stop)`` reserved for one use, and its default."""

    name: str
    start: int
    stop: int
    default: int

    def __post_init__(self) -> None:
        if not self.start <= self.default < self.stop:
            raise ValueError(f"the default seed of {self.name} lies outside its range")

    def __contains__(self, seed: object) -> bool:
        return isinstance(seed, int) and self.start <= seed < self.stop


CALIBRATION = SeedRange("calibration", 0, 1000, 0)
"""Calibration draws of ``heracles run`` and ``heracles calibrate`` (``--seed``)."""

ACCURACY = SeedRange("accuracy", 1000, 2000, 1000)
"""The evaluation draw of ``heracles bench accuracy``."""

VALIDATION = SeedRange("validation", 2000, 3000, 2000)
"""The paper benchmark's validation scenarios (the city's draws use seeds from 2000 up)."""

GROUNDING = SeedRange("grounding", 3000, 3500, 3000)
"""The (text, goal) pairs a goal grounding is calibrated on (:mod:`core.goal_grounding`)."""

GROUNDING_BENCH = SeedRange("grounding-bench", 3500, 4000, 3500)
"""The held-out (text, goal) pairs ``heracles bench grounding`` judges grounding on."""

TUNING = SeedRange("tuning", 7000, 8000, 7000)
"""Draws used to choose prompt templates and training settings."""

TRAINING = SeedRange("training", 100_000, 200_000, 100_000)
"""Training data of ``heracles finetune``: generated rooms, their missions, the data order."""

EVALUATION: tuple[SeedRange, ...] = (CALIBRATION, ACCURACY, VALIDATION, TUNING)
"""Every range whose mission draws are scored to judge a model; training never uses them,
and drops every mission they draw (:mod:`core.finetune.split`)."""

GROUNDINGS: tuple[SeedRange, ...] = (GROUNDING, GROUNDING_BENCH)
"""The ranges of (text, goal) pair draws: single predicates, not missions, so they are not
among :data:`EVALUATION`'s mission draws. Training groundings keep out the pairs a shipped
scenario's calibration draws, and are written in the training phrasings where the benchmark's
are in the held-out ones (:mod:`core.finetune.groundings`)."""

ALL: tuple[SeedRange, ...] = (*EVALUATION, *GROUNDINGS, TRAINING)


def disjoint(ranges: tuple[SeedRange, ...] = ALL) -> bool:
    """Whether no two of ``ranges`` share a seed."""
    ordered = sorted(ranges, key=lambda r: r.start)
    return all(a.stop <= b.start for a, b in itertools.pairwise(ordered))
