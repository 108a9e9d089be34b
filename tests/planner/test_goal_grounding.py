"""Goal grounding: free texts to goals, with fixed scorers (no language model)."""

from __future__ import annotations

import json
import random
from collections.abc import Mapping, Sequence
from dataclasses import replace
from pathlib import Path

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from core.cache_dir import cache_root
from core.choices import HelpPolicy
from core.conformal import Calibration, calibrate
from core.errors import UserError
from core.goal_grounding.calibration import (
    GroundingCalibrationFile,
    draw_pairs,
    grounding_calibration,
)
from core.goal_grounding.candidates import (
    MAX_CANDIDATES,
    candidates_of,
    canonical_sentence,
    example_goal,
    holds_at_start,
    same_goal,
)
from core.goal_grounding.grounder import ground_text, load_grounding_template
from core.goal_grounding.mentions import mentions
from core.llm import adapter
from core.llm.backend import ScoringBackend, ScoringSession
from core.prompt.builder import PARTS, load_templates
from core.replay.recording import recording_of
from core.replay.scorer import RecordedScorer
from core.replay.verify import verify
from core.scenario.loader import load
from core.scenario.model import At, Deliver, Goal, Holding, Open, Scenario
from core.session import RunConfig, automatic_helper, build_setup, logged_run, select_mission
from core.session_log import read_session_log
from core.truth.executor import SymbolicExecutor
from core.truth.vocabulary import phrasings
from heracles_tui.cli.grounding import Terminal, ground_mission
from tests.llm.deterministic import DeterministicTestBackend
from tests.planner.replayed import WIDE, lines, relog

HELD_OUT_FILES = sorted((Path(__file__).parents[2] / "heracles_bench" / "heldout").glob("*.yaml"))
TEMPLATE = load_grounding_template()


@pytest.fixture(autouse=True)
def _own_cache(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path / "cache"))


@pytest.fixture(scope="module")
def kitchen() -> Scenario:
    return load("kitchen")


def _deliver(obj: str, to: str) -> Goal:
    return Goal(deliver=Deliver(object=obj, to=to))


def _prefers(sentence: str) -> DeterministicTestBackend:
    """A scorer that finds one canonical sentence far likelier than any other."""
    return DeterministicTestBackend({sentence: 60.0})


def _reading(scenario: Scenario, meant: Mapping[str, Goal]) -> ScoringBackend:
    """A scorer sure of the goal of every calibration text and of ``meant``'s texts."""
    pairs = {p.text: p.goal for p in draw_pairs(scenario, 3000, 100)}
    return _Reader(scenario, {**pairs, **meant}, 0, sure=True)


SURE = calibrate([0.02] * 19, 0.05)
"""q_bar = 0.02: only a candidate with g >= 0.98 is in the set."""


@pytest.mark.parametrize(
    ("text", "meant"),
    [
        ("Bring the apple over to location A", _deliver("apple", "location_A")),
        ("Could you take Coke can 2 across to location B", _deliver("coke_2", "location_B")),
        ("Get the fridge open", Goal(open=Open(container="fridge"))),
        ("Park at the shelf", Goal(at=At(location="shelf"))),
        ("Keep hold of the pen", Goal(holding=Holding(object="pen"))),
        (
            "Both Coke cans go to location A",
            Goal(all=(_deliver("coke_1", "location_A"), _deliver("coke_2", "location_A"))),
        ),
        (
            "the tin can to location B and the apple to location A, either order",
            Goal(all=(_deliver("apple", "location_A"), _deliver("tin_can", "location_B"))),
        ),
    ],
)
def test_a_fixed_text_is_grounded_to_the_goal_the_scorer_prefers(
    kitchen: Scenario, text: str, meant: Goal
) -> None:
    scorer = _prefers(canonical_sentence(kitchen, meant))
    grounding = ground_text(kitchen, text, scorer, TEMPLATE, SURE)
    assert grounding.proposed is not None and same_goal(grounding.proposed.goal, meant)
    assert grounding.members == grounding.offered


def test_an_unsure_scorer_gives_a_set_of_several_or_offers_the_best(kitchen: Scenario) -> None:
    text = "Bring the apple over to location A"
    flat = DeterministicTestBackend()
    wide = ground_text(kitchen, text, flat, TEMPLATE, Calibration(0.05, (1.0,), 1.0))
    assert wide.proposed is None and len(wide.members) == len(wide.scores.candidates) > 1
    strict = ground_text(kitchen, text, flat, TEMPLATE, calibrate([0.0] * 19, 0.05))
    assert strict.members == () and strict.offered  # nobody is at 1.0: the best are offered


