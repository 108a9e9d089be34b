"""heracles calibrate and heracles run --headless with the embedded model, end to end."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

from core.events import event_from_record
from core.replay.verify import compare
from core.session_log import read_session_log
from tests.planner.replayed import lines, untimed

HERACLES = [sys.executable, "-c", "from heracles_tui.cli import main; main()"]


def _heracles(*args: str, stdin: str = "") -> subprocess.CompletedProcess[str]:
    return subprocess.run(
        [*HERACLES, *args], capture_output=True, text=True, input=stdin, timeout=600, check=False
    )


def _calibrate(out: Path, *model: str) -> Path:
    done = _heracles(
        "calibrate",
        "kitchen",
        "--distribution",
        "easy",
        "--m",
        "2",
        "--alpha",
        "0.5",
        "--out",
        str(out),
        *model,
    )
    assert done.returncode == 0, done.stderr
    assert "Calibrated on 2 missions from 'easy'" in done.stdout
    return out


@pytest.fixture(scope="module")
def calibration(tmp_path_factory: pytest.TempPathFactory) -> Path:
    return _calibrate(tmp_path_factory.mktemp("calibration") / "easy.json")


@pytest.fixture(scope="module")
def base_calibration(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """The pre-trained model's: its spread-out scores make wide sets, so runs ask."""
    out = tmp_path_factory.mktemp("calibration") / "easy-base.json"
    return _calibrate(out, "--model", "embedded-base")


def test_calibration_file_records_what_it_was_made_for(calibration: Path) -> None:
    record = json.loads(calibration.read_text())
    assert record["m"] == 2 and record["alpha"] == 0.5
    assert record["model"].startswith("SmolLM2-135M-Instruct")
    assert record["mode"] == "option_likelihood" and record["method"] == "heracles"
    # Sub-tasks end at their goal by default: an easy mission takes fewer than its T = 7 steps.
    assert record["padded"] is False
    assert len(record["scores"]) == 2 and all(1 <= len(s) < 7 for s in record["scores"])
    assert 0.0 <= record["q_bar"] <= 1.0


@pytest.fixture(scope="module")
def oracle_run(
    calibration: Path, tmp_path_factory: pytest.TempPathFactory
) -> tuple[Path, subprocess.CompletedProcess[str]]:
    """A headless run with the oracle answering, in the symbolic world: its log and output."""
    log = tmp_path_factory.mktemp("oracle") / "run.jsonl"
    done = _heracles(
        "run",
        "kitchen",
        "--mission",
        "apple_to_A",
        "--alpha",
        "0.5",
        "--calibration",
        str(calibration),
        "--help-policy",
        "oracle",
        "--world",
        "symbolic",
        "--headless",
        "--log",
        str(log),
    )
    return log, done


def test_headless_oracle_run_logs_every_event_and_sets_the_exit_status(
    calibration: Path, oracle_run: tuple[Path, subprocess.CompletedProcess[str]]
) -> None:
    log, done = oracle_run
    assert done.returncode in (0, 1), done.stderr
    assert "Traceback" not in done.stderr
    session = read_session_log(log)
    assert session.header["mission"]["id"] == "apple_to_A"
    assert session.header["calibration"] == str(calibration)
    assert session.header["world"] == "symbolic" and session.header["help"] == "oracle"
    assert session.header["padded"] is False
    assert "a sub-task ends at its goal" in done.stderr
    end = session.events[-1]
    assert end["type"] == "mission_end" and end["success"] is (done.returncode == 0)
    assert ("Mission accomplished" if end["success"] else "Mission failed") in done.stdout
    kinds = [e["type"] for e in session.events]
    assert kinds[0] == "subtask" and kinds.count("scores") >= 1


def _cut(log: Path, out: Path, keep: int, partial: int = 0) -> Path:
    """The first ``keep`` lines of ``log``, then ``partial`` bytes of the next one."""
    kept = log.read_bytes().split(b"\n")
    out.write_bytes(b"".join(line + b"\n" for line in kept[:keep]) + kept[keep][:partial])
    return out


def test_replay_verify_rescores_with_the_real_model(
    oracle_run: tuple[Path, subprocess.CompletedProcess[str]], tmp_path: Path
) -> None:
    log, _ = oracle_run
    records = lines(log)
    first_score = next(i for i, r in enumerate(records) if r["type"] == "scores")
    prefix = _cut(log, tmp_path / "prefix.jsonl", first_score + 1)
    done = _heracles("replay", str(prefix), "--verify")
    assert done.returncode == 0, done.stdout + done.stderr
    assert f"Replay matches: {first_score} events checked with SmolLM2" in done.stdout
    assert "stops before the mission's end" in done.stdout


