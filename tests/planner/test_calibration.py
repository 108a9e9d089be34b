"""Calibration data follows the ground truth with exactly the prompts a run would see."""

from __future__ import annotations

import json
from dataclasses import replace
from pathlib import Path
from typing import Any

import pytest

from core.calibration import (
    CalibrationFile,
    Provenance,
    calibrate_missions,
    ground_truth_scores,
    scenario_digest,
)
from core.errors import UserError
from core.grounding import ground_mission
from core.help import NoHelp
from core.ltl.natural import to_english
from core.ltl.parser import parse
from core.prompt.builder import PromptBuilder, load_templates, option_text
from core.prompt.style import PromptStyle
from core.runner import Run, Setup
from core.scenario.loader import load
from core.scenario.model import Mission as ScenarioMission
from core.scenario.model import Scenario
from core.truth.executor import SymbolicExecutor
from core.truth.ground_truth import mission_truth
from core.world.decisions import decisions
from tests.planner.scripted import ScriptedBackend

SCENARIOS = Path(__file__).parents[2] / "scenarios"


@pytest.fixture(scope="module")
def kitchen() -> Scenario:
    return load(SCENARIOS / "kitchen.yaml")


def _truth_script(scenario: Scenario, mission: ScenarioMission) -> dict[str, list[list[str]]]:
    """A script that favours the ground truth, sub-task by sub-task."""
    script: dict[str, list[list[str]]] = {}
    for step in mission_truth(scenario, mission).steps:
        text = mission.predicates[step.truth.target].text
        script.setdefault(text, []).extend([d.text] for d in step.executed)
    return script


def _builder(scenario: Scenario) -> PromptBuilder:
    return PromptBuilder(scenario, decisions(scenario), load_templates())


def _mission_script(scenario: Scenario, mission: ScenarioMission) -> dict[str, list[list[str]]]:
    """A script that favours the ground truth of the whole mission, sub-tasks back to back."""
    english = to_english(parse(mission.formula), {n: p.text for n, p in mission.predicates.items()})
    plan = [
        [d.text]
        for step in mission_truth(scenario, mission).steps
        for d in step.executed[: step.truth.length]
    ]
    return {english.rstrip("."): plan}


def _run_prompts(
    scenario: Scenario,
    mission: ScenarioMission,
    backend: ScriptedBackend,
    method: str,
    padded: bool = True,
) -> bool:
    """Run the mission without help on ``backend``; whether it succeeded."""
    options = decisions(scenario)
    setup = Setup(
        mission=ground_mission(scenario, mission.formula, mission.predicates),
        options=options,
        option_texts=tuple(option_text(d) for d in options),
        executor=SymbolicExecutor(scenario),
        prompter=_builder(scenario),
        scorer=backend,
        helper=NoHelp(),
        calibration=None,
        padded=padded,
    )
    run = Run(setup)
    events = list(run.heracles() if method == "heracles" else run.whole_mission())
    return bool(events[-1].success)  # type: ignore[attr-defined]


@pytest.mark.parametrize("padded", [True, False])
@pytest.mark.parametrize("method", list(PromptStyle))
@pytest.mark.parametrize("mission_id", ["water_bottle_to_B", "coke_before_apple"])
def test_calibration_prompts_are_the_prompts_of_a_run_along_the_ground_truth(
    kitchen: Scenario, mission_id: str, method: PromptStyle, padded: bool
) -> None:
    mission = kitchen.mission(mission_id)
    script = _truth_script if method == "heracles" else _mission_script
    calibrating = ScriptedBackend(script(kitchen, mission))
    scores = ground_truth_scores(
        kitchen, mission, calibrating, _builder(kitchen), method=method, padded=padded
    )
    assert min(scores) > 0.9  # the script favours every ground-truth decision

    running = ScriptedBackend(script(kitchen, mission))
    assert _run_prompts(kitchen, mission, running, method, padded)
    assert running.scored_prompts == calibrating.scored_prompts


