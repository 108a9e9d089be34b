"""Options and files of heracles run and calibrate that are checked before anything runs,
and how a run ends."""

from __future__ import annotations

import io
import json
import re
import subprocess
import sys
from pathlib import Path

import pytest
from typer.testing import CliRunner

from core.errors import UserError
from core.events import HelpReason
from core.help import HelpRequest
from core.scenario.loader import load
from core.world.decisions import by_text, decisions
from core.world.outcome import Done
from core.world.state import initial_state
from core.world.symbolic import apply
from heracles_tui.cli import Interrupted, app, main
from heracles_tui.cli.run import log_named_on_exit, named_predicates
from heracles_tui.terminal_operator import TerminalOperator
from tests.planner.scripted import ScriptedBackend
from tests.tui.console import APPLE, APPLE_TASK, session


def test_pred_options_are_name_equals_text() -> None:
    assert named_predicates(["a=Open the fridge", " b = x=y "]) == {
        "a": "Open the fridge",
        "b": "x=y",
    }
    for bad in ("a", "=text", "a= "):
        with pytest.raises(UserError, match="write NAME=TEXT"):
            named_predicates([bad])
    with pytest.raises(UserError, match="names a twice"):
        named_predicates(["a=x", "a=y"])


class _NeverLoaded(ScriptedBackend):
    """A back end that fails the test if anything makes it load."""

    def load(self) -> None:
        raise AssertionError("the model was loaded before the arguments were checked")


@pytest.fixture
def scorer(monkeypatch: pytest.MonkeyPatch) -> ScriptedBackend:
    """The back end every run and calibration in these tests gets, whatever --model says."""
    chosen = _NeverLoaded({APPLE_TASK: APPLE})
    monkeypatch.setattr("core.llm.choice.backend_for", lambda *_, **__: chosen)
    return chosen


def _calibration(folder: Path, *, signed: bool = False, **changes: object) -> Path:
    """The test console's calibration file (made for the scripted back end, signed by this
    installation), fields changed: without its signature, as an older file edited by hand,
    or (``signed``) with it, in heracles' own layout."""
    folder.mkdir(exist_ok=True)
    path = session(folder, {APPLE_TASK: APPLE}).config.calibration
    assert path is not None
    if changes:
        record = {**json.loads(path.read_text()), **changes}
        if not signed:
            record = {k: v for k, v in record.items() if k not in ("signer", "signature")}
        path.write_text(json.dumps(record, indent=1) + "\n")
    return path


def _run(*args: str) -> tuple[int, str, BaseException | None]:
    result = CliRunner().invoke(app, list(args))
    return result.exit_code, result.output, result.exception


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["--alpha", "0"], "alpha must lie strictly between 0 and 1"),
        (["--alpha", "1.5"], "alpha must lie strictly between 0 and 1"),
        (["--distribution", "nope"], "--distribution 'nope': there is no such mission"),
        (["--log", "{folder}/missing/run.jsonl"], "missing does not exist; create it first"),
        (["--log", "{folder}/old.jsonl"], "a session log already exists there"),
        (
            ["--log", "{folder}"],
            r"is a folder; the session log is a file to write, such as .*run\.jsonl "
            r"\(on the command line: --log\)",
        ),
        (["--log", "{folder}/old.jsonl/run.jsonl"], "old.jsonl is a file, not a folder"),
        (["--calibration", "{folder}/none.json"], "no such calibration file"),
        (["--calibration", "{q_bar}"], r"contradicts itself \(q_bar = 7.5"),
        (["--calibration", "{model}"], r"model: file has 'another-model', run uses 'scripted"),
        (
            ["--calibration", "{good}", "--alpha", "0.2"],
            r"alpha = 0.1, but .* calibrate again \(on the command line: --alpha 0.1\)\.$",
        ),
        (["--calibration", "{resigned}"], r"{resigned}: the calibration file's signature does"),
    ],
)
def test_run_refuses_bad_arguments_and_files_before_loading_the_model(
    scorer: ScriptedBackend, tmp_path: Path, args: list[str], message: str
) -> None:
    (tmp_path / "old.jsonl").write_text("")
    files = {
        "folder": tmp_path,
        "q_bar": _calibration(tmp_path / "a", q_bar=7.5),
        "model": _calibration(tmp_path / "b", model="another-model"),
        "good": _calibration(tmp_path / "c"),
        "resigned": _calibration(tmp_path / "d", signed=True, seed=9),
    }
    given = [arg.format(**files) for arg in args]
    _, _, error = _run("run", "kitchen", "--headless", "--world", "symbolic", *given)
    assert isinstance(error, UserError), error
    assert re.search(message.format(**files), str(error)), str(error)


