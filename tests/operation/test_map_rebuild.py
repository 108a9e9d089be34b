"""The robot's map of a recorded session, rebuilt by carrying its decisions out again."""

from __future__ import annotations

from contextlib import AbstractContextManager, nullcontext
from pathlib import Path

import numpy as np
import pytest

from core.errors import UserError
from core.operation.map_rebuild import rebuilt_pictures, recorded_scenario
from core.operation.timeline import read_timeline
from core.operation.worlds import OpenWorld, WorldOpener
from core.scenario.loader import load
from core.scenario.model import Scenario
from core.session_header import read_header
from core.session_log import read_session_log
from core.simulation.grid import OccupancyGrid
from core.simulation.snapshot import WorldPicture
from core.truth.executor import SymbolicExecutor
from core.world.decisions import Decision
from core.world.outcome import Outcome
from tests.tui.recorded import FIXTURE, damaged


def _drawn_symbolic_world(executed: list[str]) -> WorldOpener:
    """The symbolic world with a stand-in picture whose ``scans`` counts the steps done."""

    class Recording(SymbolicExecutor):
        def execute(self, decision: Decision) -> Outcome:
            executed.append(decision.text)
            return super().execute(decision)

    def picture(scenario: Scenario) -> WorldPicture:
        grid = OccupancyGrid(np.zeros((2, 2), dtype=np.int8), 1.0)
        return WorldPicture(
            scenario, grid, (0.0, 0.0, 0.0), {}, None, frozenset(), frozenset(), (), len(executed)
        )

    def opened(scenario: Scenario) -> AbstractContextManager[OpenWorld]:
        return nullcontext(OpenWorld(Recording(scenario), lambda: picture(scenario)))

    return opened


def test_the_map_is_rebuilt_step_by_step_and_stops_where_the_world_disagrees(
    tmp_path: Path,
) -> None:
    recording = read_timeline(FIXTURE)
    scenario = recorded_scenario(recording.header, FIXTURE)
    executed: list[str] = []
    pictures = list(rebuilt_pictures(scenario, recording.events, _drawn_symbolic_world(executed)))
    steps = [s.text for s in recording.views[-1].plan]
    assert executed == steps and [p.scans for p in pictures] == list(range(len(steps) + 1))

    tampered = read_timeline(damaged(tmp_path, 26, {"type": "blocked", "reason": "rubble"}))
    world = _drawn_symbolic_world([])
    with pytest.raises(UserError, match="The map stops at step 3: the log says 'pick up traffic"):
        list(rebuilt_pictures(scenario, tampered.events, world))


def test_the_map_needs_the_scenario_the_session_ran_in() -> None:
    header = read_header(read_session_log(FIXTURE))
    assert recorded_scenario(header, FIXTURE) == load("city")
    changed = header.model_copy(update={"scenario_digest": "0" * 64})
    with pytest.raises(UserError, match="does not match its recorded digest"):
        recorded_scenario(changed, FIXTURE)
    older = header.model_copy(update={"scenario_model": None})
    assert recorded_scenario(older, FIXTURE) == load("city")
    with pytest.raises(UserError, match=r"has changed since city_session\.jsonl was recorded"):
        recorded_scenario(older.model_copy(update={"scenario_digest": "0" * 64}), FIXTURE)
    with pytest.raises(UserError, match="'atlantis', which cannot be loaded"):
        recorded_scenario(older.model_copy(update={"scenario": "atlantis"}), FIXTURE)
