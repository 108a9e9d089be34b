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

Its consistency checks find a file edited by hand, but not one edited consistently (every
score floored, q_bar recomputed). So a file this installation writes ends in its Ed25519
signature (:mod:`core.signing`): the last two members are ``"signer"`` (the public key) and
``"signature"``, of the bytes the file would have without them. Reading says whose it is
(:attr:`CalibrationFile.signature`): this installation's, another key's, unsigned (files
from before signatures, still read), or shipped: the package's own calibrations
(``scenarios/calibrations``) are listed by SHA-256 in its ``SHA256SUMS.txt``, and one that
differs from its digest is refused. A signature that does not verify is refused too.
"""

from __future__ import annotations

import hashlib
import json
import math
import re
from collections.abc import Callable, Sequence
from dataclasses import MISSING, asdict, dataclass, field, fields
from importlib import resources
from pathlib import Path
from typing import Any

from core import atomic_file
from core.bounded_read import digest_into, read_bytes
from core.conformal import Calibration, calibrate, inconsistency, sequence_nonconformity
from core.errors import Advice, Setting, UserError
from core.llm.backend import DEFAULT_MODE, ScoringBackend
from core.llm.scoring_mode import ScoringMode
from core.prompt.builder import PromptBuilder, option_text
from core.prompt.style import PromptStyle
from core.prompt.walk import ground_truth_prompts
from core.scenario.model import Mission, Scenario
from core.signing import (
    UNSIGNED,
    Origin,
    Purpose,
    Signature,
    SignatureError,
    fingerprint,
    installation_key,
    signature_of,
    verifies,
)
from core.truth.ground_truth import MissionTruth
from core.world.decisions import decisions

FILE_VERSION = 1

MAX_CALIBRATION_BYTES = 64 * 1024 * 1024
"""The largest calibration file read; one of 20 missions is a few kilobytes, so this holds
many times the largest M a run may ask for."""

SHIPPED_DIGESTS = "SHA256SUMS.txt"
"""The list of the shipped calibrations' SHA-256 digests, in ``sha256sum``'s format."""
_SIGNED_TAIL = re.compile(
    rb',\n "signer": "([0-9a-f]{64})",\n "signature": "([0-9a-f]{128})"\n\}\n\Z'
)


@dataclass(frozen=True, slots=True)
class Provenance:
    """What calibration scores depend on; a run checks its own against a file's."""

    method: PromptStyle
    """The prompt style the scores were made in."""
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
    def top(self) -> int:
        """The LLM's top-scored decision, the first on ties (as the runner takes it)."""
        p = self.probabilities
        return max(range(len(p)), key=lambda i: (p[i], -i))

    @property
    def top1(self) -> bool:
        """Whether the top-scored decision is the ground truth."""
        return self.top == self.truth


