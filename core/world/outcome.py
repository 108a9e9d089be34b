"""What became of one decision: done, with the state after it and the perception text, or
blocked, with the reason.

The skill effects (:func:`core.world.symbolic.apply`), the physical world and every
:class:`~core.world.executor.Executor` answer with it, so a step reads the same wherever it
was carried out.
"""

from __future__ import annotations

from dataclasses import dataclass

from core.world.state import SymbolicState


@dataclass(frozen=True, slots=True)
class Done:
    """The decision was carried out: the state after it and the perception text p(t) it
    produced (may be empty)."""

    state: SymbolicState
    perception: str


@dataclass(frozen=True, slots=True)
class Blocked:
    """The decision could not be carried out; ``reason`` is a sentence saying why."""

    reason: str


Outcome = Done | Blocked