@pytest.mark.parametrize(
    ("text", "named"),
    [
        ("Bring the mug over to location C", "names 'mug', 'location C', which match nothing"),
        ("Deliver Coke can 3 to location A", "names 'Coke can 3', which matches nothing"),
        ("Bring mug to sink", "names 'mug', 'sink', which match nothing"),
        ("Dance", "names 'Dance', which matches nothing"),
        ("Go there and stay there", "names none of the objects, places or containers"),
        ("", "The sub-task text is empty"),
        ("   ", "The sub-task text is empty"),
    ],
)
def test_a_text_the_scenario_cannot_ground_gets_a_sentence(
    kitchen: Scenario, text: str, named: str
) -> None:
    with pytest.raises(UserError, match=named) as refused:
        candidates_of(kitchen, text)
    if "match" in named:
        assert "its objects are Coke can 1" in refused.value.message


def test_a_text_done_at_the_start_gets_a_sentence(kitchen: Scenario) -> None:
    with pytest.raises(UserError, match="holds already at the start"):
        candidates_of(load("city"), "Wait at the depot")  # where the robot starts
    left = {c.sentence for c in candidates_of(kitchen, "Deliver the apple to the table")}
    assert left == {"Go to the table and stay there", "Pick up the apple and keep holding it"}


def test_the_example_goal_is_one_the_scenario_can_still_give(kitchen: Scenario) -> None:
    """Headless, a scenario without missions is answered with an example sub-task."""
    first = kitchen.objects[0]
    assert example_goal(kitchen) == Goal(deliver=Deliver(object=first.id, to="table"))
    assert first.location == kitchen.locations[0].id  # where it is already: passed over
    where = kitchen.model_copy(update={"objects": ()})
    goal = example_goal(where)
    assert goal is not None and goal.at is not None and not holds_at_start(where, goal)
    assert example_goal(where.model_copy(update={"locations": ()})) is None


def test_conflicting_and_overlong_texts_get_sentences(kitchen: Scenario) -> None:
    both = candidates_of(kitchen, "Deliver the apple to location A and to location B")
    assert {c.sentence for c in both} >= {
        "Deliver the apple to location A",
        "Deliver the apple to location B",
    }
    with pytest.raises(UserError, match="more than the 500"):
        mentions(kitchen, "Deliver the apple " * 40)
    depot = load(next(p for p in HELD_OUT_FILES if p.stem == "depot"))
    objects = " and ".join(o.name for o in depot.objects)
    with pytest.raises(UserError, match="more than the 4 deliveries a sub-task may group"):
        candidates_of(depot, f"Deliver {objects} to {depot.locations[0].name}")
    four = " and ".join(o.name for o in depot.objects[:4])
    places = " or ".join(loc.name for loc in depot.locations[:5])
    with pytest.raises(UserError, match=f"more than the {MAX_CANDIDATES} a text"):
        candidates_of(depot, f"Deliver {four} to {places}")


KITCHEN = load("kitchen")


@settings(max_examples=100, deadline=None)
@given(st.text(max_size=80))
def test_any_text_gives_candidates_or_a_sentence(text: str) -> None:
    try:
        found = candidates_of(KITCHEN, text)
    except UserError as error:
        assert error.message.endswith(".")
    else:
        assert found and len({c.sentence for c in found}) == len(found)


@pytest.mark.parametrize("held_out", [False, True])
@pytest.mark.parametrize("path", ["kitchen", "city", *HELD_OUT_FILES])
def test_every_drawn_text_has_its_goal_among_its_candidates(
    path: str | Path, held_out: bool
) -> None:
    scenario = load(path)
    for pair in draw_pairs(scenario, 3000, 60, phrasings(held_out=held_out)):
        found = candidates_of(scenario, pair.text)
        assert any(same_goal(c.goal, pair.goal) for c in found), pair.text


