"""Where a run's calibration comes from: a file named for it, a stored draw (the user's
cache of an earlier run's, or one shipped with the package), or a draw scored now.

The scores depend on what the :class:`~core.calibration.Provenance` records (model, scoring
mode, templates, scenario, prompt style, padding) and on the draw (distribution, seed, M),
not on alpha, so a stored draw serves any alpha: its q_bar is computed again at the run's.
A draw scored here is kept in the user's cache, so only the first run of a set-up and draw
pays for it. Calibrations of the default model on the shipped scenarios ship with the
package (``scenarios/calibrations``, made by ``make calibrations``) and serve as a first
cache entry, checked like any calibration file (also against their ``SHA256SUMS.txt``).
"""

from __future__ import annotations

import hashlib
import json
from collections.abc import Callable
from dataclasses import asdict, dataclass, replace
from pathlib import Path

from core.cache_dir import cache_root
from core.calibration import CalibrationFile, Provenance, calibrate_missions, shipped_folder
from core.conformal import calibrate, sequence_nonconformity
from core.errors import UserError
from core.llm.backend import ScoringBackend
from core.prompt.builder import PromptBuilder
from core.scenario.model import Scenario
from core.signing import SignatureError
from core.truth.distributions import draw


@dataclass(frozen=True, slots=True)
class CalibrationDraw:
    """The calibration missions: ``m`` of them drawn from the scenario's distribution
    ``distribution`` with ``seed``."""

    scenario: Scenario
    distribution: str
    seed: int
    m: int


@dataclass(frozen=True, slots=True)
class CalibrationRequest:
    """What a run's calibration must be: made for ``provenance`` on ``draw``, at ``alpha``."""

    draw: CalibrationDraw
    provenance: Provenance
    alpha: float
    given: Path | None = None
    """A calibration file to read and check instead of any stored or new draw."""
    out: Path | None = None
    """Where a calibration computed or reused from a store is also written; never over
    another file."""


def calibration_source(request: CalibrationRequest) -> Path | None:
    """The file the calibration will be read from: the given one, the user's cached draw or
    a shipped one; None when it must be computed (for front ends to say which)."""
    if request.given is not None:
        return request.given
    found = _stored_draw(request, cache=True)
    return None if found is None else found[0]


def calibration_for(
    request: CalibrationRequest,
    scorer: ScoringBackend,
    builder: PromptBuilder,
    progress: Callable[[int, int], None] | None = None,
    *,
    cache: bool = True,
) -> CalibrationFile:
    """The calibration: the given file, read and checked; a stored draw at the request's
    alpha; or the draw computed on missions drawn from D, and cached.

    ``cache=False`` neither reads nor writes the user's cache (a shipped draw still serves).
    When computing, ``progress`` hears (missions scored, M): (0, M) before the draw, so a
    front end shows the count from the start, then after each mission.
    """
    if request.given is not None:
        loaded = CalibrationFile.read(request.given)
        loaded.check(request.provenance, request.given, request.alpha)
        return loaded
    found = _stored_draw(request, cache=cache)
    if found is not None:
        earlier = found[1]
        nonconformity = [sequence_nonconformity(s) for s in earlier.scores]
        result = replace(earlier, calibration=calibrate(nonconformity, request.alpha))
    else:
        result = _computed(request, scorer, builder, progress)
        if cache:
            _remember(result, _cache_path(request))
    if request.out is not None:
        result.save(request.out, new=True)
    return result


def _computed(
    request: CalibrationRequest,
    scorer: ScoringBackend,
    builder: PromptBuilder,
    progress: Callable[[int, int], None] | None,
) -> CalibrationFile:
    """The request's draw, scored along its ground truth."""
    wanted, expected = request.draw, request.provenance
    if progress is not None:
        progress(0, wanted.m)  # the first mission takes a while: say it began
    drawn = draw(wanted.scenario, wanted.distribution, wanted.seed, wanted.m, unique_only=True)
    missions = [d.sample.mission for d in drawn]
    calibration, scores = calibrate_missions(
        wanted.scenario,
        missions,
        scorer,
        builder,
        request.alpha,
        method=expected.method,
        progress=progress,
        padded=expected.padded,
    )
    return CalibrationFile(
        calibration=calibration,
        provenance=expected,
        distribution=wanted.distribution,
        seed=wanted.seed,
        missions=tuple(m.id for m in missions),
        scores=scores,
    )


def _remember(result: CalibrationFile, cached: Path) -> None:
    """Keep a computed draw in the user's cache; a cache that cannot be written (a full
    disk) is skipped: the run needs none."""
    try:
        cached.parent.mkdir(parents=True, exist_ok=True)
        result.save(cached)
    except (OSError, UserError):
        pass


def _stored_draw(
    request: CalibrationRequest, *, cache: bool
) -> tuple[Path, CalibrationFile] | None:
    """The first stored calibration of this set-up and draw: the user's cached one (when
    ``cache``), else a shipped one; with its path."""
    candidates = [*([_cache_path(request)] if cache else []), *_shipped_files()]
    for path in candidates:
        earlier = _reusable(path, request)
        if earlier is not None:
            return path, earlier
    return None


def _shipped_files() -> list[Path]:
    folder = shipped_folder()
    return sorted(folder.glob("*.json")) if folder.is_dir() else []


def _reusable(path: Path, request: CalibrationRequest) -> CalibrationFile | None:
    """The calibration in ``path`` if it was made for this set-up and draw, else None.

    A file whose signature does not verify, or a shipped one that is not what shipped, is
    refused (a SignatureError), not passed over: someone changed it.
    """
    if not path.is_file():
        return None
    try:
        earlier = CalibrationFile.read(path)
        earlier.check(request.provenance, path)
    except SignatureError:
        raise
    except UserError:
        return None
    wanted = request.draw
    same_draw = (earlier.distribution, earlier.seed) == (wanted.distribution, wanted.seed)
    return earlier if same_draw and len(earlier.scores) == wanted.m else None


def _cache_path(request: CalibrationRequest) -> Path:
    """Where the scores of this calibration draw are kept for the next run: named by the
    provenance and the draw (distribution, seed, M), not by alpha."""
    wanted = request.draw
    key = json.dumps(
        [asdict(request.provenance), wanted.distribution, wanted.seed, wanted.m]
    ).encode()
    return cache_root() / "calibrations" / f"{hashlib.sha256(key).hexdigest()[:20]}.json"
