"""The on-disk score cache: hits equal the back end's scores, keys cover what scores depend on."""

import sqlite3
import time
from collections.abc import Sequence
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

from core.llm.backend import ScoringSession
from core.llm.cached_backend import CachedBackend, ScoreStore, score_key
from core.llm.letter_mcqa import LetterMcqa
from core.llm.option_likelihood import OptionLikelihood
from tests.llm.deterministic import DeterministicTestBackend

OPTIONS = (" go to the fridge", " open the fridge", " remain idle")


class CountingBackend(DeterministicTestBackend):
    """The deterministic test scorer, counting loads and scoring calls."""

    def __init__(self) -> None:
        super().__init__()
        self.loads = 0
        self.calls = 0

    def load(self) -> None:
        self.loads += 1
        super().load()

    def open_session(self, prompt: str, *, cached: bool = True) -> ScoringSession:
        return _Counting(self, super().open_session(prompt, cached=cached))


class _Counting(ScoringSession):
    def __init__(self, backend: CountingBackend, inner: ScoringSession) -> None:
        super().__init__(inner.model, inner.text)
        self._backend = backend
        self._inner = inner

    def extend(self, text: str) -> None:
        super().extend(text)
        self._inner.extend(text)

    def continuation_logprobs(
        self, continuations: Sequence[str], *, suffix: str = ""
    ) -> tuple[tuple[float, ...], ...]:
        self._backend.calls += 1
        return self._inner.continuation_logprobs(continuations, suffix=suffix)


def _cached(path: Path) -> tuple[CachedBackend, CountingBackend]:
    inner = CountingBackend()
    return CachedBackend(inner, ScoreStore(path / "scores.sqlite")), inner


def test_a_hit_returns_the_backends_score_without_calling_or_loading_it(tmp_path: Path) -> None:
    first, inner = _cached(tmp_path)
    session = first.open_session("Task: fetch the water.\nStep 1:")
    computed = session.score(OPTIONS)
    session.extend(" go to the fridge\nStep 2:")
    later = session.score(OPTIONS)
    assert (inner.loads, inner.calls, first.misses, first.hits) == (1, 2, 2, 0)

    again, fresh = _cached(tmp_path)
    replay = again.open_session("Task: fetch the water.\nStep 1:")
    assert replay.score(OPTIONS) == computed
    replay.extend(" go to the fridge\nStep 2:")
    assert replay.score(OPTIONS) == later
    assert (fresh.loads, fresh.calls, again.hits, again.misses) == (0, 0, 2, 0)
    assert again.load_seconds is None


def test_a_miss_after_hits_scores_the_whole_prompt_so_far(tmp_path: Path) -> None:
    warm, _ = _cached(tmp_path)
    warm.open_session("Task: A.\nStep 1:").score(OPTIONS)
    cached, inner = _cached(tmp_path)
    session = cached.open_session("Task: A.\nStep 1:")
    session.score(OPTIONS)
    session.extend(" remain idle\nStep 2:")
    expected = inner.open_session("Task: A.\nStep 1: remain idle\nStep 2:").score(OPTIONS)
    got = session.score(OPTIONS)
    assert got.probabilities == expected.probabilities
    assert got.logprobs == expected.logprobs


def test_the_key_changes_with_model_mode_parameters_prompt_and_options() -> None:
    params = OptionLikelihood().params()
    base = score_key("m", "option_likelihood", params, "prompt", OPTIONS)
    variants = [
        score_key("other", "option_likelihood", params, "prompt", OPTIONS),
        score_key("m", "letter_mcqa", params, "prompt", OPTIONS),
        score_key(
            "m", "option_likelihood", OptionLikelihood(temperature=2.0).params(), "prompt", OPTIONS
        ),
        score_key("m", "option_likelihood", params, "prompt ", OPTIONS),
        score_key("m", "option_likelihood", params, "prompt", OPTIONS[::-1]),
        score_key("m", "option_likelihood", params, "prompt", OPTIONS[:2]),
    ]
    assert base not in variants
    assert len(set(variants)) == len(variants)


def test_another_mode_is_not_served_from_the_cache(tmp_path: Path) -> None:
    cached, _ = _cached(tmp_path)
    session = cached.open_session("Task: A.\nStep 1:")
    likelihood = session.score(OPTIONS)
    letter = session.score(OPTIONS, LetterMcqa())
    assert cached.misses == 2
    assert letter.mode != likelihood.mode


def test_a_damaged_record_is_a_miss_and_is_replaced(tmp_path: Path) -> None:
    cached, _ = _cached(tmp_path)
    score = cached.open_session("Task: A.\nStep 1:").score(OPTIONS)
    cached.store.close()
    key = score_key(score.model, score.mode, score.params, "Task: A.\nStep 1:", OPTIONS)
    with sqlite3.connect(tmp_path / "scores.sqlite") as db:
        db.execute("UPDATE scores SET record = ? WHERE key = ?", ('{"options": [', key))
    again, inner = _cached(tmp_path)
    rescored = again.open_session("Task: A.\nStep 1:").score(OPTIONS)
    assert rescored.probabilities == score.probabilities
    assert (again.misses, inner.calls) == (1, 1)
    assert ScoreStore(tmp_path / "scores.sqlite").get(key) == rescored


def test_a_file_that_is_not_a_database_is_set_aside(tmp_path: Path) -> None:
    path = tmp_path / "scores.sqlite"
    path.write_bytes(b"this is not sqlite at all" * 100)
    store = ScoreStore(path)
    assert len(store) == 0
    assert (tmp_path / "scores.sqlite.corrupt").is_file()
    cached = CachedBackend(CountingBackend(), store)
    score = cached.open_session("Task: A.\nStep 1:").score(OPTIONS)
    assert (
        ScoreStore(path).get(
            score_key(score.model, score.mode, score.params, "Task: A.\nStep 1:", OPTIONS)
        )
        == score
    )


class _SlowCounting(CountingBackend):
    """Takes a while per call, so that threads asking for the same score overlap."""

    def open_session(self, prompt: str, *, cached: bool = True) -> ScoringSession:
        time.sleep(0.05)
        return super().open_session(prompt, cached=cached)


def test_threads_that_miss_the_same_score_make_one_model_call(tmp_path: Path) -> None:
    inner = _SlowCounting()
    cached = CachedBackend(inner, ScoreStore(tmp_path / "scores.sqlite"))
    prompts = ["Task: fetch the water.\nStep 1:", "Task: fetch the apple.\nStep 1:"] * 6
    with ThreadPoolExecutor(6) as pool:
        scores = list(pool.map(lambda p: cached.open_session(p).score(OPTIONS), prompts))
    assert (inner.calls, cached.misses, cached.hits) == (2, 2, 10)
    assert scores[2::2] == [scores[0]] * 5 and scores[3::2] == [scores[1]] * 5
