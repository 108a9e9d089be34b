"""Test-wide settings and fixtures.

No hypothesis deadlines, since these machines are shared and noisy. The replay, resume and
replay-command tests share one recorded run of the paper's Example 1.
"""

from pathlib import Path

import pytest
from hypothesis import settings

from core.scenario.loader import load
from core.scenario.model import Scenario
from tests.llm.deterministic import DeterministicTestBackend
from tests.planner.replayed import SCENARIOS, record

settings.register_profile("heracles", deadline=None)
settings.load_profile("heracles")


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
