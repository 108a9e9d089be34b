"""Calibration data: the LLM's score of the ground-truth decision along whole missions.

For each calibration mission drawn from a distribution D, the prompts are built along its
ground-truth plan (the prompt grows with the ground-truth decisions and their perception),
and at every step the LLM's confidence in the ground-truth decision is recorded. The
minimum over a mission's steps gives its non-conformity score (``core.conformal``).

HERACLEs prompts sub-task by sub-task, each sub-task's plan padded with "remain idle" to T
as the paper's runs go, or cut at its goal for runs that finish at the goal (``padded``); the
guarantee is the same theorem over the sequences the runs make. The whole-mission baselines
(KnowNo) prompt with the mission in English over the sub-tasks' plans back to back, without
padding: their runs go on to the next sub-task at once and stop when the DFA accepts.

A calibration file (JSON) records what the scores depend on (model, scoring mode,
prompt-template digest, scenario digest, distribution, seed), so a run can refuse one made
for something else.
"""

from __future__ import annotations

import hashlib
import json
from collections.abc import Callable, Sequence
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Any

from core.conformal import Calibration, calibrate, sequence_nonconformity
from core.errors import UserError
from core.llm.score import ScoringMode
from core.llm.scorer import DEFAULT_MODE, ScoringBackend
from core.prompt.builder import PromptBuilder, option_text
from core.prompt.walk import Method, ground_truth_prompts
from core.scenario.model import Mission, Scenario
from core.world.decisions import decisions
from core.world.ground_truth import MissionTruth

FILE_VERSION = 1


@dataclass(frozen=True, slots=True)
class Provenance:
    """What calibration scores depend on; a run checks its own against a file's."""

    method: Method
    model: str
    mode: str
    templates: str
    scenario: str
    scenario_digest: str
    padded: bool = True
    """Whether HERACLEs sub-task sequences were padded to T (files without it were)."""


def scenario_digest(scenario: Scenario) -> str:
    """A digest of the scenario's content (not its file's formatting)."""
    return hashlib.sha256(scenario.model_dump_json().encode()).hexdigest()


@dataclass(frozen=True, slots=True)
class GroundTruthStep:
    """One step along a ground-truth plan: every decision's score and the right one's index."""

    probabilities: tuple[float, ...]
    truth: int

    @property
    def score(self) -> float:
        """g(ground-truth decision | l(t))."""
        return self.probabilities[self.truth]

    @property
    def top1(self) -> bool:
        """Whether the LLM's top-scored decision (first on ties, as the runner takes it) is
        the ground truth."""
        p = self.probabilities
        return max(range(len(p)), key=lambda i: (p[i], -i)) == self.truth


def ground_truth_steps(
    scenario: Scenario,
    mission: Mission,
    scorer: ScoringBackend,
    builder: PromptBuilder,
    *,
    method: Method = "heracles",
    truth: MissionTruth | None = None,
    mode: ScoringMode = DEFAULT_MODE,
    padded: bool = True,
) -> tuple[GroundTruthStep, ...]:
    """The LLM's scores (in ``mode``) at every step of the mission's ground-truth plan
    (HERACLEs sub-tasks padded to T, or cut at their goal)."""
    options = decisions(scenario)
    texts = tuple(option_text(d) for d in options)
    index = {d: i for i, d in enumerate(options)}
    steps = []
    prompts = ground_truth_prompts(
        scenario, mission, builder, method=method, truth=truth, padded=padded
    )
    for prompted in prompts:
        session = scorer.open_session(prompted.prompt)
        for k, decision in enumerate(prompted.plan):
            steps.append(GroundTruthStep(session.score(texts, mode).probabilities, index[decision]))
            if k < len(prompted.appended):
                session.extend(prompted.appended[k])
    return tuple(steps)


def ground_truth_scores(
    scenario: Scenario,
    mission: Mission,
    scorer: ScoringBackend,
    builder: PromptBuilder,
    *,
    method: Method = "heracles",
    padded: bool = True,
) -> tuple[float, ...]:
    """g(ground-truth decision | l(t)) at every step of the mission's ground-truth plan."""
    steps = ground_truth_steps(scenario, mission, scorer, builder, method=method, padded=padded)
    return tuple(step.score for step in steps)


