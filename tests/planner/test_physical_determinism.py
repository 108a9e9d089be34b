"""The physical world's runs do not depend on the process: same log under any hash seed.

Python salts the hashes of strings per process (``PYTHONHASHSEED``), so a set of ids comes
out in another order in another process. Each run here is a process of its own
(:mod:`tests.planner.city_process`), under hash seeds that order the city's four cars
differently when nothing breaks their ties.
"""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest

from tests.planner.replayed import cut_short, lines, untimed

pytestmark = pytest.mark.slow

ROOT = Path(__file__).parents[2]
RECORDED, RERUN = "1", "3"
"""Hash seeds under which iterating the set of the four cars gives two different orders."""


def _city(command: str, log: Path, hash_seed: str) -> None:
    """Record or resume the city's run in a fresh process with ``hash_seed``."""
    env = {
        **os.environ,
        "PYTHONHASHSEED": hash_seed,
        "PYTHONPATH": os.pathsep.join(filter(None, (str(ROOT), os.environ.get("PYTHONPATH")))),
    }
    result = subprocess.run(
        [sys.executable, "-m", "tests.planner.city_process", command, str(log)],
        cwd=ROOT,
        env=env,
        capture_output=True,
        text=True,
        check=False,
        timeout=300,
    )
    assert result.returncode == 0, result.stderr


@pytest.fixture(scope="module")
def city_log(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """The city's run to its end, recorded under hash seed :data:`RECORDED`."""
    log = tmp_path_factory.mktemp("city") / "recorded.jsonl"
    _city("record", log, RECORDED)
    return log


def test_the_run_logs_the_same_events_under_another_hash_seed(
    city_log: Path, tmp_path: Path
) -> None:
    """Event for event the same, timings aside, the blocked reason's obstacles included."""
    other = tmp_path / "other.jsonl"
    _city("record", other, RERUN)
    recorded, rerun = untimed(lines(city_log)), untimed(lines(other))
    assert [r["type"] for r in recorded].count("blocked") == 1
    assert recorded == rerun


def test_a_run_killed_at_a_help_request_resumes_in_another_process(
    city_log: Path, tmp_path: Path
) -> None:
    """The resume re-runs the blocked "go to location C" before the help request, in a
    process whose set order differs, and ends as the uninterrupted run."""
    records = lines(city_log)
    asked = next(i for i, r in enumerate(records) if r["type"] == "help_requested") + 1
    killed = cut_short(city_log, tmp_path / "killed.jsonl", asked)
    _city("resume", killed, RERUN)
    assert untimed(lines(killed)) == untimed(records)