class _Reader(ScoringBackend):
    """Gives the meant goal of a known text a fixed confidence, the rest spread evenly: the
    confidence is drawn per text, so calibration and test texts are exchangeable."""

    def __init__(
        self, scenario: Scenario, meant: Mapping[str, Goal], seed: int, sure: bool = False
    ) -> None:
        """``sure``: every meant goal gets e^12 times the others' odds."""
        self._meant = {text: canonical_sentence(scenario, g) for text, g in meant.items()}
        self._seed, self._sure = seed, sure

    @property
    def model(self) -> str:
        return "test-reader"

    @property
    def load_seconds(self) -> float | None:
        return 0.0

    def load(self) -> None:
        pass

    def open_session(self, prompt: str, *, cached: bool = True) -> ScoringSession:
        text = prompt.rsplit("Request: ", 1)[1].split("\n", 1)[0]
        strength = 12.0 if self._sure else random.Random(f"{self._seed}:{text}").uniform(-3, 6)
        return _ReaderSession(self._meant.get(text, ""), strength)


class _ReaderSession(ScoringSession):
    def __init__(self, meant: str, strength: float) -> None:
        super().__init__("test-reader", "")
        self._meant, self._strength = meant, strength

    def continuation_logprobs(
        self, continuations: Sequence[str], *, suffix: str = ""
    ) -> tuple[tuple[float, ...], ...]:
        return tuple((self._strength if c.strip() == self._meant else 0.0,) for c in continuations)


@pytest.mark.parametrize("alpha", [0.05, 0.1, 0.2])
def test_the_grounding_set_covers_the_meant_goal_at_the_calibrated_rate(alpha: float) -> None:
    """Split conformal on synthetic calibrations: over exchangeable test texts, the set holds
    the meant goal at least 1 - alpha of the time, less sampling slack. The guarantee is on
    average over calibration draws (one draw of M = 100 covers within about 0.03 of it, 200
    test texts within about 0.02 more), so three draws are pooled: 0.07 is about 3 sd."""
    kitchen = KITCHEN
    covered = tested = 0
    for seed in range(3):
        pairs = draw_pairs(kitchen, 3000 + seed, 300)
        scorer = _Reader(kitchen, {p.text: p.goal for p in pairs}, seed)
        calibration_pairs, test_pairs = pairs[:100], pairs[100:]
        scores = [
            ground_text(kitchen, p.text, scorer, TEMPLATE, SURE).scores.probability_of(p.goal)
            for p in calibration_pairs
        ]
        calibration = calibrate([1.0 - s for s in scores], alpha)
        covered += sum(
            ground_text(kitchen, p.text, scorer, TEMPLATE, calibration).holds(p.goal)
            for p in test_pairs
        )
        tested += len(test_pairs)
    assert covered / tested >= 1 - alpha - 0.07


def test_the_grounding_calibration_is_cached_and_checked(kitchen: Scenario) -> None:
    pairs = draw_pairs(kitchen, 3000, 12)
    scorer = _Reader(kitchen, {p.text: p.goal for p in pairs}, 1)
    first = grounding_calibration(kitchen, scorer, TEMPLATE, m=12)
    assert len(first.pairs) == 12 and [p.text for p in first.pairs] == [p.text for p in pairs]
    assert first.calibration(0.1).m == 12
    cached = next((cache_root() / "grounding").glob("*.json"))
    again = grounding_calibration(kitchen, _Reader(kitchen, {}, 99), TEMPLATE, m=12)
    assert again == first  # read from the cache, not scored by the other reader
    cached.write_text(cached.read_text().replace('"score": ', '"score": 7', 1))
    with pytest.raises(UserError, match="not a grounding calibration"):
        GroundingCalibrationFile.read(cached)
    remade = grounding_calibration(kitchen, scorer, TEMPLATE, m=12)
    assert remade == first
    with pytest.raises(UserError, match="not a grounding seed"):
        grounding_calibration(kitchen, scorer, TEMPLATE, m=12, seed=0)


class _Typed(Terminal):
    """A terminal whose operator types the given lines, then nothing (end of input)."""

    def __init__(self, *answers: str) -> None:
        self._answers = list(answers)
        self.shown: list[str] = []

    def read(self) -> str:
        return self._answers.pop(0) + "\n" if self._answers else ""

    def write(self, text: str) -> None:
        self.shown.append(text)


