"""The paper benchmark's runs and specification lengths, on the deterministic test scorer."""

from hypothesis import given
from hypothesis import strategies as st

from core.choices import HelpPolicy
from core.conformal import Calibration
from core.scenario.loader import load
from heracles_bench.paper import spec_length
from heracles_bench.paper.experiment import FULL, SPEC_MISSIONS, delivery_mission, reduced
from heracles_bench.paper.protocol import Bench
from heracles_bench.paper.report import banner, expert_table
from tests.llm.deterministic import DeterministicTestBackend
from tests.planner.scripted import ScriptedBackend

KITCHEN = load("kitchen")
APPLE = delivery_mission(KITCHEN, "apple", "F pi1", (("apple", "location_A"),))
TWO = delivery_mission(
    KITCHEN, "two", "F pi1 & (!pi1 U pi2)", (("apple", "location_A"), ("coke_2", "location_B"))
)


def test_with_full_sets_the_oracle_is_asked_at_every_decision_and_the_mission_succeeds() -> None:
    bench = Bench(KITCHEN, DeterministicTestBackend())
    for planner in ("heracles", "knowno"):
        outcome = bench.with_help(TWO, planner, 1.0)
        assert outcome.success
        assert outcome.help_requests == outcome.decisions > 0
        assert not outcome.set_aside
    assert bench.with_help(TWO, "heracles", 1.0).decisions == 2 * KITCHEN.horizon


def test_runs_with_help_are_memoised_per_q_bar() -> None:
    bench = Bench(KITCHEN, DeterministicTestBackend())
    first = bench.with_help(APPLE, "heracles", 1.0)
    assert bench.with_help(APPLE, "heracles", 1.0) is first
    assert bench.with_help(APPLE, "heracles", 0.0) is not first


def test_an_empty_set_halts_and_sets_the_sub_task_aside() -> None:
    outcome = Bench(KITCHEN, DeterministicTestBackend()).with_help(APPLE, "heracles", 0.0)
    assert not outcome.success
    assert outcome.set_aside and not outcome.rescued
    assert outcome.help_requests == outcome.decisions == 1


def test_with_empty_sets_the_expert_answers_every_decision_and_rescues_the_mission() -> None:
    """Where the oracle halts at the first empty set, the expert answers from every decision."""
    bench = Bench(KITCHEN, DeterministicTestBackend())
    outcome = bench.with_help(APPLE, "heracles", 0.0, HelpPolicy.EXPERT)
    assert outcome.success and outcome.rescued_by_help and not outcome.set_aside
    assert outcome.help_requests == outcome.decisions == KITCHEN.horizon
    assert bench.with_help(APPLE, "heracles", 0.0, HelpPolicy.EXPERT) is outcome
    assert not bench.with_help(APPLE, "heracles", 0.0).success


def test_without_help_nobody_is_asked() -> None:
    bench = Bench(KITCHEN, DeterministicTestBackend())
    everything = Calibration(alpha=0.1, nonconformity=(1.0,), q_bar=1.0)
    for planner, calibration in (("heracles", None), ("saycan", None), ("knowno", everything)):
        outcome = bench.without_help(TWO, planner, calibration)
        assert outcome.decisions > 0
        expected = outcome.decisions if calibration is not None else 0
        assert outcome.help_requests == expected


def test_the_medium_example_has_the_papers_length_over_robot_states() -> None:
    lengths = {}
    for difficulty, formula, deliveries in SPEC_MISSIONS:
        mission = delivery_mission(KITCHEN, difficulty, formula, deliveries)
        lengths[difficulty] = spec_length.compare(KITCHEN, difficulty, mission)
    medium = lengths["medium"]
    assert (medium.natural_length.occurrences, medium.natural_length.operators) == (2, 3)
    assert (medium.state_length.occurrences, medium.state_length.operators) == (8, 15)
    assert medium.state_level.startswith("F (at_table & F (holding_apple & F (at_location_A")
    hard = lengths["hard"]
    assert (hard.natural_length.atoms, hard.natural_length.operators) == (4, 10)
    assert hard.state_length.operators > 4 * hard.natural_length.operators


def test_without_help_an_llm_that_follows_the_ground_truth_succeeds() -> None:
    script = {
        "Deliver the apple to location A": [
            ["go to the table"],
            ["pick up the apple"],
            ["go to location A"],
            ["put down"],
        ]
    }
    outcome = Bench(KITCHEN, ScriptedBackend(script)).without_help(APPLE, "heracles", None)
    assert outcome.success
    assert (outcome.decisions, outcome.help_requests) == (KITCHEN.horizon, 0)
    bench = Bench(KITCHEN, ScriptedBackend(script), padded=False)
    finished = bench.without_help(APPLE, "heracles", None)
    assert finished.success and finished.decisions == 4


@given(st.integers(21, 200))
def test_a_reduced_run_keeps_the_papers_proportions_and_says_it_is_reduced(n: int) -> None:
    settings = reduced(n)
    counts = settings.counts
    assert sum(counts.values()) == min(n, 111)
    for difficulty, paper in FULL.counts.items():
        assert abs(counts[difficulty] - paper * min(n, 111) / 111) < 1
    assert settings.draws == FULL.draws and settings.m == FULL.m
    results = {"quick": False, "model": "m", "validation_scenarios": sum(counts.values())}
    results |= {"calibration_draws": settings.draws, "calibration_m": settings.m}
    assert banner(results).startswith("Full run" if n >= 111 else f"Reduced run ({n} of")


def test_a_figure_names_the_adapter_and_dtype_of_its_model() -> None:
    from heracles_bench.paper.plots import model_label

    adapted = "SmolLM2-135M-Instruct Q4_1 (embedded) + adapter d595c275550cd63c (bfloat16)"
    assert model_label(adapted) == "SmolLM2-135M-Instruct + adapter d595c275 (bfloat16)"
    assert model_label("SmolLM2-135M-Instruct Q4_1 (embedded) (float32)") == (
        "SmolLM2-135M-Instruct (float32)"
    )
    assert model_label("http://gpu:8000/v1 llama-3-8b") == "http://gpu:8000/v1"


def test_the_expert_table_puts_both_help_users_side_by_side() -> None:
    def row(success: float, rescued: float, method: str = "heracles") -> dict[str, object]:
        return {
            "method": method,
            "target": 0.9,
            "success": success,
            "help_mission": 0.1,
            "help_step": 0.02,
            "rescued_by_help": rescued,
            "missions": 111,
        }

    results = {"help": [row(0.903, 0.0), row(0.5, 0.0, "knowno")], "expert_help": [row(1.0, 0.097)]}
    lines = expert_table(results).splitlines()
    assert lines[2:] == [
        "| 0.90 | 90.3% | 0.0% (0.0 of 111) | 100.0% | 10.0% | 2.0% | 9.7% (10.8 of 111) |"
    ]