def test_finishing_at_the_goal_calibrates_on_the_unpadded_steps(kitchen: Scenario) -> None:
    mission = kitchen.mission("coke_before_apple")
    truth = mission_truth(kitchen, mission)
    cut = ground_truth_scores(
        kitchen, mission, ScriptedBackend({}), _builder(kitchen), padded=False
    )
    assert len(cut) == sum(step.truth.length or 0 for step in truth.steps)


def test_heracles_calibration_pads_each_subtask_to_t_and_knowno_stops_at_acceptance(
    kitchen: Scenario,
) -> None:
    mission = kitchen.mission("coke_before_apple")
    truth = mission_truth(kitchen, mission)
    heracles = ground_truth_scores(kitchen, mission, ScriptedBackend({}), _builder(kitchen))
    assert len(heracles) == kitchen.horizon * len(mission.predicates)
    backend = ScriptedBackend({})
    knowno = ground_truth_scores(kitchen, mission, backend, _builder(kitchen), method="knowno")
    assert len(knowno) == sum(step.truth.length or 0 for step in truth.steps) < len(heracles)
    english = to_english(parse(mission.formula), {n: p.text for n, p in mission.predicates.items()})
    assert all(f"Mission: {english}\n" in prompt for prompt in backend.scored_prompts)


def test_calibrate_missions_gives_q_bar_from_the_worst_steps(kitchen: Scenario) -> None:
    missions = [kitchen.mission("apple_to_A"), kitchen.mission("water_bottle_to_B")]
    script = {}
    for mission in missions:
        script |= _truth_script(kitchen, mission)
    calls: list[tuple[int, int]] = []
    calibration, scores = calibrate_missions(
        kitchen,
        missions,
        ScriptedBackend(script),
        _builder(kitchen),
        alpha=0.4,
        progress=lambda done, total: calls.append((done, total)),
    )
    assert calls == [(1, 2), (2, 2)]
    assert calibration.m == 2 and len(scores) == 2
    assert calibration.q_bar == pytest.approx(max(1 - min(s) for s in scores))


def _file(kitchen: Scenario) -> CalibrationFile:
    from core.conformal import calibrate

    return CalibrationFile(
        calibration=calibrate([0.1, 0.2, 0.3], 0.25),
        provenance=Provenance(
            "heracles", "model-x", "option_likelihood", "abc", "kitchen", scenario_digest(kitchen)
        ),
        distribution="paper",
        seed=3,
        missions=("a", "b", "c"),
        scores=((0.9,), (0.8, 0.95), (0.7,)),
    )


def test_a_calibration_file_round_trips(tmp_path: Path, kitchen: Scenario) -> None:
    original = _file(kitchen)
    path = tmp_path / "calibration.json"
    original.save(path)
    assert CalibrationFile.read(path) == original


@pytest.mark.parametrize("occupant", ["file", "symbolic link"])
def test_a_new_calibration_file_replaces_nothing_that_appeared_meanwhile(
    tmp_path: Path, kitchen: Scenario, occupant: str
) -> None:
    target, path = tmp_path / "target.json", tmp_path / "run.calibration.json"
    target.write_text("precious")
    if occupant == "file":
        target.rename(path)
    else:
        path.symlink_to(target)
    with pytest.raises(UserError, match=f"a {occupant} appeared there since the run started"):
        _file(kitchen).save(path, new=True)
    assert path.read_text() == "precious" and path.is_symlink() == (occupant != "file")


def test_a_file_for_another_set_up_is_refused_with_the_differences(
    tmp_path: Path, kitchen: Scenario
) -> None:
    original = _file(kitchen)
    other = Provenance("heracles", "model-y", "option_likelihood", "abc", "kitchen", "0" * 64)
    with pytest.raises(UserError, match=r"model: file has 'model-x', run uses 'model-y'"):
        original.check(other, tmp_path / "c.json")
    original.check(original.provenance, tmp_path / "c.json")