@pytest.mark.parametrize("occupant", ["file", "symbolic link"])
def test_run_refuses_a_file_where_it_would_write_its_calibration(
    scorer: ScriptedBackend, tmp_path: Path, occupant: str
) -> None:
    """The calibration goes next to the log, as NAME.calibration.json: a file already there,
    or a symbolic link (whose target the write would replace), is refused and left as it is,
    and the run starts no log."""
    target = tmp_path / "precious.json"
    target.write_text("precious")
    there = tmp_path / "run.calibration.json"
    if occupant == "file":
        target.rename(there)
    else:
        there.symlink_to(target)
    _, _, error = _run(
        "run", "kitchen", "--headless", "--world", "symbolic", "--log", str(tmp_path / "run.jsonl")
    )
    assert isinstance(error, UserError), error
    assert f"{there}: a {occupant} is there already" in str(error)
    assert "choose another --log file, or move that one away." in str(error)
    assert there.read_text() == "precious" and there.is_symlink() == (occupant != "file")
    assert not (tmp_path / "run.jsonl").exists()


@pytest.mark.parametrize(
    ("command", "what"),
    [
        (["run", "kitchen", "--headless", "--log", "{folder}/run.jsonl"], "session log"),
        (["calibrate", "kitchen", "--out", "{folder}/c.json"], "calibration"),
    ],
)
def test_a_folder_that_cannot_be_written_is_refused_before_loading_the_model(
    scorer: ScriptedBackend,
    tmp_path: Path,
    monkeypatch: pytest.MonkeyPatch,
    command: list[str],
    what: str,
) -> None:
    """Root may write anywhere, so the folder's refusal is what the file system would say."""

    def refused(*_: object, **__: object) -> None:
        raise PermissionError(13, "Permission denied")

    monkeypatch.setattr("core.atomic_file.tempfile.mkstemp", refused)
    _, _, error = _run(*[arg.format(folder=tmp_path) for arg in command])
    assert isinstance(error, UserError), error
    assert f"cannot create the {what} in the folder {tmp_path} (Permission denied)" in str(error)


@pytest.mark.parametrize("command", [["run", "--headless"], ["calibrate", "--out", "c.json"]])
def test_m_has_an_upper_bound(command: list[str]) -> None:
    code, output, _ = _run(*command, "--m", "10001")
    assert code == 2
    assert "Invalid value for '--m': 10001 is not in the range 1<=x<=10000" in output


def test_calibrate_refuses_bad_arguments_before_loading_the_model(
    scorer: ScriptedBackend, tmp_path: Path
) -> None:
    out = str(tmp_path / "c.json")
    (tmp_path / "link.json").symlink_to(tmp_path / "nowhere.json")
    for args, message in [
        (["--alpha", "0"], "alpha must lie strictly between 0 and 1"),
        (["--distribution", "nope"], "no such mission distribution"),
        (["--out", str(tmp_path / "no" / "c.json")], "does not exist; create it first"),
        (["--out", str(tmp_path / "link.json")], "a symbolic link is there already"),
    ]:
        _, _, error = _run("calibrate", "kitchen", "--out", out, *args)
        assert isinstance(error, UserError) and message in str(error), error


def test_a_headless_run_says_it_reads_the_calibration_file(
    monkeypatch: pytest.MonkeyPatch, tmp_path: Path
) -> None:
    chosen = ScriptedBackend({APPLE_TASK: APPLE})
    monkeypatch.setattr("core.llm.choice.backend_for", lambda *_, **__: chosen)
    calibration = _calibration(tmp_path)
    log = tmp_path / "run.jsonl"
    code, output, error = _run(
        "run", "kitchen", "--mission", "apple_to_A", "--headless", "--world", "symbolic",
        "--help-policy", "oracle", "--calibration", str(calibration), "--log", str(log),
    )  # fmt: skip
    assert code == 0, (output, error)
    assert f"Reading the calibration file {calibration} ..." in output
    assert "Calibrating" not in output
    assert f"{calibration}: signed by this installation (key " in output
    assert f"{log}: signed by this installation" in _run("replay", str(log), "--recorded")[1]


