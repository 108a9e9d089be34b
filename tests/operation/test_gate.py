"""The decision gate: a step lets exactly one decision through, pause withdraws, close ends."""

from __future__ import annotations

import threading

from core.operation.gate import DecisionGate


def _passes(gate: DecisionGate, seconds: float = 0.2) -> bool | None:
    """What ``gate.wait()`` returns within ``seconds`` in another thread; None if it blocks."""
    result: list[bool] = []
    waiter = threading.Thread(target=lambda: result.append(gate.wait()), daemon=True)
    waiter.start()
    waiter.join(seconds)
    if waiter.is_alive():
        gate.close()
        waiter.join()
        return None
    return result[0]


def test_a_new_gate_holds_the_run() -> None:
    assert _passes(DecisionGate()) is None


def test_each_step_lets_one_decision_through() -> None:
    gate = DecisionGate()
    gate.step()
    gate.step()
    assert _passes(gate) is True
    assert _passes(gate) is True
    assert _passes(gate) is None


def test_auto_run_lets_everything_through_until_pause() -> None:
    gate = DecisionGate()
    gate.run()
    assert all(_passes(gate) for _ in range(5))
    gate.pause()
    assert not gate.auto
    assert _passes(gate) is None


def test_pause_withdraws_unused_steps() -> None:
    gate = DecisionGate()
    gate.step()
    gate.pause()
    assert _passes(gate) is None


def test_close_wakes_a_waiting_run_with_false() -> None:
    gate = DecisionGate()
    result: list[bool] = []
    waiter = threading.Thread(target=lambda: result.append(gate.wait()))
    waiter.start()
    gate.close()
    waiter.join(2)
    assert result == [False] and gate.closed
    gate.run()
    assert gate.wait() is False
