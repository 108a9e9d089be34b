"""Test-wide settings and fixtures.

No hypothesis deadlines, since these machines are shared and noisy. The replay, resume and
replay-command tests share one recorded run of the paper's Example 1, and one run that the
expert helped from outside every prediction set. The installation's signing key lives in a
configuration folder of the test session's own (``XDG_CONFIG_HOME``, which the subprocesses
of tests inherit), never in the user's.
"""

from collections.abc import Iterator
from pathlib import Path

import pytest
from hypothesis import settings

from core.choices import HelpPolicy
from core.scenario.loader import load
from core.scenario.model import Scenario
from tests.llm.deterministic import DeterministicTestBackend
from tests.planner.replayed import SCENARIOS, TORN, record, torn_scorer

settings.register_profile("heracles", deadline=None)
settings.load_profile("heracles")


@pytest.fixture(scope="session", autouse=True)
def installation_config(tmp_path_factory: pytest.TempPathFactory) -> Iterator[Path]:
    """The configuration folder (and with it the signing key) of every test."""
    folder = tmp_path_factory.mktemp("config")
    with pytest.MonkeyPatch.context() as patch:
        patch.setenv("XDG_CONFIG_HOME", str(folder))
        yield folder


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


@pytest.fixture(scope="session")
def expert_log(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """The kitchen's apple_to_A run to its end with the expert helping, the scorer torn
    between two wrong decisions at every step, so every answer is from outside the set."""
    log = tmp_path_factory.mktemp("recorded") / "apple_to_A_expert.jsonl"
    kitchen = load(SCENARIOS / "kitchen.yaml")
    record(log, kitchen, "apple_to_A", torn_scorer(), calibration=TORN, policy=HelpPolicy.EXPERT)
    return log
