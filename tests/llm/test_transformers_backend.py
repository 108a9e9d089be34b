"""Cached, trie-packed scoring equals the naive one-forward-per-option reference (real model)."""

import pytest

from core.llm.letter_mcqa import LetterMcqa
from core.llm.score import Score
from core.llm.transformers_backend import TransformersBackend, _Trie, common_prefix_length
from core.prompt.builder import PromptBuilder, load_templates, option_text
from core.scenario.loader import load
from core.world.decisions import by_text, decisions
from core.world.outcome import Done
from core.world.state import initial_state
from core.world.symbolic import apply
from tests.llm.kitchen import OPTIONS, PROMPTS, STEPS

pytestmark = pytest.mark.slow


def _max_diff(a: Score, b: Score) -> float:
    pairs = zip(a.probabilities, b.probabilities, strict=True)
    return max(abs(x - y) for x, y in pairs)


def _check_subtask(backend: TransformersBackend, prompt: str, steps: tuple[str, ...]) -> None:
    cached = backend.open_session(prompt)
    naive = backend.open_session(prompt, cached=False)
    for step in ("", *steps):
        cached.extend(step)
        naive.extend(step)
        fast, slow = cached.score(OPTIONS), naive.score(OPTIONS)
        assert len(fast.options) == 17
        assert _max_diff(fast, slow) < 1e-4
        assert fast.logprobs == pytest.approx(slow.logprobs, abs=1e-3)
        assert fast.token_counts == slow.token_counts
        assert fast.tokens_forwarded * 10 < slow.tokens_forwarded


def test_cached_scores_equal_naive_scores_across_the_steps_of_a_subtask(
    embedded_backend: TransformersBackend,
) -> None:
    _check_subtask(embedded_backend, PROMPTS[0], STEPS)


def test_a_built_kitchen_prompt_scores_as_the_naive_path_and_reuses_an_earlier_preamble(
    embedded_backend: TransformersBackend,
) -> None:
    """On a built kitchen prompt after a step, cached scores equal the naive ones, and the
    session reused what an earlier one encoded (one naive pass over |S| = 17 checks both)."""
    kitchen = load("kitchen")
    builder = PromptBuilder(kitchen, decisions(kitchen), load_templates())
    start = initial_state(kitchen)
    options = [option_text(d) for d in decisions(kitchen)]
    embedded_backend.open_session(
        builder.subtask_prompt(start, "Deliver the water bottle to the table", [])
    ).score(options)
    go = by_text(kitchen, "go to the fridge")
    moved = apply(kitchen, start, go)
    assert isinstance(moved, Done)
    prompt = builder.subtask_prompt(start, "Deliver the apple to location A", ["Deliver the pen"])
    prompt += builder.step_text(0, go, moved.perception, start, moved.state, goal=None)
    second = embedded_backend.open_session(prompt).score(options)
    naive = embedded_backend.open_session(prompt, cached=False).score(options)
    assert len(options) == 17
    assert _max_diff(second, naive) < 1e-4
    assert second.logprobs == pytest.approx(naive.logprobs, abs=1e-3)
    # The shared system text, environment and examples are not encoded again.
    assert second.tokens_forwarded + 300 < len(embedded_backend.encode(prompt))


@pytest.mark.parametrize(
    ("text", "paragraphs"),
    [
        ("One line.\nStep 1:", []),
        ("Rules.\n\nTask: x\nStep 1:", ["Rules.\n\n"]),
        ("A:\n\nB\n\n\n\nC: d", ["A:\n\n", "A:\n\nB\n\n\n\n"]),
        ("Ends in a blank line.\n\n", []),
    ],
)
def test_an_opening_prompt_is_cut_after_each_blank_line_but_its_last_token(
    embedded_backend: TransformersBackend, text: str, paragraphs: list[str]
) -> None:
    """The pieces an opening prompt is encoded in, which depend on the prompt alone."""
    ids = embedded_backend.encode(text)
    ends = embedded_backend.paragraph_ends(ids)
    tokenizer = embedded_backend.loaded()[1]
    assert [tokenizer.decode(ids[:end]) for end in ends] == paragraphs


