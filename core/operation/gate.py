"""The gate between decisions: how the operator steps, runs and pauses a mission.

The run's worker thread calls :meth:`DecisionGate.wait` before it lets the runner score the
next decision; the UI thread grants one decision (``step``), all of them until the next help
request (``auto``), none (``pause``), or closes the gate for good when the app quits.
"""

from __future__ import annotations

import threading


class RunCancelledError(Exception):
    """The operator quit: the run stops at the next point that waits or reports."""


class DecisionGate:
    """A counter of granted decisions, or an open gate, guarded by one condition variable."""

    def __init__(self) -> None:
        self._condition = threading.Condition()
        self._granted = 0
        self._auto = False
        self._closed = False

    @property
    def auto(self) -> bool:
        """Whether decisions pass without being granted one by one."""
        with self._condition:
            return self._auto

    @property
    def closed(self) -> bool:
        """Whether the run is being stopped."""
        with self._condition:
            return self._closed

    def step(self) -> None:
        """Let exactly one more decision through (and stop auto-running)."""
        with self._condition:
            self._auto = False
            self._granted += 1
            self._condition.notify_all()

    def run(self) -> None:
        """Let every decision through until :meth:`pause`."""
        with self._condition:
            self._auto = True
            self._condition.notify_all()

    def pause(self) -> None:
        """Stop before the next decision; grants not yet used are withdrawn."""
        with self._condition:
            self._auto = False
            self._granted = 0

    def close(self) -> None:
        """Stop for good: every waiting and later :meth:`wait` returns False."""
        with self._condition:
            self._closed = True
            self._condition.notify_all()

    def wait(self) -> bool:
        """Block until a decision may go (True) or the gate was closed (False)."""
        with self._condition:
            self._condition.wait_for(lambda: self._closed or self._auto or self._granted > 0)
            if self._closed:
                return False
            if not self._auto:
                self._granted -= 1
            return True
