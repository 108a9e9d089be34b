"""The operator at the console as a help provider, answering from the UI thread.

The runner calls :meth:`TuiOperator.answer` in the run's worker thread. It posts a
:class:`~heracles_tui.messages.HelpNeeded` to the app and blocks until the app hands the
operator's choice back with :meth:`TuiOperator.give`; the answer records how long the
operator took. Quitting the app calls :meth:`TuiOperator.cancel`, which ends the wait with
:class:`RunCancelledError` so the worker can stop.
"""

from __future__ import annotations

import queue
import time
from collections.abc import Callable

from core.help import HelpAnswer, HelpProvider, HelpRequest
from core.operation.gate import RunCancelledError
from heracles_tui.messages import HelpNeeded

_CANCEL = object()


class TuiOperator(HelpProvider):
    """A person at the console: every help request becomes a question on screen."""

    name = "operator"

    def __init__(self, post: Callable[[HelpNeeded], object]) -> None:
        self._post = post
        self._answers: queue.Queue[int | object | None] = queue.Queue()

    def answer(self, request: HelpRequest) -> HelpAnswer:
        """Ask on screen and wait for the operator's decision index, or a halt (None)."""
        start = time.perf_counter()
        self._post(HelpNeeded(request))
        choice = self._answers.get()
        if choice is _CANCEL:
            raise RunCancelledError
        assert choice is None or isinstance(choice, int)
        return HelpAnswer(choice, self.name, time.perf_counter() - start)

    def give(self, decision: int | None) -> None:
        """The operator's answer to the pending request: a decision index, or None to halt."""
        self._answers.put(decision)

    def cancel(self) -> None:
        """End any wait for an answer: the run is being stopped."""
        self._answers.put(_CANCEL)