def test_a_file_without_the_padding_field_was_padded_and_serves_only_padded_runs(
    tmp_path: Path, kitchen: Scenario
) -> None:
    original = _file(kitchen)
    path = tmp_path / "calibration.json"
    original.save(path)
    record = _unsigned(json.loads(path.read_text()))
    del record["padded"]
    path.write_text(json.dumps(record))
    read = CalibrationFile.read(path)
    assert read.provenance.padded and read == original
    unpadded = replace(original.provenance, padded=False)
    with pytest.raises(UserError, match=r"padded: file has True, run uses False"):
        read.check(unpadded, path)


@pytest.mark.parametrize(
    ("content", "message"),
    [
        ("{", "not a calibration file"),
        ('{"version": 9}', "version 1"),
        ('{"version": 1}', "incomplete"),
    ],
)
def test_malformed_calibration_files_are_clear_errors(
    tmp_path: Path, content: str, message: str
) -> None:
    path = tmp_path / "c.json"
    path.write_text(content)
    with pytest.raises(UserError, match=message):
        CalibrationFile.read(path)


def test_the_scenario_digest_follows_content(kitchen: Scenario) -> None:
    assert scenario_digest(kitchen) == scenario_digest(load(SCENARIOS / "kitchen.yaml"))
    assert scenario_digest(kitchen) != scenario_digest(load(SCENARIOS / "city.yaml"))


def test_ground_truth_steps_report_top1_with_the_runners_tie_break(kitchen: Scenario) -> None:
    from core.calibration import GroundTruthStep, ground_truth_steps

    assert GroundTruthStep((0.2, 0.5, 0.3), 1).top1
    assert not GroundTruthStep((0.5, 0.5), 1).top1
    mission = kitchen.mission("apple_to_A")
    steps = ground_truth_steps(
        kitchen, mission, ScriptedBackend(_truth_script(kitchen, mission)), _builder(kitchen)
    )
    assert len(steps) == 7 and all(step.top1 for step in steps)


def _unsigned(record: dict[str, Any]) -> dict[str, Any]:
    """A calibration file's record without its signature: as files were before signing."""
    return {k: v for k, v in record.items() if k not in ("signer", "signature")}


def _saved(tmp_path: Path, kitchen: Scenario, **changes: object) -> Path:
    """A saved calibration file with fields of its JSON record changed, unsigned (as an
    older file edited by hand), so that the checks of its content are what refuse it."""
    path = tmp_path / "calibration.json"
    _file(kitchen).save(path)
    record = _unsigned(json.loads(path.read_text()))
    record.update(changes)
    path.write_text(json.dumps(record))
    return path


@pytest.mark.parametrize(
    ("changes", "message"),
    [
        ({"q_bar": 7.5}, r"q_bar = 7.5, but its 3 scores at alpha = 0.25 give q_bar = 0.3"),
        ({"q_bar": 0.2, "threshold": 0.8}, r"q_bar = 0.2, but its 3 scores"),
        ({"alpha": 0.0}, r"alpha = 0.0 is not strictly between 0 and 1"),
        ({"alpha": 0.6}, r"q_bar = 0.3, but its 3 scores at alpha = 0.6 give q_bar = 0.2"),
        ({"threshold": 0.5}, r"threshold = 0.5, but 1 - q_bar"),
        ({"m": 4}, r"M = 4, with 3 non-conformity scores, 3 missions and 3 score sequences"),
        ({"missions": ["a"]}, r"M = 3, with 3 non-conformity scores, 1 missions"),
        ({"nonconformity": [0.1, 0.2, 1.3]}, r"non-conformity score 3 is 1.3, but its scores"),
        ({"scores": [[0.9], [0.8, 0.95], [0.75]]}, r"non-conformity score 3 is 0.3, but its"),
        ({"scores": [[0.9], [], [0.7]]}, r"score sequence 2 is empty"),
        ({"scores": [[0.9], [0.8, 1.95], [0.7]]}, r"score sequence 2 .* outside \[0, 1\]"),
    ],
)
def test_a_calibration_file_that_contradicts_itself_is_refused(
    tmp_path: Path, kitchen: Scenario, changes: dict[str, object], message: str
) -> None:
    path = _saved(tmp_path, kitchen, **changes)
    with pytest.raises(UserError, match=rf"contradicts itself \({message}"):
        CalibrationFile.read(path)


