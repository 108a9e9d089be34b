"""The worker threads that answer connections, and the cap on open connections that bounds
them: a worker is started only when none is idle and each holds one connection, so there are
never more workers than connections."""

from __future__ import annotations

import contextlib
import queue
import socket
import threading
import time
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any


@dataclass(frozen=True, slots=True)
class Job:
    """A connection whose headers have arrived, for a worker thread."""

    connection: socket.socket
    address: Any
    prefix: bytes
    deadline: float


class WorkerPool:
    """At most ``connections`` connections open at once, and the threads that answer them
    with ``answer``, one job at a time; a job's connection is closed after it."""

    def __init__(self, connections: int, answer: Callable[[Job], None]) -> None:
        self._connections, self._answer = connections, answer
        self._open = 0
        self._lock = threading.Lock()
        self._jobs: queue.SimpleQueue[Job | None] = queue.SimpleQueue()
        self._workers: list[threading.Thread] = []
        self._idle = 0
        """Workers waiting for a job and not yet promised one."""

    @property
    def open_connections(self) -> int:
        """Connections held now (headers arriving, or with a worker)."""
        with self._lock:
            return self._open

    def reserve(self) -> bool:
        """Whether a new connection may stay open; if so it holds a slot until released."""
        with self._lock:
            admitted = self._open < self._connections
            if admitted:
                self._open += 1
        return admitted

    def release(self, count: int = 1) -> None:
        """Free the slots of ``count`` connections closed before reaching a worker."""
        with self._lock:
            self._open -= count

    def hand(self, job: Job) -> None:
        """Give ``job`` to an idle worker, or to a new one (there are never more workers than
        connections, since each has one)."""
        with self._lock:
            idle = self._idle > 0
            if idle:
                self._idle -= 1
        if idle:
            self._jobs.put(job)
            return
        worker = threading.Thread(
            target=self._work,
            args=(job,),
            name=f"heracles-serve-{len(self._workers)}",
            daemon=True,
        )
        self._workers.append(worker)
        worker.start()

    def forget_ended(self) -> None:
        """Drop the workers that have ended (a stopped pool, before it serves again)."""
        self._workers = [worker for worker in self._workers if worker.is_alive()]

    def stop(self, seconds: float = 1.0) -> None:
        """Tell every worker to stop after its job and wait up to ``seconds`` for them."""
        for _ in self._workers:
            self._jobs.put(None)
        ends = time.monotonic() + seconds
        for worker in self._workers:
            worker.join(max(0.0, ends - time.monotonic()))

    def _work(self, first: Job) -> None:
        """A worker thread: answer ``first``, then the connections handed to it, one at a
        time, until told to stop."""
        job: Job | None = first
        while job is not None:
            try:
                self._answer(job)
            finally:
                with contextlib.suppress(OSError):
                    job.connection.shutdown(socket.SHUT_WR)
                job.connection.close()
                with self._lock:  # at once, so no new worker is started for the slot
                    self._open -= 1
                    self._idle += 1
            job = self._jobs.get()
        with self._lock:  # told to stop, not promised a job
            self._idle -= 1