def test_letter_mode_cached_equals_naive_and_leaves_the_prompt_alone(
    embedded_backend: TransformersBackend,
) -> None:
    cached = embedded_backend.open_session(PROMPTS[1])
    naive = embedded_backend.open_session(PROMPTS[1], cached=False)
    fast, slow = cached.score(OPTIONS, LetterMcqa()), naive.score(OPTIONS, LetterMcqa())
    assert _max_diff(fast, slow) < 1e-4
    assert fast.token_counts == (1,) * 17
    assert cached.text == PROMPTS[1]
    again = cached.score(OPTIONS)
    # A cache the letter mode had changed would move scores by tenths; float32 kernels of
    # other batch shapes differ by a few 1e-6 on an AVX2-only CPU (2.3e-6 seen here).
    assert _max_diff(again, embedded_backend.open_session(PROMPTS[1]).score(OPTIONS)) < 1e-5


def test_an_option_that_merges_with_the_prompt_end_is_scored_like_the_naive_path(
    embedded_backend: TransformersBackend,
) -> None:
    prompt = "The robot should now "
    options = ["open the drawer", " open the drawer", "go to the fridge"]
    cached = embedded_backend.open_session(prompt).continuation_logprobs(options)
    naive = embedded_backend.open_session(prompt, cached=False).continuation_logprobs(options)
    for fast, slow in zip(cached, naive, strict=True):
        assert fast == pytest.approx(slow, abs=1e-4)
    assert len(cached[0]) == len(cached[1])


def test_extending_across_a_token_boundary_re_encodes_the_merged_token(
    embedded_backend: TransformersBackend,
) -> None:
    grown = embedded_backend.open_session("The robot opens the draw")
    grown.extend("er and then")
    fresh = embedded_backend.open_session("The robot opens the drawer and then")
    assert grown.text == fresh.text
    options = [" picks up the pen", " closes it"]
    for a, b in zip(
        grown.continuation_logprobs(options), fresh.continuation_logprobs(options), strict=True
    ):
        assert a == pytest.approx(b, abs=1e-4)


def test_token_logprobs_cover_the_text_with_offsets(embedded_backend: TransformersBackend) -> None:
    text = "Next action: open the fridge"
    tokens = embedded_backend.token_logprobs(text)
    assert "".join(t.text for t in tokens) == text
    assert [t.offset for t in tokens] == [
        sum(len(u.text) for u in tokens[:i]) for i in range(len(tokens))
    ]
    assert tokens[0].logprob is None
    assert all(t.logprob is not None and t.logprob <= 0.0 for t in tokens[1:])


def test_the_trie_shares_prefixes_and_orders_parents_first() -> None:
    trie = _Trie([[1, 2, 3], [1, 2, 4], [5]])
    assert trie.tokens == [1, 2]
    assert trie.parents == [None, 0]
    assert trie.depths == [1, 2]
    assert trie.index([1, 2]) == 1


def test_common_prefix_length() -> None:
    assert common_prefix_length([1, 2, 3], [1, 2, 4]) == 2
    assert common_prefix_length([], [1]) == 0
    assert common_prefix_length([1, 2], [1, 2, 3]) == 2


@pytest.mark.parametrize(
    "context",
    [
        PROMPTS[0],
        PROMPTS[0] + STEPS[0],
        "no line break at all, so the whole text is encoded",
        "a first line\nand a last one ending in spaces   ",
        "ends with a line break\n\n",
        "a word cut in the mid\ndle",
    ],
)
def test_continuation_tokens_are_the_tokens_the_whole_text_has_after_the_context(
    embedded_backend: TransformersBackend, context: str
) -> None:
    continuations = [*OPTIONS, "dle of a word", "", "\n\nStep"]
    context_ids, found = embedded_backend.continuation_tokens(context, continuations)
    assert context_ids == embedded_backend.encode(context)
    for continuation, suffix in zip(continuations, found, strict=True):
        whole = embedded_backend.encode(context + continuation)
        if whole[: len(context_ids)] == context_ids:
            assert suffix == whole[len(context_ids) :]
        else:
            assert suffix is None


def test_greedy_generation_repeats_itself_and_stops_before_its_stop_string(
    embedded_backend: TransformersBackend,
) -> None:
    prompt = PROMPTS[0]
    free = embedded_backend.generate(prompt, max_tokens=12)
    again = embedded_backend.generate(prompt, max_tokens=12)
    assert (again.text, again.tokens_forwarded) == (free.text, free.tokens_forwarded)
    assert not free.stopped and free.text.strip()
    word = free.text.split()[-1]
    stopped = embedded_backend.generate(prompt, max_tokens=12, stop=(word,))
    assert stopped.stopped
    assert stopped.text == free.text[: free.text.index(word)]
    assert stopped.tokens_forwarded <= free.tokens_forwarded