@pytest.mark.parametrize(
    ("changes", "message"),
    [
        ({"alpha": "0.25"}, r"'alpha' must be a finite number, not '0.25'"),
        ({"q_bar": True}, r"'q_bar' must be a finite number, not True"),
        ({"nonconformity": [0.1, float("nan"), 0.3]}, r"'nonconformity' must be a finite"),
        ({"seed": 3.5}, r"'seed' must be an integer"),
        ({"model": ["x"]}, r"'model' must be text or a number, not \['x'\]"),
        ({"method": "oracle"}, r"'method' must be one of heracles, knowno"),
        ({"scores": "many"}, r"'scores' must be a list"),
        ({"alpha": 10**400}, r"'alpha' must be a finite number, not 1000000000000000000000000"),
    ],
)
def test_a_calibration_field_of_the_wrong_kind_is_refused(
    tmp_path: Path, kitchen: Scenario, changes: dict[str, object], message: str
) -> None:
    path = _saved(tmp_path, kitchen, **changes)
    with pytest.raises(UserError, match=rf"calibration file is damaged \({message}"):
        CalibrationFile.read(path)


def test_the_shipped_calibration_fixture_passes_every_check() -> None:
    recorded = Path(__file__).parent / "fixtures" / "kitchen-paper-20.json"
    assert CalibrationFile.read(recorded).calibration.m == 20


def test_a_calibration_for_another_alpha_is_refused(tmp_path: Path, kitchen: Scenario) -> None:
    original = _file(kitchen)
    original.check(original.provenance, tmp_path / "c.json", 0.25)
    with pytest.raises(
        UserError, match=r"calibrated for alpha = 0.25, but the run asks for alpha = 0.1"
    ):
        original.check(original.provenance, tmp_path / "c.json", 0.1)


def test_a_number_json_cannot_read_is_a_clear_error(tmp_path: Path) -> None:
    path = tmp_path / "c.json"
    path.write_text('{"version": 1, "seed": ' + "9" * 5000 + "}")
    with pytest.raises(UserError, match=r"not a calibration file .*Exceeds the limit"):
        CalibrationFile.read(path)


def _floored(record: dict[str, Any], floor: float) -> dict[str, Any]:
    """The edit of issue 28: every ground-truth score floored, and everything the checks
    recompute (non-conformity scores, q_bar, threshold) recomputed to agree."""
    from core.conformal import calibrate, sequence_nonconformity

    scores = [[max(g, floor) for g in sequence] for sequence in record["scores"]]
    nonconformity = [sequence_nonconformity(s) for s in scores]
    again = calibrate(nonconformity, record["alpha"])
    return {
        **record,
        "scores": scores,
        "nonconformity": nonconformity,
        "q_bar": again.q_bar,
        "threshold": again.threshold,
    }


def test_a_calibration_this_installation_wrote_is_signed_by_it(
    tmp_path: Path, kitchen: Scenario
) -> None:
    from core.signing import Origin, installation_key

    path = tmp_path / "calibration.json"
    _file(kitchen).save(path)
    record = json.loads(path.read_text())
    assert list(record)[-2:] == ["signer", "signature"]
    assert record["signer"] == installation_key().public
    read = CalibrationFile.read(path)
    assert read.signature.origin is Origin.THIS_INSTALLATION
    assert read.signature.describe().startswith("signed by this installation (key ")