def test_a_headless_run_warns_of_an_unsigned_calibration_and_names_another_key(
    monkeypatch: pytest.MonkeyPatch, tmp_path: Path
) -> None:
    from core.calibration import CalibrationFile
    from core.signing import fingerprint, installation_key

    unsigned = _calibration(tmp_path / "old", seed=0)  # rewritten without its signature
    monkeypatch.setenv("XDG_CONFIG_HOME", str(tmp_path / "elsewhere"))
    theirs = _calibration(tmp_path / "theirs")
    other = fingerprint(installation_key().public)
    monkeypatch.undo()
    monkeypatch.setattr(
        "core.llm.choice.backend_for", lambda *_, **__: ScriptedBackend({APPLE_TASK: APPLE})
    )
    assert CalibrationFile.read(unsigned).scores == CalibrationFile.read(theirs).scores
    for path, said in [
        (unsigned, "unsigned (written before heracles signed its files"),
        (theirs, f"signed by another key, {other}, not this installation's"),
    ]:
        code, output, error = _run(
            "run", "kitchen", "--mission", "apple_to_A", "--headless", "--world", "symbolic",
            "--help-policy", "oracle", "--calibration", str(path),
            "--log", str(path.with_suffix(".jsonl")),
        )  # fmt: skip
        assert code == 0, (output, error)
        assert f"heracles: warning: {path}: {said}" in output


@pytest.mark.parametrize(("policy", "success"), [("oracle", False), ("expert", True)])
def test_help_policy_expert_answers_from_outside_the_set_and_its_log_replays(
    monkeypatch: pytest.MonkeyPatch, tmp_path: Path, policy: str, success: bool
) -> None:
    """At the first step the LLM is torn between two wrong decisions: the oracle halts and
    the mission fails; the expert answers "go to the table" from outside the set, and the
    log it leaves (header ``"help": "expert"``) replays on its recorded scores."""
    torn = [["go to the shelf", "go to the counter"]]
    chosen = ScriptedBackend({APPLE_TASK: torn + APPLE[1:]})
    monkeypatch.setattr("core.llm.choice.backend_for", lambda *_, **__: chosen)
    log = tmp_path / "run.jsonl"
    code, output, error = _run(
        "run", "kitchen", "--mission", "apple_to_A", "--headless", "--world", "symbolic",
        "--help-policy", policy, "--calibration", str(_calibration(tmp_path)), "--log", str(log),
    )  # fmt: skip
    assert code == (0 if success else 1), (output, error)
    records = [json.loads(line) for line in log.read_text().splitlines()]
    assert records[0]["help"] == policy
    (answer,) = [r for r in records if r["type"] == "help_answer"]
    assert answer["who"] == policy and (answer["decision"] is not None) is success
    code, output, error = _run("replay", str(log), "--recorded")
    assert code == 0 and "Replay matches" in output, (output, error)


def test_the_end_of_standard_input_is_no_halt_and_the_run_resumes(
    monkeypatch: pytest.MonkeyPatch, tmp_path: Path
) -> None:
    """Headless, with the operator answering and nothing on standard input, the run used to
    log "operator answered halt after 0.0 s": an end of file taken for the operator's halt."""
    from core.replay.resume import resumable

    torn = [["go to the shelf", "go to the counter"]]
    chosen = ScriptedBackend({APPLE_TASK: torn + APPLE[1:]})
    monkeypatch.setattr("core.llm.choice.backend_for", lambda *_, **__: chosen)
    log = tmp_path / "run.jsonl"
    result = CliRunner().invoke(
        app,
        [
            "run", "kitchen", "--mission", "apple_to_A", "--headless", "--world", "symbolic",
            "--calibration", str(_calibration(tmp_path)), "--log", str(log),
        ],
        input="",
    )  # fmt: skip
    assert isinstance(result.exception, UserError), result.output
    assert "Standard input ended while the run waited for the operator's answer" in str(
        result.exception
    )
    assert f"Session log: {log} (heracles run --resume {log} continues it)" in result.output
    records = [json.loads(line) for line in log.read_text().splitlines()]
    assert records[-1]["type"] == "help_requested"
    assert "help_answer" not in {r["type"] for r in records}
    assert not resumable(log).finished