def test_replay_recorded_needs_no_model(
    oracle_run: tuple[Path, subprocess.CompletedProcess[str]],
) -> None:
    log, _ = oracle_run
    script = (
        "import sys\n"
        "from heracles_tui.cli import app\n"
        f"sys.argv = ['heracles', 'replay', {str(log)!r}, '--recorded']\n"
        "try:\n"
        "    app()\n"
        "except SystemExit as end:\n"
        "    print('exit', end.code, 'torch' in sys.modules)\n"
    )
    done = subprocess.run(
        [sys.executable, "-c", script], capture_output=True, text=True, timeout=120, check=False
    )
    events = len(lines(log)) - 1
    assert f"Replay matches: {events} events checked on the recorded scores." in done.stdout
    assert "exit 0 False" in done.stdout, done.stderr


def test_resume_after_a_kill_ends_as_the_uninterrupted_run(
    oracle_run: tuple[Path, subprocess.CompletedProcess[str]], tmp_path: Path
) -> None:
    log, original = oracle_run
    records = lines(log)
    last_prompt = max(i for i, r in enumerate(records) if r["type"] == "prompt")
    killed = _cut(log, tmp_path / "killed.jsonl", last_prompt, partial=30)
    done = _heracles("run", "--resume", str(killed), "--headless")
    assert done.returncode == original.returncode, done.stderr
    assert f"Replaying the {last_prompt - 1} events" in done.stderr
    resumed = lines(killed)
    assert len(resumed) == len(records) and untimed(resumed[:1]) == untimed(records[:1])
    # The model's numbers may differ in the last bits from one load to the next.
    for line, (mine, theirs) in enumerate(zip(records[1:], resumed[1:], strict=True), start=2):
        assert compare(mine, event_from_record(theirs)) is None, f"line {line}"
    again = _heracles("run", "--resume", str(killed), "--headless")
    assert again.returncode == 2 and "nothing to resume" in again.stderr


def test_a_calibration_for_another_alpha_is_refused(calibration: Path, tmp_path: Path) -> None:
    done = _heracles(
        "run",
        "kitchen",
        "--alpha",
        "0.1",
        "--calibration",
        str(calibration),
        "--headless",
        "--world",
        "symbolic",
        "--log",
        str(tmp_path / "x.jsonl"),
    )
    assert done.returncode == 2
    assert "calibrated for alpha = 0.5" in done.stderr and "Traceback" not in done.stderr
    assert "calibrate again (on the command line: --alpha 0.5)." in done.stderr


def test_the_operator_answers_at_the_terminal(base_calibration: Path, tmp_path: Path) -> None:
    log = tmp_path / "operator.jsonl"
    done = _heracles(
        "run",
        "kitchen",
        "--mission",
        "apple_to_A",
        "--model",
        "embedded-base",
        "--alpha",
        "0.5",
        "--calibration",
        str(base_calibration),
        "--world",
        "symbolic",
        "--headless",
        "--log",
        str(log),
        stdin="h\ny\n" * 20,
    )
    assert done.returncode in (0, 1), done.stderr
    answers = [e for e in read_session_log(log).events if e["type"] == "help_answer"]
    # Two calibration missions at alpha 0.5 put q_bar at the worse one: with the pre-trained
    # model's spread-out scores the sets are wide, so the run asks at its first step.
    assert answers
    assert all(a["who"] == "operator" and a["decision"] is None for a in answers)
    # apple_to_A has one sub-task: a halt ends the mission, so the prompt asks first.
    assert "Halting ends the mission: no other sub-task is left. Halt? [y/N]" in done.stdout


def test_an_internal_error_is_one_sentence_without_a_traceback() -> None:
    script = (
        "import heracles_tui.cli as cli\n"
        "def boom(): raise RuntimeError('kaput')\n"
        "cli.app = boom\n"
        "cli.main()\n"
    )
    done = subprocess.run(
        [sys.executable, "-c", script], capture_output=True, text=True, timeout=120, check=False
    )
    assert done.returncode == 70
    assert "internal error (RuntimeError: kaput)" in done.stderr
    assert "Traceback" not in done.stderr


def test_calibrate_verify_finds_scores_that_are_not_the_models(
    calibration: Path, tmp_path: Path
) -> None:
    """A calibration with its scores changed and q_bar recomputed, unsigned, reads as
    consistent; re-scoring its draw names the first score the model does not give."""
    from core.conformal import calibrate, sequence_nonconformity

    record = json.loads(calibration.read_text())
    record.pop("signer", None)
    record.pop("signature", None)
    record["scores"] = [[0.99 * g for g in s] for s in record["scores"]]
    redone = calibrate([sequence_nonconformity(s) for s in record["scores"]], record["alpha"])
    record["nonconformity"] = list(redone.nonconformity)
    record["q_bar"], record["threshold"] = redone.q_bar, redone.threshold
    edited = tmp_path / "edited.json"
    edited.write_text(json.dumps(record))
    done = _heracles("calibrate", "kitchen", "--verify", str(edited))
    assert done.returncode == 2, done.stderr
    assert "the stored scores are not this model's: mission 1 (" in done.stderr
    assert "step 1: the model scores the ground truth" in done.stderr
    assert "Traceback" not in done.stderr
