"""Recording runs for the replay and resume tests: a mission run to a session log."""

from __future__ import annotations

import json
from dataclasses import replace
from pathlib import Path
from typing import Any

from core.choices import HelpPolicy, WorldKind
from core.conformal import Calibration
from core.help import HelpProvider
from core.llm.backend import ScoringBackend
from core.scenario.model import Scenario
from core.session import RunConfig, automatic_helper, build_setup, logged_run
from core.session_log import CHAIN, SIGNATURE, SIGNER, SessionLogWriter
from core.signing import installation_key
from core.truth.executor import SymbolicExecutor
from core.world.executor import Executor
from tests.planner.scripted import ScriptedBackend

SCENARIOS = Path(__file__).parents[2] / "scenarios"
WIDE = Calibration(alpha=0.1, nonconformity=(1.0,), q_bar=1.0)
"""q_bar = 1: every set is every decision, so the oracle answers at every step."""
TORN = Calibration(alpha=0.1, nonconformity=(0.7,) * 9, q_bar=0.7)
"""Nine scores of 0.7 give q_bar = 0.7 at alpha = 0.1 (threshold 0.3): the two decisions a
scorer is torn between form the set, the others stay out."""


def torn_scorer() -> ScriptedBackend:
    """A scorer torn between two wrong decisions at every step of delivering the apple to
    location A, so that every set misses the truth and the expert answers from outside it."""
    torn = ["go to the shelf", "go to the counter"]
    return ScriptedBackend({"Deliver the apple to location A": [torn] * 20})


def record(
    log: Path,
    scenario: Scenario,
    mission: str,
    scorer: ScoringBackend,
    *,
    calibration: Calibration | None = WIDE,
    helper: HelpProvider | None = None,
    executor: Executor | None = None,
    world: WorldKind = WorldKind.SYMBOLIC,
    planner: str = "heracles",
    padded: bool = True,
    policy: HelpPolicy = HelpPolicy.ORACLE,
) -> list[dict[str, Any]]:
    """Run ``mission`` (the oracle helping, or the helper of ``policy``) and log it to
    ``log``; its event records."""
    config = RunConfig(
        scenario=scenario,
        mission=scenario.mission(mission),
        world=world,
        planner=planner,
        padded=padded,
    )
    helper = helper or automatic_helper(policy, scenario, config.mission, planner)
    assert helper is not None
    executor = executor or SymbolicExecutor(scenario)
    setup = replace(build_setup(config, scorer, helper, None, executor), calibration=calibration)
    return [event.to_record() for event in logged_run(config, setup, log, None)]


def cut_short(log: Path, out: Path, lines_kept: int, partial: int = 0) -> Path:
    """The log as a kill would leave it: ``lines_kept`` lines, then ``partial`` bytes of the
    next one (a write cut short)."""
    kept = log.read_bytes().split(b"\n")
    out.write_bytes(
        b"".join(line + b"\n" for line in kept[:lines_kept]) + kept[lines_kept][:partial]
    )
    return out


def untimed(records: list[dict[str, Any]]) -> list[dict[str, Any]]:
    """Records without their timings, which no re-run repeats."""
    return [{k: v for k, v in r.items() if k not in ("seconds", "started")} for r in records]


def lines(log: Path) -> list[dict[str, Any]]:
    """Every record of a log, header first, without the lines' chain values and signatures
    (the header keeps the signer's key)."""
    records = [json.loads(line) for line in log.read_text(encoding="utf-8").splitlines()]
    return [{k: v for k, v in r.items() if k not in (CHAIN, SIGNATURE)} for r in records]


def relog(path: Path, records: list[dict[str, Any]]) -> Path:
    """Write ``records`` (header first) to ``path`` as the program writes a log, hash chain
    and this installation's signatures included when the header names a signer (which must
    be this installation's): a log whose content differs from a run's without having been
    edited after."""
    key = installation_key() if SIGNER in records[0] else None
    with SessionLogWriter(path, path.open("w", encoding="utf-8"), key=key) as writer:
        for record in records:
            writer.append(record)
    return path