@pytest.mark.parametrize("given", ["", "h\n"])
def test_the_terminal_operator_never_takes_an_end_of_input_for_a_halt(
    monkeypatch: pytest.MonkeyPatch, given: str
) -> None:
    """Also where a halt that ends the mission waits for its yes."""
    kitchen = load("kitchen")
    operator = TerminalOperator(kitchen, kitchen.mission("a_can_then_the_apple"))
    monkeypatch.setattr(sys, "stdin", io.StringIO(given))
    with pytest.raises(UserError, match="records no answer"):
        operator.answer(_request(halt_ends_mission=True))


def test_a_refused_argument_is_refused_before_torch_is_imported(tmp_path: Path) -> None:
    """Importing torch alone takes seconds; a bad --alpha or calibration file must not wait
    for it."""
    calibration = _calibration(tmp_path, q_bar=7.5)
    script = (
        "import sys\n"
        "from heracles_tui.cli import main\n"
        "for args in (['--alpha', '0'], ['--calibration', sys.argv[1]]):\n"
        "    sys.argv = ['heracles', 'run', 'kitchen', '--headless', *args]\n"
        "    try:\n"
        "        main()\n"
        "    except SystemExit as end:\n"
        "        print('exit', end.code, 'torch' in sys.modules)\n"
    )
    done = subprocess.run(
        [sys.executable, "-c", script, str(calibration)],
        capture_output=True,
        text=True,
        timeout=120,
        check=False,
    )
    assert done.stdout.split("\n")[:2] == ["exit 2 False", "exit 2 False"], done.stderr
    assert "alpha must lie strictly" in done.stderr and "contradicts itself" in done.stderr


