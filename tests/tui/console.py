"""A console session for tests: a shipped scenario, a scripted LLM, a fixed calibration.

Also runnable (``python -m tests.tui.console LOG [MISSION]``) to start the real app in a
terminal the way ``heracles run`` does, with this scripted back end, for the tmux test and
for looking at the screen; the product never selects it.
"""

from __future__ import annotations

import sys
from collections.abc import Callable
from dataclasses import replace
from pathlib import Path

import typer
from textual.pilot import Pilot

from core.calibration import CalibrationFile
from core.conformal import calibrate, sequence_nonconformity
from core.goal_grounding.confirm import Grounder
from core.goal_grounding.grounder import load_grounding_template
from core.operation.driver import MissionSession
from core.scenario.loader import load
from core.scenario.model import Scenario
from core.session import RunConfig, prompt_builder, provenance, select_mission
from heracles_tui.cli.run import operate
from tests.llm.deterministic import DeterministicTestBackend
from tests.planner.scripted import Script, ScriptedBackend

SCENARIOS = Path(__file__).parents[2] / "scenarios"
CALIBRATION_SCORES = ((0.3,),) * 9
"""Nine calibration missions whose worst ground-truth score is 0.3: at alpha = 0.1 the
ceil(10 * 0.9) = 9th smallest non-conformity score is q_bar = 0.7."""
CALIBRATED = calibrate([sequence_nonconformity(s) for s in CALIBRATION_SCORES], 0.1)
"""Threshold 0.3: a confident option stands alone in C, two torn ones both enter."""

APPLE = [["go to the table"], ["pick up the apple"], ["go to location A"], ["put down"]]
TORN = [["go to the table", "go to the counter"]]
"""Two decisions in C: the robot asks; "go to the table" is the right one."""
LOST = [["go to the shelf", "go to the counter"]]
"""Two wrong decisions in C: the operator should halt."""

APPLE_TASK = "Deliver the apple to location A"
SURE = calibrate([0.02] * 19, 0.05)
"""A grounding calibration whose set holds only a goal of confidence 0.98 or more."""


async def until(pilot: Pilot[None], condition: Callable[[], bool], seconds: float = 20) -> None:
    """Let the app run until ``condition`` holds; fail after ``seconds``."""
    for _ in range(int(seconds / 0.05)):
        if condition():
            return
        await pilot.pause(0.05)
    raise AssertionError("the console did not get there in time")


def session(
    folder: Path,
    script: Script,
    mission: str = "apple_to_A",
    formula: str | None = None,
    scenario: str = "kitchen",
    *,
    padded: bool = False,
    planner: str = "heracles",
) -> MissionSession:
    """A session whose LLM follows ``script``, logging to ``folder/run.jsonl``; its
    sub-tasks end at their goal, as the console's do by default, unless ``padded``."""
    loaded = load(SCENARIOS / f"{scenario}.yaml")
    scorer = ScriptedBackend(script)
    config = RunConfig(
        scenario=loaded,
        mission=select_mission(loaded, mission, formula),
        padded=padded,
        planner=planner,
    )
    calibration = folder / "calibration.json"
    CalibrationFile(
        calibration=CALIBRATED,
        provenance=provenance(config, scorer, prompt_builder(config, scorer).digest),
        distribution="paper",
        seed=0,
        missions=tuple(f"calibration_{n}" for n in range(len(CALIBRATION_SCORES))),
        scores=CALIBRATION_SCORES,
    ).save(calibration)
    return MissionSession(replace(config, calibration=calibration), scorer, folder / "run.jsonl")


def sure_grounder(scenario: Scenario) -> Grounder:
    """A grounder in ``scenario`` whose fake scorer is sure that a text naming the apple and
    location A means delivering the apple there (no language model)."""
    scorer = DeterministicTestBackend({APPLE_TASK: 60.0})
    return Grounder(scenario, scorer, load_grounding_template(), SURE)


def without_missions(folder: Path) -> Path:
    """The kitchen's file without its missions, named 'bare': a scenario of one's own."""
    text = (SCENARIOS / "kitchen.yaml").read_text(encoding="utf-8")
    path = folder / "bare.yaml"
    path.write_text(text[: text.index("\nmissions:")].replace("name: kitchen", "name: bare", 1))
    return path


if __name__ == "__main__":
    log = Path(sys.argv[1])
    chosen = sys.argv[2] if len(sys.argv) > 2 else "apple_to_A"
    script = {
        APPLE_TASK: TORN + APPLE[1:],
        "Deliver Coke can 2 to location A": [
            ["go to the table"],
            ["pick up Coke can 2"],
            ["go to location A"],
            ["put down"],
        ],
    }
    try:
        operate(session(log.parent, script, chosen))
    except typer.Exit as done:
        sys.exit(done.exit_code)