@dataclass(frozen=True, slots=True)
class CalibrationFile:
    """A calibration as saved: the conformal result, its data and its provenance."""

    calibration: Calibration
    provenance: Provenance
    distribution: str
    seed: int
    missions: tuple[str, ...]
    scores: tuple[tuple[float, ...], ...]

    def check(self, expected: Provenance, path: Path) -> None:
        """Refuse a calibration made for another model, mode, template, scenario or method."""
        mine, theirs = asdict(self.provenance), asdict(expected)
        wrong = [key for key in mine if mine[key] != theirs[key]]
        if wrong:
            details = "; ".join(f"{k}: file has {mine[k]!r}, run uses {theirs[k]!r}" for k in wrong)
            raise UserError(
                f"{path}: this calibration was made for a different set-up ({details}). "
                "Calibrate again for this one (heracles calibrate), or run without "
                "--calibration to calibrate first."
            )

    def save(self, path: Path) -> None:
        """Write the file as JSON (refusing to overwrite is the caller's choice)."""
        record: dict[str, Any] = {
            "version": FILE_VERSION,
            "alpha": self.calibration.alpha,
            "m": self.calibration.m,
            "q_bar": self.calibration.q_bar,
            "threshold": self.calibration.threshold,
            "nonconformity": list(self.calibration.nonconformity),
            **asdict(self.provenance),
            "distribution": self.distribution,
            "seed": self.seed,
            "missions": list(self.missions),
            "scores": [list(s) for s in self.scores],
        }
        path.write_text(json.dumps(record, indent=1) + "\n", encoding="utf-8")

    @classmethod
    def read(cls, path: Path) -> CalibrationFile:
        """Read a file written by :meth:`save`; a malformed one is a clear error."""
        try:
            record = json.loads(path.read_text(encoding="utf-8"))
        except FileNotFoundError:
            raise UserError(f"{path}: no such calibration file.") from None
        except (OSError, UnicodeDecodeError, json.JSONDecodeError, RecursionError) as error:
            raise UserError(f"{path}: not a calibration file ({error}).") from None
        if not isinstance(record, dict) or record.get("version") != FILE_VERSION:
            raise UserError(
                f"{path}: not a calibration file of version {FILE_VERSION}; make a new one "
                "with heracles calibrate."
            )
        try:
            known = {key: record[key] for key in Provenance.__dataclass_fields__ if key in record}
            provenance = Provenance(**known)
            calibration = Calibration(
                alpha=float(record["alpha"]),
                nonconformity=tuple(float(r) for r in record["nonconformity"]),
                q_bar=float(record["q_bar"]),
            )
            return cls(
                calibration=calibration,
                provenance=provenance,
                distribution=str(record["distribution"]),
                seed=int(record["seed"]),
                missions=tuple(str(m) for m in record["missions"]),
                scores=tuple(tuple(float(g) for g in s) for s in record["scores"]),
            )
        except (KeyError, TypeError, ValueError, OverflowError) as error:
            raise UserError(f"{path}: the calibration file is incomplete ({error}).") from None


def calibrate_missions(
    scenario: Scenario,
    missions: Sequence[Mission],
    scorer: ScoringBackend,
    builder: PromptBuilder,
    alpha: float,
    *,
    method: Method = "heracles",
    progress: Callable[[int, int], None] | None = None,
    padded: bool = True,
) -> tuple[Calibration, tuple[tuple[float, ...], ...]]:
    """Score every calibration mission's ground truth and compute q_bar at level alpha."""
    scores = []
    for done, mission in enumerate(missions):
        scores.append(
            ground_truth_scores(scenario, mission, scorer, builder, method=method, padded=padded)
        )
        if progress is not None:
            progress(done + 1, len(missions))
    calibration = calibrate([sequence_nonconformity(s) for s in scores], alpha)
    return calibration, tuple(scores)
