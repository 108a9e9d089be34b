"""The city's Example 1 in the physical world, recorded or resumed in a process of its own.

The determinism tests start it under different ``PYTHONHASHSEED`` values, so that anything
the run orders by iterating a set of strings comes out in another order:
``python -m tests.planner.city_process record|resume LOG``. The scripted scorer sends the
robot to location C, which four cars box in, two and two at one distance (a ``blocked``
event names them, nearest first), then is torn on cone 2 (a help request, which the oracle
answers), then idles to the horizon.
"""

from __future__ import annotations

import sys
from pathlib import Path

from core.choices import HelpPolicy, WorldKind
from core.conformal import calibrate
from core.replay.resume import resumable, resume
from core.scenario.loader import load
from core.session import automatic_helper
from core.simulation.physical import PhysicalWorld
from core.simulation.physical_executor import PhysicalExecutor
from tests.planner.replayed import record
from tests.planner.scripted import ScriptedBackend

SCRIPT = {
    "Deliver traffic cone 1 to location A": [["go to location C"]],
    "Deliver traffic cone 2 to location A": [["go to location C", "go to location B"]],
}
CALIBRATED = calibrate((0.7,) * 9, alpha=0.1)
"""q_bar = 0.7 (nine scores, so that a resume reads it back as consistent): one favoured
option makes a set of one; two make a set of both, and a help request."""


def main(command: str, log: Path) -> None:
    """Record the mission to ``log``, or resume the killed run ``log`` (the oracle helping)."""
    city = load("city")
    with PhysicalWorld(city) as world:
        executor = PhysicalExecutor(world)
        if command == "record":
            record(
                log,
                city,
                "example_1",
                ScriptedBackend(SCRIPT),
                calibration=CALIBRATED,
                executor=executor,
                world=WorldKind.PHYSICAL,
            )
            return
        recording = resumable(log)
        helper = automatic_helper(HelpPolicy.ORACLE, city, recording.config.mission, "heracles")
        assert helper is not None
        for _ in resume(recording, ScriptedBackend(SCRIPT), helper, executor):
            pass


if __name__ == "__main__":
    main(sys.argv[1], Path(sys.argv[2]))
