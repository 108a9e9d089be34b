"""Calibrating goal grounding on (text, goal) pairs, and the file that keeps it.

The pairs are single predicates drawn over the run's scenario as the ``mixed`` distribution
draws them (every kind: deliveries, groups, openings, being at a place, holding), written
with the training part of the phrasings (:mod:`core.truth.vocabulary`), with seeds of
:data:`core.seeds.GROUNDING`. A pair's non-conformity is ``1 - g(true goal | text)``, 1
when the true goal is not among the text's candidates at all (the lexical step missed it),
and q_bar their finite-sample quantile (:func:`core.conformal.calibrate`). A goal that
holds at the start is never a candidate, so such pairs are not drawn.

The scores depend on the model, the grounding template, the scenario and the draw (seed,
M), not on alpha; they are kept in the user's cache under a key of those, written
atomically and read back as untrusted input, so that only a scenario's first grounding pays
for them.
"""

from __future__ import annotations

import hashlib
import json
import random
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Annotated, Literal

from pydantic import BaseModel, ConfigDict, Field, StrictInt, StrictStr, ValidationError

from core import atomic_file
from core.bounded_read import read_bytes
from core.cache_dir import cache_root
from core.calibration import scenario_digest
from core.conformal import Calibration, calibrate
from core.errors import UserError
from core.goal_grounding.candidates import holds_at_start
from core.goal_grounding.grounder import GroundingTemplate, score_text
from core.llm.backend import ScoringBackend
from core.scenario.model import Goal, Scenario
from core.seeds import GROUNDING
from core.truth import predicate_kinds
from core.truth.distributions import KIND_MIXES
from core.truth.predicate_kinds import Phrasings
from core.truth.vocabulary import phrasings

GROUNDING_M = 100
"""(text, goal) pairs a grounding is calibrated on by default."""

DEFAULT_GROUNDING_ALPHA = 0.05
"""The grounding set holds the meant goal with probability at least 0.95 by default."""

MAX_FILE_BYTES = 16 * 1024 * 1024
"""The largest grounding calibration read; one of 100 pairs is about 20 kB."""

_DRAWS_PER_PAIR = 20
"""How many draws a pair may take before the scenario is found unable to give pairs."""


@dataclass(frozen=True, slots=True)
class Pair:
    """A sub-task text and the goal it was written for."""

    text: str
    goal: Goal


def draw_pairs(
    scenario: Scenario,
    seed: int,
    m: int,
    words: Phrasings | None = None,
) -> tuple[Pair, ...]:
    """``m`` (text, goal) pairs over ``scenario`` with ``seed``, in ``words`` (default: the
    training phrasings); each draw ``index`` is fixed by (scenario, seed, index)."""
    chosen = phrasings(held_out=False) if words is None else words
    pairs: list[Pair] = []
    for index in range(m * _DRAWS_PER_PAIR):
        pair = drawn_pair(
            scenario, random.Random(f"grounding:{scenario.name}:{seed}:{index}"), chosen
        )
        if pair is not None:
            pairs.append(pair)
            if len(pairs) == m:
                return tuple(pairs)
    raise UserError(
        f"Scenario {scenario.name!r} gave only {len(pairs)} of {m} sub-tasks that are not "
        "done at the start; add objects or places to it."
    )


def drawn_pair(scenario: Scenario, rng: random.Random, words: Phrasings) -> Pair | None:
    """One predicate drawn with ``rng`` as the ``mixed`` distribution draws it, in ``words``,
    as a (text, goal) pair; None when its goal holds at the start (nothing to ground)."""
    drawn = predicate_kinds.predicates(scenario, rng, ["p"], KIND_MIXES["mixed"], words)["p"]
    goal = drawn.goal
    if goal is None or holds_at_start(scenario, goal):
        return None
    return Pair(drawn.text, goal)


def true_goal_score(
    scenario: Scenario, pair: Pair, scorer: ScoringBackend, template: GroundingTemplate
) -> float:
    """g(the pair's goal | its text); 0 when the text cannot be grounded or the goal is not
    one of its candidates."""
    try:
        scores = score_text(scenario, pair.text, scorer, template)
    except UserError:
        return 0.0
    return scores.probability_of(pair.goal)