def ground_truth_steps(
    scenario: Scenario,
    mission: Mission,
    scorer: ScoringBackend,
    builder: PromptBuilder,
    *,
    method: PromptStyle = PromptStyle.SUBTASKS,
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
    method: PromptStyle = PromptStyle.SUBTASKS,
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
    signature: Signature = field(default=UNSIGNED, compare=False)
    """Where the file read came from, as its signature says (unsigned: not read from one)."""

    def check(self, expected: Provenance, path: Path, alpha: float | None = None) -> None:
        """Refuse a calibration made for another model, mode, template, scenario or method,
        or (given ``alpha``) for another level alpha."""
        mine, theirs = asdict(self.provenance), asdict(expected)
        wrong = [key for key in mine if mine[key] != theirs[key]]
        if wrong:
            details = "; ".join(f"{k}: file has {mine[k]!r}, run uses {theirs[k]!r}" for k in wrong)
            raise UserError(
                f"{path}: this calibration was made for a different set-up ({details}). "
                "Calibrate again for this one (heracles calibrate), or run without this "
                "calibration file to calibrate first.",
                [Setting.CALIBRATION],
            )
        made = self.calibration.alpha
        if alpha is not None and abs(made - alpha) > 1e-12:
            raise UserError(
                f"{path}: calibrated for alpha = {made}, but the run asks for alpha = {alpha}; "
                f"run at alpha = {made} or calibrate again.",
                [Advice(Setting.ALPHA, f"{made}")],
            )

    def save(self, path: Path, *, new: bool = False) -> None:
        """Write the file as JSON, atomically; ``new``: refuse to replace whatever is at
        ``path`` (a file or symbolic link that appeared there since the caller checked it
        with :func:`check_new_file`), which is left as it is."""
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
        try:
            atomic_file.write_bytes(path, signed(json.dumps(record, indent=1)), exclusive=new)
        except FileExistsError:
            raise UserError(
                f"{path}: {_occupant(path)} appeared there since the run started; a "
                "calibration never replaces one, so this one was not written. Move it away "
                "and run again."
            ) from None

    @classmethod
    def read(cls, path: Path) -> CalibrationFile:
        """Read a file written by :meth:`save` and check it; a malformed, out-of-range or
        inconsistent one is a clear error.

        Nothing stored is taken on trust: every number must be in its range, and M, each
        non-conformity score and q_bar must be what the stored ground-truth scores and alpha
        give, since q_bar decides which decisions go through without help.
        """
        record, signature = _calibration_record(path)
        try:
            provenance = _provenance(record)
            if provenance["method"] not in set(PromptStyle):
                raise ValueError(f"'method' must be one of {', '.join(PromptStyle)}")
            provenance["method"] = PromptStyle(provenance["method"])
            made = cls(
                calibration=Calibration(
                    alpha=_finite(record["alpha"], "alpha"),
                    nonconformity=tuple(
                        _finite(r, "nonconformity")
                        for r in _items(record["nonconformity"], "nonconformity")
                    ),
                    q_bar=_finite(record["q_bar"], "q_bar"),
                ),
                provenance=Provenance(**provenance),
                distribution=_string(record["distribution"], "distribution"),
                seed=_whole(record["seed"], "seed"),
                missions=tuple(
                    _string(m, "missions") for m in _items(record["missions"], "missions")
                ),
                scores=tuple(
                    tuple(_finite(g, "scores") for g in _items(sequence, "scores"))
                    for sequence in _items(record["scores"], "scores")
                ),
                signature=signature,
            )
            m, threshold = _whole(record["m"], "m"), _finite(record["threshold"], "threshold")
        except KeyError as error:
            raise UserError(
                f"{path}: the calibration file is incomplete (it has no {error}); make a new "
                "one with heracles calibrate."
            ) from None
        except ValueError as error:
            raise UserError(
                f"{path}: the calibration file is damaged ({error}); make a new one with "
                "heracles calibrate."
            ) from None
        problem = made.contradiction(m, threshold)
        if problem is not None:
            raise UserError(
                f"{path}: the calibration file contradicts itself ({problem}); it was edited "
                "or damaged. Make a new one with heracles calibrate."
            )
        return made

    def contradiction(self, m: int, threshold: float) -> str | None:
        """What contradicts what in this calibration and its file's stored ``m`` and
        ``threshold``, as a phrase; None when everything is what the scores give."""
        c = self.calibration
        if len({m, c.m, len(self.missions), len(self.scores)}) > 1:
            return (
                f"M = {m}, with {c.m} non-conformity scores, {len(self.missions)} missions "
                f"and {len(self.scores)} score sequences; all four must be equal"
            )
        for number, (sequence, r) in enumerate(zip(self.scores, c.nonconformity, strict=True)):
            if not sequence or any(not 0.0 <= g <= 1.0 for g in sequence):
                return f"score sequence {number + 1} is empty or has a score outside [0, 1]"
            if not math.isclose(r, sequence_nonconformity(sequence), abs_tol=1e-12):
                return (
                    f"non-conformity score {number + 1} is {r}, but its scores give "
                    f"{sequence_nonconformity(sequence)}"
                )
        wrong = inconsistency(c)
        if wrong is not None:
            return wrong
        if not math.isclose(threshold, c.threshold, abs_tol=1e-12):
            return f"threshold = {threshold}, but 1 - q_bar = {c.threshold}"
        return None


def check_new_file(path: Path, remedy: str) -> None:
    """Refuse, before any work, a path where a new calibration file cannot go: something is
    there already (writing would lose that file, or through a symbolic link the file it points
    to), or its folder is missing or takes no new file. ``remedy`` ends the sentence: what the
    user can do."""
    if path.is_symlink() or path.exists():
        raise UserError(
            f"{path}: {_occupant(path)} is there already, and a calibration never replaces "
            f"one; {remedy}"
        )
    atomic_file.check_folder(path, "calibration")


def _occupant(path: Path) -> str:
    """What is at ``path``, as the subject of a sentence."""
    if path.is_symlink():
        return "a symbolic link"
    return "a folder" if path.is_dir() else "a file"


def _provenance(record: dict[str, Any]) -> dict[str, Any]:
    """The provenance fields of a file's record, by :class:`Provenance`'s own fields: each a
    JSON scalar (a field with a default may be missing, from a file older than the field).
    Their values need no further check here: :meth:`CalibrationFile.check` compares every
    one with the run's."""
    found: dict[str, Any] = {}
    for declared in fields(Provenance):
        if declared.name not in record and declared.default is not MISSING:
            continue
        value = record[declared.name]
        if not isinstance(value, str | int | float | bool | None):
            raise ValueError(f"{declared.name!r} must be text or a number, not {value!r:.40}")
        found[declared.name] = value
    return found


_CALIBRATION_ADVICE = "Give the path of a file that heracles calibrate wrote."


def file_digest(path: Path) -> str:
    """The SHA-256 of a calibration file's bytes, read in chunks, refused as
    :meth:`CalibrationFile.read` refuses a file that is not one."""
    hashed = hashlib.sha256()
    digest_into(hashed, path, "calibration file", MAX_CALIBRATION_BYTES, _CALIBRATION_ADVICE)
    return hashed.hexdigest()


def _calibration_record(path: Path) -> tuple[dict[str, Any], Signature]:
    """The JSON object in a calibration file of this version, and whose the file is."""
    data = read_bytes(path, "calibration file", MAX_CALIBRATION_BYTES, _CALIBRATION_ADVICE)
    try:
        record = json.loads(data)
    except (ValueError, RecursionError) as error:
        raise UserError(f"{path}: not a calibration file ({str(error)[:200]}).") from None
    if not isinstance(record, dict) or record.get("version") != FILE_VERSION:
        raise UserError(
            f"{path}: not a calibration file of version {FILE_VERSION}; make a new one "
            "with heracles calibrate."
        )
    shipped = shipped_digest(path)
    if shipped is not None:
        if hashlib.sha256(data).hexdigest() != shipped:
            raise SignatureError(
                f"{path}: this calibration ships with heracles, but it is not the file that "
                f"shipped (its SHA-256 differs from the one in {SHIPPED_DIGESTS} beside it): "
                "it was changed after installation, so it is refused. Reinstall heracles, or "
                "remake the shipped calibrations with make calibrations."
            )
        if "signature" in record or "signer" in record:
            signer_of(path, data)  # a signature there must verify all the same
        return record, Signature(Origin.SHIPPED)
    signs = "signature" in record or "signer" in record
    return record, signature_of(signer_of(path, data) if signs else None)


def signed(text: str) -> bytes:
    """A calibration file's JSON text (``json.dumps(..., indent=1)``, ending in ``}``) as
    the file is written: signed by this installation, with a final newline."""
    key = installation_key()
    unsigned = (text + "\n").encode("utf-8")
    signature = key.sign(Purpose.CALIBRATION, unsigned)
    tail = f',\n "signer": "{key.public}",\n "signature": "{signature}"\n}}\n'
    return text[: text.rindex("\n}")].encode("utf-8") + tail.encode("ascii")


def signer_of(path: Path, data: bytes) -> str:
    """The public key (hex) under which the signature that ends ``data`` (the content of the
    calibration file ``path``) verifies; a SignatureError when it is not there as
    :func:`signed` writes it or does not verify."""
    found = _SIGNED_TAIL.search(data)
    if found is None:
        raise SignatureError(
            f"{path}: the calibration file has a signature, but not as heracles writes one "
            "(the last two members, signer then signature, as heracles formats them): the "
            "file was rewritten after it was signed, so it is refused. Make a new one with "
            "heracles calibrate."
        )
    signer = found[1].decode()
    unsigned = data[: found.start()] + b"\n}\n"
    if not verifies(signer, found[2].decode(), Purpose.CALIBRATION, unsigned):
        raise SignatureError(
            f"{path}: the calibration file's signature does not verify under the key it names "
            f"({fingerprint(signer)}): the file was changed after it was signed, so it is "
            "refused. Make a new one with heracles calibrate."
        )
    return signer


def shipped_folder() -> Path:
    """Where the package's own calibrations are (``scenarios/calibrations``)."""
    return Path(str(resources.files("scenarios") / "calibrations"))


def shipped_digest(path: Path) -> str | None:
    """The SHA-256 the package lists for ``path``, when it is one of the shipped
    calibrations; None for any other file (also one put in that folder afterwards)."""
    folder = shipped_folder()
    try:
        resolved = path.resolve()
        if resolved.parent != folder.resolve():
            return None
        listing = (folder / SHIPPED_DIGESTS).read_text(encoding="ascii")
    except (OSError, UnicodeDecodeError):
        return None
    for line in listing.splitlines():
        digest, _, name = line.partition("  ")
        if name == resolved.name:
            return digest
    return None


def _items(value: Any, what: str) -> list[Any]:
    if not isinstance(value, list):
        raise ValueError(f"{what!r} must be a list, not {value!r:.40}")
    return value


def finite_number(value: Any) -> float | None:
    """A JSON value as a finite float; None for anything else (booleans, strings, NaN,
    infinities and integers too large for a float)."""
    if isinstance(value, bool) or not isinstance(value, int | float):
        return None
    try:
        number = float(value)
    except OverflowError:
        return None
    return number if math.isfinite(number) else None


def _finite(value: Any, what: str) -> float:
    number = finite_number(value)
    if number is None:
        raise ValueError(f"{what!r} must be a finite number, not {value!r:.40}")
    return number


def _whole(value: Any, what: str) -> int:
    if isinstance(value, bool) or not isinstance(value, int):
        raise ValueError(f"{what!r} must be an integer, not {value!r:.40}")
    return value


def _string(value: Any, what: str) -> str:
    if not isinstance(value, str):
        raise ValueError(f"{what!r} must be text, not {value!r:.40}")
    return value


def calibrate_missions(
    scenario: Scenario,
    missions: Sequence[Mission],
    scorer: ScoringBackend,
    builder: PromptBuilder,
    alpha: float,
    *,
    method: PromptStyle = PromptStyle.SUBTASKS,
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