def test_the_operator_confirms_rewrites_or_declines(kitchen: Scenario) -> None:
    to_a, to_b = "Bring the apple over to location A", "Bring the apple over to location B"
    meant = {to_a: _deliver("apple", "location_A"), to_b: _deliver("apple", "location_B")}
    scorer = _reading(kitchen, meant)
    mission = select_mission(kitchen, None, "F a", {"a": to_a})
    assert mission.predicates["a"].goal is None
    taken, notes = ground_mission(
        kitchen, mission, {"a"}, scorer, alpha=0.05, yes=True, terminal=_Typed()
    )
    assert taken.predicates["a"].goal == _deliver("apple", "location_A")
    assert notes[0].confirmed == "yes" and notes[0].offered == ("Deliver the apple to location A",)
    typed = _Typed("t", "Bring the mug to location A", to_b, "")
    rewritten, notes = ground_mission(
        kitchen,
        mission,
        {"a"},
        scorer,
        alpha=0.05,
        yes=False,
        terminal=typed,
    )
    assert any("'mug', which matches nothing" in line for line in typed.shown)
    assert rewritten.predicates["a"].text == "Bring the apple over to location B"
    assert rewritten.predicates["a"].goal == _deliver("apple", "location_B")
    assert notes[0].confirmed == "operator"
    with pytest.raises(UserError, match="the world cannot judge free text"):
        ground_mission(kitchen, mission, {"a"}, scorer, alpha=0.05, yes=False, terminal=_Typed("n"))
    with pytest.raises(UserError, match="Standard input ended before the goal of a"):
        ground_mission(kitchen, mission, {"a"}, scorer, alpha=0.05, yes=False, terminal=_Typed())


def test_a_scenario_predicate_without_a_goal_keeps_none_when_declined(kitchen: Scenario) -> None:
    mission = select_mission(kitchen, None, "F a", {"a": "Bring the apple over to location A"})
    kept, notes = ground_mission(
        kitchen,
        mission,
        set(),
        _prefers("Deliver the apple to location A"),
        alpha=0.05,
        yes=False,
        terminal=_Typed("n"),
    )
    assert kept.predicates["a"].goal is None and notes == ()


def test_a_log_with_a_grounded_free_text_replays_and_verifies(
    kitchen: Scenario, tmp_path: Path
) -> None:
    text = "Round up the apple and the pen at location B"
    meant = Goal(all=(_deliver("pen", "location_B"), _deliver("apple", "location_B")))
    scorer = _reading(kitchen, {text: meant})
    mission = select_mission(kitchen, None, "F a", {"a": text})
    grounded, notes = ground_mission(
        kitchen, mission, {"a"}, scorer, alpha=0.05, yes=True, terminal=_Typed()
    )
    assert grounded.predicates["a"].horizon == 2 * kitchen.horizon
    config = RunConfig(scenario=kitchen, mission=grounded, groundings=notes)
    helper = automatic_helper(HelpPolicy.ORACLE, kitchen, grounded, config.planner)
    assert helper is not None
    planning = DeterministicTestBackend()
    setup = replace(build_setup(config, planning, helper, None), calibration=WIDE)
    log = tmp_path / "run.jsonl"
    events = list(logged_run(config, setup, log, None))
    assert events[-1].to_record()["success"] is True
    recording = recording_of(read_session_log(log))
    assert recording.config.mission == grounded
    assert read_session_log(log).header["groundings"][0]["predicate"] == "a"
    for again in (RecordedScorer(recording), planning):
        assert verify(recording, again, SymbolicExecutor(kitchen)).matches
    records = lines(log)
    records[0]["groundings"][0]["goal"] = {"at": {"location": "shelf"}}
    with pytest.raises(UserError, match="goal grounding gave 'a' a goal"):
        recording_of(read_session_log(relog(tmp_path / "edited.jsonl", records)))


def test_the_grounding_template_leaves_the_planning_digest_as_it_was() -> None:
    shipped = Path(__file__).parents[2] / "scenarios" / "calibrations" / "kitchen-heracles.json"
    adapted = load_templates(adapter.shipped() / adapter.TEMPLATES)
    assert adapted.digest == json.loads(shipped.read_text())["templates"]
    assert set(load_templates().texts) == set(PARTS)  # grounding.txt lies beside, not in


def test_the_grounding_bench_counts_top1_single_sets_and_coverage(kitchen: Scenario) -> None:
    from core.seeds import GROUNDING_BENCH
    from heracles_bench import grounding
    from heracles_bench.grounding import measure

    held = draw_pairs(kitchen, GROUNDING_BENCH.default, 20, phrasings(held_out=True))
    scorer = _reading(kitchen, {p.text: p.goal for p in held})
    rows = measure(kitchen, scorer, 20, calibration_m=100)
    total = rows[-1]
    assert total.kind == "all" and total.texts == 20
    assert total.top1 == total.single == total.coverage == 1.0
    assert {r.kind for r in rows[:-1]} <= {"deliver", "group", "open", "at", "holding"}
    assert "top-1" in grounding.table(rows, scorer.model, 0.05)
