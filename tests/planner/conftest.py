"""Fixtures of the replay and resume tests: the city, and Example 1 recorded once."""

from __future__ import annotations

from pathlib import Path

import pytest

from core.llm.deterministic import DeterministicTestBackend
from core.scenario.loader import load
from core.scenario.model import Scenario
from tests.planner.replayed import SCENARIOS, record


@pytest.fixture(scope="session")
def city() -> Scenario:
    return load(SCENARIOS / "city.yaml")


@pytest.fixture(scope="session")
def example_1_log(city: Scenario, tmp_path_factory: pytest.TempPathFactory) -> Path:
    """The paper's Example 1 run to its end, the oracle answering every step (halting the
    blocked cones); tests copy it before changing it."""
    log = tmp_path_factory.mktemp("recorded") / "example_1.jsonl"
    record(log, city, "example_1", DeterministicTestBackend())
    return log
