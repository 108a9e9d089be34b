"""An on-disk cache of scores in front of any scoring back end, so repeated runs cost no model.

A score is keyed by a SHA-256 of the model name, the scoring mode with its parameters, the
whole prompt text and the option texts: everything it depends on. A hit returns the
:class:`~core.llm.score.Score` the back end returned when it was computed, field for field
(its ``seconds`` and ``tokens_forwarded`` are those of that computation, so timing figures
stay the model's cost); a miss scores through the back end and stores the result. The back
end is loaded at the first miss, not before, so a fully cached run loads no model.

It may be used from several threads at once (``heracles bench paper --workers``): the
SQLite connection is shared under a lock, and a key is scored by one thread at a time, so
two threads that miss the same key make one model call and count one miss, as one thread
would.

Scores live in one SQLite file. A record that cannot be read back is a miss (and is
replaced); a file that is not a readable database is moved aside and a new one started, so
a damaged cache costs time, never a wrong score.
"""

from __future__ import annotations

import hashlib
import json
import sqlite3
import threading
from collections.abc import Iterator, Mapping, Sequence
from contextlib import contextmanager
from pathlib import Path

from core.llm.backend import DEFAULT_MODE, ScoringBackend, ScoringSession
from core.llm.score import ParamValue, Score
from core.llm.scoring_mode import ScoringMode

KEY_VERSION = 1
"""Part of every key; bump it when what a key covers changes."""


def score_key(
    model: str,
    mode: str,
    params: Mapping[str, ParamValue],
    prompt: str,
    options: Sequence[str],
) -> str:
    """The cache key of one scoring call: a SHA-256 over everything its result depends on."""
    parts = [KEY_VERSION, model, mode, sorted(params.items()), prompt, list(options)]
    return hashlib.sha256(json.dumps(parts, ensure_ascii=False).encode()).hexdigest()


class ScoreStore:
    """Scores by key in one SQLite file; unreadable records and files are treated as absent.

    Scores read or written are also kept in memory, since a benchmark reads the same ones
    many times over.
    """

    def __init__(self, path: Path) -> None:
        self.path = path
        self._lock = threading.Lock()
        self._db = self._open()
        self._memory: dict[str, Score] = {}

    def _open(self) -> sqlite3.Connection:
        self.path.parent.mkdir(parents=True, exist_ok=True)
        try:
            return self._connect()
        except sqlite3.DatabaseError:
            self.path.replace(self.path.with_name(self.path.name + ".corrupt"))
            return self._connect()

    def _connect(self) -> sqlite3.Connection:
        db = sqlite3.connect(self.path, check_same_thread=False)
        try:
            db.execute("CREATE TABLE IF NOT EXISTS scores (key TEXT PRIMARY KEY, record TEXT)")
            db.execute("SELECT count(*) FROM scores").fetchone()
        except sqlite3.DatabaseError:
            db.close()
            raise
        return db

    def get(self, key: str) -> Score | None:
        """The stored score, or None when there is none or it cannot be read back."""
        if key in self._memory:
            return self._memory[key]
        with self._lock:
            try:
                row = self._db.execute("SELECT record FROM scores WHERE key = ?", (key,)).fetchone()
            except sqlite3.DatabaseError:
                return None
        score = None if row is None else _decode(row[0])
        if score is not None:
            self._memory[key] = score
        return score

    def put(self, key: str, score: Score) -> None:
        """Store ``score`` under ``key`` (replacing whatever was there)."""
        record = json.dumps(score.to_json())
        self._memory[key] = score
        with self._lock:
            try:
                self._db.execute(
                    "INSERT OR REPLACE INTO scores (key, record) VALUES (?, ?)", (key, record)
                )
                self._db.commit()
            except sqlite3.DatabaseError:
                return

    def __len__(self) -> int:
        with self._lock:
            return int(self._db.execute("SELECT count(*) FROM scores").fetchone()[0])

    def close(self) -> None:
        """Close the database file."""
        with self._lock:
            self._db.close()


def _decode(record: str) -> Score | None:
    try:
        data = json.loads(record)
        return Score(
            options=tuple(str(o) for o in data["options"]),
            probabilities=tuple(float(p) for p in data["probabilities"]),
            logprobs=tuple(float(v) for v in data["logprobs"]),
            token_counts=tuple(int(n) for n in data["token_counts"]),
            mode=str(data["mode"]),
            params=dict(data["params"]),
            model=str(data["model"]),
            seconds=float(data["seconds"]),
            tokens_forwarded=int(data["tokens_forwarded"]),
        )
    except (ValueError, KeyError, TypeError):
        return None


class CachedBackend(ScoringBackend):
    """Scores from a :class:`ScoreStore` when it has them, from ``inner`` otherwise."""

    def __init__(self, inner: ScoringBackend, store: ScoreStore) -> None:
        self.inner = inner
        self.store = store
        self.hits = 0
        self.misses = 0
        self._lock = threading.Lock()
        self._keys: dict[str, threading.Lock] = {}

    @contextmanager
    def scoring(self, key: str) -> Iterator[None]:
        """Hold ``key`` so that no other thread scores it meanwhile."""
        with self._lock:
            held = self._keys.setdefault(key, threading.Lock())
        with held:
            yield

    def count(self, *, hit: bool) -> None:
        """Count a hit or a miss (from any thread)."""
        with self._lock:
            if hit:
                self.hits += 1
            else:
                self.misses += 1

    @property
    def model(self) -> str:
        """The inner back end's model name (known before it loads)."""
        return self.inner.model

    @property
    def load_seconds(self) -> float | None:
        """How long the inner back end took to load; None while no miss has loaded it."""
        return self.inner.load_seconds

    @property
    def templates(self) -> Path | None:
        """The inner back end's templates."""
        return self.inner.templates

    def load(self) -> None:
        """Nothing: the inner back end loads at the first miss."""

    def open_session(self, prompt: str, *, cached: bool = True) -> ScoringSession:
        """A session that opens an inner session only when it first misses."""
        return _Session(self, prompt, cached)


class _Session(ScoringSession):
    def __init__(self, backend: CachedBackend, prompt: str, cached: bool) -> None:
        super().__init__(backend.model, prompt)
        self._backend = backend
        self._cached = cached
        self._inner: ScoringSession | None = None

    def _session(self) -> ScoringSession:
        """The inner session, opened (and the back end loaded) on first use, kept in step."""
        if self._inner is None:
            self._backend.inner.load()
            self._inner = self._backend.inner.open_session(self._text, cached=self._cached)
        elif self._inner.text != self._text:
            self._inner.extend(self._text[len(self._inner.text) :])
        return self._inner

    def continuation_logprobs(
        self, continuations: Sequence[str], *, suffix: str = ""
    ) -> tuple[tuple[float, ...], ...]:
        """Straight through to the model (only scores are cached)."""
        return self._session().continuation_logprobs(continuations, suffix=suffix)

    def score(self, options: Sequence[str], mode: ScoringMode = DEFAULT_MODE) -> Score:
        """The stored score of this prompt and these options, or the model's, then stored."""
        key = score_key(self.model, mode.name, mode.params(), self._text, options)
        with self._backend.scoring(key):
            stored = self._backend.store.get(key)
            self._backend.count(hit=stored is not None)
            if stored is not None:
                return stored
            score = self._session().score(options, mode)
            self._backend.store.put(key, score)
            return score