def test_a_signed_calibration_floored_and_recomputed_is_refused(
    tmp_path: Path, kitchen: Scenario
) -> None:
    """Consistent, so every check of its content passes; but its signature no longer does,
    whether the file keeps its layout or is written back by another program."""
    from core.signing import SignatureError

    path = tmp_path / "calibration.json"
    _file(kitchen).save(path)
    edited = _floored(json.loads(path.read_text()), 0.95)
    assert edited["q_bar"] != CalibrationFile.read(path).calibration.q_bar
    path.write_text(json.dumps(edited, indent=1) + "\n")  # heracles' own layout
    with pytest.raises(SignatureError, match=r"calibration.json: the calibration file's sign"):
        CalibrationFile.read(path)
    path.write_text(json.dumps(edited))
    with pytest.raises(SignatureError, match=r"calibration.json: .* not as heracles writes one"):
        CalibrationFile.read(path)
    path.write_text(json.dumps({**_unsigned(edited), "signer": edited["signer"]}, indent=1))
    with pytest.raises(SignatureError, match=r"calibration.json: .* not as heracles writes one"):
        CalibrationFile.read(path)


def test_a_calibration_floored_and_recomputed_without_signature_reads_as_unsigned(
    tmp_path: Path, kitchen: Scenario
) -> None:
    """An unsigned file may be one from before signatures: it is read, and said to be
    unsigned, not this installation's."""
    from core.signing import Origin

    path = tmp_path / "calibration.json"
    _file(kitchen).save(path)
    path.write_text(json.dumps(_unsigned(_floored(json.loads(path.read_text()), 0.95)), indent=1))
    read = CalibrationFile.read(path)
    assert read.signature.origin is Origin.UNSIGNED and read.signature.key is None
    assert read.signature.describe().startswith("unsigned (written before heracles signed")


def test_a_calibration_signed_elsewhere_names_that_key(
    tmp_path: Path, kitchen: Scenario, monkeypatch: pytest.MonkeyPatch
) -> None:
    """A forger who signs the floored file with a key of their own is named by that key."""
    from core.signing import Origin, fingerprint, installation_key

    path = tmp_path / "calibration.json"
    monkeypatch.setenv("XDG_CONFIG_HOME", str(tmp_path / "elsewhere"))
    _file(kitchen).save(path)
    theirs = installation_key().public
    monkeypatch.setenv("XDG_CONFIG_HOME", str(tmp_path / "here"))
    read = CalibrationFile.read(path)
    assert read.signature.origin is Origin.OTHER_KEY and read.signature.key == theirs
    assert f"signed by another key, {fingerprint(theirs)}," in read.signature.describe()


def test_every_shipped_calibration_is_listed_by_its_digest_and_reads_as_shipped() -> None:
    import hashlib

    from core.calibration import SHIPPED_DIGESTS, shipped_folder
    from core.signing import Origin

    folder = shipped_folder()
    listed = {
        name: digest
        for digest, _, name in (
            line.partition("  ") for line in (folder / SHIPPED_DIGESTS).read_text().splitlines()
        )
    }
    files = sorted(folder.glob("*.json"))
    assert files and sorted(listed) == [f.name for f in files]
    for path in files:
        assert hashlib.sha256(path.read_bytes()).hexdigest() == listed[path.name]
        assert CalibrationFile.read(path).signature.origin is Origin.SHIPPED


def test_a_shipped_calibration_changed_after_installation_is_refused(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    import shutil

    from core import calibration
    from core.signing import Origin, SignatureError

    shipped = tmp_path / "calibrations"
    shutil.copytree(calibration.shipped_folder(), shipped)
    monkeypatch.setattr(calibration, "shipped_folder", lambda: shipped)
    path = shipped / "kitchen-heracles.json"
    assert CalibrationFile.read(path).signature.origin is Origin.SHIPPED
    path.write_text(json.dumps(_floored(json.loads(path.read_text()), 0.99), indent=1) + "\n")
    with pytest.raises(SignatureError, match=r"kitchen-heracles.json: this calibration ships "):
        CalibrationFile.read(path)
    dropped = shipped / "mine.json"  # put there afterwards: not shipped, just unsigned
    shutil.copy(path, dropped)
    assert CalibrationFile.read(dropped).signature.origin is Origin.UNSIGNED
