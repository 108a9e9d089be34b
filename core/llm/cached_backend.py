"""An on-disk cache of scores in front of any scoring back end, so repeated runs cost no model.

Generations (:meth:`~core.llm.backend.ScoringBackend.generate`) are cached the same way,
keyed by the model, the whole prompt, the token limit and the stop strings, in a table of
their own, and counted as hits and misses with the scores.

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
from collections.abc import Callable, Iterator, Mapping, Sequence
from contextlib import contextmanager
from pathlib import Path

from core.llm.backend import DEFAULT_MODE, ScoringBackend, ScoringSession
from core.llm.generation import Generation
from core.llm.score import ParamValue, Score
from core.llm.scoring_mode import ScoringMode

KEY_VERSION = 1
"""Part of every key; bump it when what a key covers changes."""
_TABLES = ("scores", "generations")


def score_key(
    model: str,
    mode: str,
    params: Mapping[str, ParamValue],
    prompt: str,
    options: Sequence[str],
) -> str:
    """The cache key of one scoring call: a SHA-256 over everything its result depends on."""
    parts = [KEY_VERSION, model, mode, sorted(params.items()), prompt, list(options)]
    return _digest(parts)


def generation_key(model: str, prompt: str, max_tokens: int, stop: Sequence[str]) -> str:
    """The cache key of one generation call, like :func:`score_key`: everything greedy
    decoding's result depends on."""
    return _digest([KEY_VERSION, "generate", model, prompt, max_tokens, list(stop)])


def _digest(parts: list[object]) -> str:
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
        self._memory: dict[str, Score | Generation] = {}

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
            for table in _TABLES:
                db.execute(
                    f"CREATE TABLE IF NOT EXISTS {table} (key TEXT PRIMARY KEY, record TEXT)"
                )
                db.execute(f"SELECT count(*) FROM {table}").fetchone()
        except sqlite3.DatabaseError:
            db.close()
            raise
        return db

    def get(self, key: str) -> Score | None:
        """The stored score, or None when there is none or it cannot be read back."""
        found = self._read("scores", key, _decode)
        return found if isinstance(found, Score) else None

    def put(self, key: str, score: Score) -> None:
        """Store ``score`` under ``key`` (replacing whatever was there)."""
        self._write("scores", key, score)

    def get_generation(self, key: str) -> Generation | None:
        """The stored generation, or None when there is none or it cannot be read back."""
        found = self._read("generations", key, _decode_generation)
        return found if isinstance(found, Generation) else None

    def put_generation(self, key: str, generation: Generation) -> None:
        """Store ``generation`` under ``key`` (replacing whatever was there)."""
        self._write("generations", key, generation)

    def _read(
        self, table: str, key: str, decode: Callable[[str], Score | Generation | None]
    ) -> Score | Generation | None:
        if key in self._memory:
            return self._memory[key]
        with self._lock:
            try:
                row = self._db.execute(
                    f"SELECT record FROM {table} WHERE key = ?", (key,)
                ).fetchone()
            except sqlite3.DatabaseError:
                return None
        found = None if row is None else decode(row[0])
        if found is not None:
            self._memory[key] = found
        return found

    def _write(self, table: str, key: str, value: Score | Generation) -> None:
        record = json.dumps(value.to_json())
        self._memory[key] = value
        with self._lock:
            try:
                self._db.execute(
                    f"INSERT OR REPLACE INTO {table} (key, record) VALUES (?, ?)", (key, record)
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


def _decode_generation(record: str) -> Generation | None:
    try:
        data = json.loads(record)
        return Generation(
            text=str(data["text"]),
            stopped=bool(data["stopped"]),
            max_tokens=int(data["max_tokens"]),
            stop=tuple(str(s) for s in data["stop"]),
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

    def generate(self, prompt: str, *, max_tokens: int, stop: Sequence[str] = ()) -> Generation:
        """The stored generation of this prompt and these limits, or the model's, then stored
        (the inner back end is loaded at the first miss)."""
        key = generation_key(self.model, prompt, max_tokens, stop)
        with self.scoring(key):
            stored = self.store.get_generation(key)
            self.count(hit=stored is not None)
            if stored is not None:
                return stored
            self.inner.load()
            generation = self.inner.generate(prompt, max_tokens=max_tokens, stop=stop)
            self.store.put_generation(key, generation)
            return generation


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