Score = Annotated[float, Field(ge=0.0, le=1.0, allow_inf_nan=False, strict=True)]


class _PairRecord(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True)

    text: StrictStr
    goal: Goal
    score: Score


_PROVENANCE = {"model", "templates", "scenario", "scenario_digest", "seed"}
"""The fields of a grounding calibration that say what its scores were made for."""


class GroundingCalibrationFile(BaseModel):
    """The scores of one draw of pairs, with what they were made for."""

    model_config = ConfigDict(extra="forbid", frozen=True)

    version: Literal[1] = 1
    model: StrictStr
    templates: StrictStr
    """The grounding template's digest."""
    scenario: StrictStr
    scenario_digest: StrictStr
    seed: StrictInt
    pairs: tuple[_PairRecord, ...] = Field(min_length=1)

    def calibration(self, alpha: float) -> Calibration:
        """The conformal threshold of these scores at level ``alpha``."""
        return calibrate([1.0 - p.score for p in self.pairs], alpha)

    def save(self, path: Path) -> None:
        """Write the file atomically."""
        atomic_file.write_text(path, self.model_dump_json(indent=1) + "\n")

    @classmethod
    def read(cls, path: Path) -> GroundingCalibrationFile:
        """Read and check a file :meth:`save` wrote; a damaged one is a :class:`UserError`."""
        data = read_bytes(
            path,
            "grounding calibration",
            MAX_FILE_BYTES,
            "Remove it; the next grounding in this scenario makes it again.",
        )
        try:
            return cls.model_validate_json(data)
        except ValidationError as error:
            first = error.errors()[0]
            where = ".".join(str(part) for part in first["loc"]) or "the file"
            raise UserError(
                f"{path}: not a grounding calibration of version 1 ({first['msg']} "
                f"at {where}); remove it, and the next grounding makes it again."
            ) from None


def grounding_calibration(
    scenario: Scenario,
    scorer: ScoringBackend,
    template: GroundingTemplate,
    *,
    m: int = GROUNDING_M,
    seed: int = GROUNDING.default,
    progress: Callable[[int, int], None] | None = None,
    cache: bool = True,
) -> GroundingCalibrationFile:
    """The grounding scores of ``m`` pairs drawn with ``seed``: the cached ones of this model,
    template and scenario, or computed (``progress`` hears (pairs scored, M)) and cached."""
    if seed not in GROUNDING:
        raise UserError(
            f"Seed {seed} is not a grounding seed; grounding calibrates with seeds in "
            f"[{GROUNDING.start}, {GROUNDING.stop}) (core/seeds.py)."
        )
    empty = GroundingCalibrationFile.model_construct(
        model=scorer.model,
        templates=template.digest,
        scenario=scenario.name,
        scenario_digest=scenario_digest(scenario),
        seed=seed,
    )
    made = empty.model_dump(include=_PROVENANCE)
    key = json.dumps([made, m], sort_keys=True).encode()
    path = cache_root() / "grounding" / f"{hashlib.sha256(key).hexdigest()[:20]}.json"
    if cache and path.is_file():
        try:
            found: GroundingCalibrationFile | None = GroundingCalibrationFile.read(path)
        except UserError:
            found = None
        same = found is not None and found.model_dump(include=_PROVENANCE) == made
        if found is not None and same and len(found.pairs) == m:
            return found
    records = []
    for done, pair in enumerate(draw_pairs(scenario, seed, m)):
        if progress is not None:
            progress(done, m)
        score = min(1.0, max(0.0, true_goal_score(scenario, pair, scorer, template)))
        records.append(_PairRecord(text=pair.text, goal=pair.goal, score=score))
    if progress is not None:
        progress(m, m)
    result = GroundingCalibrationFile.model_validate({**made, "pairs": records})
    if cache:
        path.parent.mkdir(parents=True, exist_ok=True)
        result.save(path)
    return result
