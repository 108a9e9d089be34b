"""Scores, the two scoring modes and the option checks, on the deterministic test scorer."""

import math

import pytest
from hypothesis import given
from hypothesis import strategies as st

from core.errors import UserError
from core.llm.letter_mcqa import LetterMcqa
from core.llm.option_likelihood import OptionLikelihood
from core.llm.score import Score
from core.llm.scoring_mode import softmax
from tests.llm.deterministic import DeterministicTestBackend
from tests.llm.kitchen import OPTIONS, PROMPTS

finite = st.floats(min_value=-50.0, max_value=50.0, allow_nan=False)


def _score(**changes: object) -> Score:
    fields: dict[str, object] = {
        "options": ("a", "b"),
        "probabilities": (0.25, 0.75),
        "logprobs": (-2.0, -1.0),
        "token_counts": (1, 1),
        "mode": "option_likelihood",
        "params": {},
        "model": "m",
        "seconds": 0.0,
        "tokens_forwarded": 2,
    }
    fields.update(changes)
    return Score(**fields)  # type: ignore[arg-type]


@given(st.lists(finite, min_size=1, max_size=30), st.floats(min_value=0.05, max_value=20.0))
def test_softmax_is_a_distribution_that_keeps_the_order(values: list[float], t: float) -> None:
    probabilities = softmax(values, t)
    assert math.isclose(math.fsum(probabilities), 1.0, abs_tol=1e-9)
    best = max(range(len(values)), key=values.__getitem__)
    assert probabilities[best] == max(probabilities)


@given(st.lists(finite, min_size=1, max_size=10), finite)
def test_softmax_ignores_a_common_shift(values: list[float], shift: float) -> None:
    shifted = softmax([v + shift for v in values])
    for a, b in zip(softmax(values), shifted, strict=True):
        assert math.isclose(a, b, abs_tol=1e-9)


def test_score_rejects_probabilities_that_do_not_sum_to_one() -> None:
    with pytest.raises(ValueError, match="sum to 1"):
        _score(probabilities=(0.5, 0.6))


def test_score_rejects_fields_of_different_lengths() -> None:
    with pytest.raises(ValueError, match="disagree"):
        _score(logprobs=(-1.0,))


def test_score_best_takes_the_first_of_equal_options() -> None:
    assert _score(probabilities=(0.5, 0.5)).best == 0
    assert _score().best == 1


def test_every_score_records_mode_parameters_model_and_counts() -> None:
    backend = DeterministicTestBackend()
    backend.load()
    mode = OptionLikelihood(length_normalised=True, temperature=2.0)
    score = backend.score(PROMPTS[0], OPTIONS, mode)
    assert score.mode == "option_likelihood"
    assert score.params == {"length_normalised": True, "temperature": 2.0}
    assert score.model == "deterministic-test-scorer"
    assert score.options == OPTIONS
    assert score.token_counts == tuple(len(o.split()) for o in OPTIONS)
    assert score.tokens_forwarded == sum(score.token_counts)
    assert score.to_json()["params"] == {"length_normalised": True, "temperature": 2.0}


def test_length_normalisation_divides_by_the_token_count() -> None:
    backend = DeterministicTestBackend()
    plain = backend.score(PROMPTS[0], OPTIONS)
    normalised = backend.score(PROMPTS[0], OPTIONS, OptionLikelihood(length_normalised=True))
    assert normalised.logprobs == plain.logprobs
    expected = softmax([lp / n for lp, n in zip(plain.logprobs, plain.token_counts, strict=True)])
    assert normalised.probabilities == pytest.approx(expected)


def test_a_higher_temperature_flattens_the_distribution() -> None:
    backend = DeterministicTestBackend()
    cold = backend.score(PROMPTS[0], OPTIONS, OptionLikelihood(temperature=0.5))
    hot = backend.score(PROMPTS[0], OPTIONS, OptionLikelihood(temperature=5.0))
    assert max(hot.probabilities) < max(cold.probabilities)
    assert hot.best == cold.best


def test_the_test_scorer_can_be_steered_towards_an_option() -> None:
    backend = DeterministicTestBackend(bias={"open the drawer": 20.0})
    score = backend.score(PROMPTS[1], OPTIONS)
    assert OPTIONS[score.best] == " open the drawer"
    assert score.probabilities[score.best] > 0.99


def test_letter_mode_scores_one_letter_per_option_after_the_listing() -> None:
    mode = LetterMcqa()
    listing = mode.listing(OPTIONS[:3])
    expected = "\nOptions:\nA. go to the fridge\nB. go to the drawer\nC. go to the kitchen table"
    assert listing == expected + "\nAnswer:"
    score = DeterministicTestBackend().score(PROMPTS[0], OPTIONS, mode)
    assert score.mode == "letter_mcqa"
    assert score.token_counts == (1,) * len(OPTIONS)


def test_letter_mode_refuses_more_options_than_letters() -> None:
    options = [f" option {i}" for i in range(27)]
    with pytest.raises(UserError, match="at most 26"):
        DeterministicTestBackend().score(PROMPTS[0], options, LetterMcqa())


@pytest.mark.parametrize(
    ("options", "message"),
    [([], "no options"), ([" a", "  "], "Option 2 is empty"), ([" a", " a"], "twice")],
)
def test_bad_option_lists_are_user_errors(options: list[str], message: str) -> None:
    with pytest.raises(UserError, match=message):
        DeterministicTestBackend().score(PROMPTS[0], options)


def test_a_non_positive_temperature_is_a_user_error() -> None:
    with pytest.raises(UserError, match="positive"):
        OptionLikelihood(temperature=0.0)
    with pytest.raises(UserError, match="positive"):
        LetterMcqa(temperature=-1.0)


def test_extending_a_session_equals_a_fresh_session_on_the_whole_text() -> None:
    backend = DeterministicTestBackend()
    session = backend.open_session(PROMPTS[0])
    session.extend(" go to the fridge\n")
    fresh = backend.open_session(PROMPTS[0] + " go to the fridge\n")
    assert session.text == fresh.text
    assert session.score(OPTIONS).probabilities == fresh.score(OPTIONS).probabilities