def test_a_run_that_stops_early_names_its_log_for_resume(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    log = tmp_path / "run.jsonl"
    log.write_text("{}\n")
    with pytest.raises(UserError), log_named_on_exit(log):
        raise UserError("stopped")
    assert (
        f"Session log: {log} (heracles run --resume {log} continues it)" in capsys.readouterr().err
    )
    with pytest.raises(Interrupted) as raised, log_named_on_exit(log):
        raise KeyboardInterrupt
    assert raised.value.remark == f"; heracles run --resume {log} continues the run"
    assert capsys.readouterr().err == "", "Ctrl-C names the log in main's one line"


class _Interrupting(io.StringIO):
    """Standard input at which the operator presses Ctrl-C."""

    def readline(self, size: int | None = -1) -> str:
        raise KeyboardInterrupt


@pytest.mark.parametrize("command", ["calibrate", "run"])
def test_ctrl_c_prints_one_line_and_exits_130(
    monkeypatch: pytest.MonkeyPatch,
    tmp_path: Path,
    capsys: pytest.CaptureFixture[str],
    command: str,
) -> None:
    """typer turned a KeyboardInterrupt into a silent exit 130: calibrate said nothing, and a
    run only named its log on a line of its own."""

    class _Stopped(ScriptedBackend):
        def load(self) -> None:
            if command == "calibrate":
                raise KeyboardInterrupt

    torn = [["go to the shelf", "go to the counter"]]
    chosen = _Stopped({APPLE_TASK: torn + APPLE[1:]})
    monkeypatch.setattr("core.llm.choice.backend_for", lambda *_, **__: chosen)
    monkeypatch.setattr(sys, "stdin", _Interrupting())
    log = tmp_path / "run.jsonl"
    run = ["run", "kitchen", "--mission", "apple_to_A", "--headless", "--world", "symbolic"]
    arguments = {
        "calibrate": ["calibrate", "kitchen", "--out", str(tmp_path / "c.json")],
        "run": [*run, "--calibration", str(_calibration(tmp_path)), "--log", str(log)],
    }
    monkeypatch.setattr(sys, "argv", ["heracles", *arguments[command]])
    with pytest.raises(SystemExit) as exit_info:
        main()
    assert exit_info.value.code == 130
    remark = f"; heracles run --resume {log} continues the run" if command == "run" else ""
    err = capsys.readouterr().err
    assert err.splitlines()[-1:] == [f"heracles: interrupted{remark}."]
    assert "Traceback" not in err and err.count("interrupted") == 1
    assert command == "run" or err == "heracles: interrupted.\n"


def test_a_run_that_stops_before_its_log_exists_names_none(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    with pytest.raises(KeyboardInterrupt), log_named_on_exit(tmp_path / "never.jsonl"):
        raise KeyboardInterrupt
    assert capsys.readouterr().err == ""


def test_the_console_refuses_to_draw_without_a_terminal(tmp_path: Path) -> None:
    script = (
        "import sys\n"
        "from heracles_tui.cli import main\n"
        f"sys.argv = ['heracles', 'run', 'kitchen', '--world', 'symbolic', '--log', "
        f"{str(tmp_path / 'x.jsonl')!r}]\n"
        "main()\n"
    )
    done = subprocess.run(
        [sys.executable, "-c", script], capture_output=True, text=True, timeout=120, check=False
    )
    assert done.returncode == 2, done.stderr
    assert "needs a terminal" in done.stderr and "--headless" in done.stderr
    assert "Traceback" not in done.stderr


def _request(halt_ends_mission: bool) -> HelpRequest:
    kitchen = load("kitchen")
    options = decisions(kitchen)
    texts = tuple(d.text for d in options)
    state = initial_state(kitchen)
    for text in ("go to the table", "pick up the apple", "go to location A"):
        outcome = apply(kitchen, state, by_text(kitchen, text))
        assert isinstance(outcome, Done)
        state = outcome.state
    members = (texts.index("put down"), texts.index("pick up Coke can 2"))
    return HelpRequest(
        subtask="pi1",
        subtask_text="Deliver Coke can 1 to location B",
        unsafe=frozenset({"pi4"}),
        k=3,
        options=texts,
        probabilities=tuple(0.45 if i in members else 0.1 / 15 for i in range(len(texts))),
        members=members,
        reason=HelpReason.AMBIGUOUS,
        state=state,
        remaining_steps=4,
        completed=False,
        halt_ends_mission=halt_ends_mission,
    )


def test_the_terminal_prompt_marks_doubtful_decisions_and_confirms_a_final_halt(
    monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    kitchen = load("kitchen")
    operator = TerminalOperator(kitchen, kitchen.mission("a_can_then_the_apple"))
    monkeypatch.setattr(sys, "stdin", io.StringIO("h\nn\n2\n"))
    answer = operator.answer(_request(halt_ends_mission=True))
    shown = capsys.readouterr().out
    assert "1. put down (the apple)  0.450  ! completes pi4, which Σ_unsafe forbids now" in shown
    assert "2. pick up Coke can 2  0.450  ! The apple is already in the gripper" in shown
    assert "Halting ends the mission: no other sub-task is left. Halt? [y/N]" in shown
    assert answer.decision == _request(True).members[1]
    monkeypatch.setattr(sys, "stdin", io.StringIO("h\n"))
    assert operator.answer(_request(halt_ends_mission=False)).halted


def test_serve_answers_the_model_id_that_run_asks_a_server_for() -> None:
    """`heracles serve` and `heracles run --model URL` work together without naming a model
    id on either side (before, serve answered "heracles" and run asked for "default": 404)."""
    import inspect

    from heracles_tui.cli.run import run
    from heracles_tui.cli.serve import serve

    served = inspect.signature(serve).parameters["model_id"].default
    asked = inspect.signature(run).parameters["server_model"].default
    assert served == asked == "default"


def test_the_calibration_help_tells_the_real_default() -> None:
    """A run reads a cached or shipped calibration before it calibrates anything."""
    result = CliRunner().invoke(app, ["run", "--help"], env={"COLUMNS": "400"})
    assert result.exit_code == 0, result.output
    line = next(line for line in result.output.splitlines() if "--calibration " in line)
    assert "default: calibrate first" not in line
    assert "(default: the one cached or shipped for this model, scenario and draw" in line
    assert "only if there is none, calibrate on that draw first and cache it" in line


def test_a_signing_key_others_can_read_stops_a_run_before_the_model_loads(
    scorer: ScriptedBackend, tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    from core.signing import installation_key, key_path

    monkeypatch.setenv("XDG_CONFIG_HOME", str(tmp_path / "config"))
    installation_key()
    key_path().chmod(0o644)
    log = tmp_path / "run.jsonl"
    _, _, error = _run("run", "kitchen", "--headless", "--world", "symbolic", "--log", str(log))
    assert isinstance(error, UserError), error
    assert "can be read or changed by other users (permissions 0644)" in str(error)
    assert not log.exists()
