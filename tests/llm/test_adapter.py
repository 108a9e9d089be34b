"""Training an adapter, writing it, loading it: the loss falls, scores change, identity moves.

These run real (tiny) training on the embedded model: a few walks, a few steps.
"""

from __future__ import annotations

import copy
from dataclasses import replace
from pathlib import Path

import pytest
import torch

from core.errors import UserError
from core.finetune import train
from core.finetune.data import Walk, training_walks
from core.finetune.groundings import training_groundings
from core.finetune.manifest import Manifest
from core.finetune.pipeline import write_adapter
from core.finetune.recipe import Recipe
from core.finetune.recipe import templates as recipe_templates
from core.goal_grounding.grounder import load_grounding_template
from core.llm import adapter
from core.llm.choice import EMBEDDED_BASE, backend_for
from core.llm.transformers_backend import TransformersBackend
from core.prompt.builder import load_templates

pytestmark = pytest.mark.slow

TEMPLATES = adapter.shipped() / adapter.TEMPLATES


@pytest.fixture(scope="module")
def sequences(embedded_backend: TransformersBackend) -> list[train.TokenWalk]:
    _, tokenizer = embedded_backend.loaded()
    walks = training_walks(Recipe(walks=3, rooms=2), load_templates(TEMPLATES))
    encoded = [train.encode(tokenizer, w) for w in walks]
    assert all(e is not None for e in encoded), "decision spans fall on token boundaries"
    return [e for e in encoded if e is not None]


def test_a_groundings_labels_are_the_tokens_the_grounder_scores(
    embedded_backend: TransformersBackend,
) -> None:
    _, tokenizer = embedded_backend.loaded()
    template = load_grounding_template(recipe_templates())
    made = training_groundings(Recipe(walks=1, rooms=2, groundings=8), template)
    for grounding in made:
        encoded = train.encode(tokenizer, grounding)
        assert encoded is not None, grounding.text
        ((start, end),) = grounding.targets
        _, (tokens,) = embedded_backend.continuation_tokens(
            grounding.text[:start], [grounding.text[start:end]]
        )
        assert [encoded.ids[position] for position, _ in encoded.targets] == tokens


@pytest.fixture(scope="module")
def walk() -> Walk:
    (one,) = training_walks(Recipe(walks=1, rooms=1), load_templates(TEMPLATES))
    return one


def test_the_labels_are_the_tokens_the_scorer_scores(
    embedded_backend: TransformersBackend, walk: Walk
) -> None:
    _, tokenizer = embedded_backend.loaded()
    encoded = train.encode(tokenizer, walk)
    assert encoded is not None
    labelled = [encoded.ids[position] for position, _ in encoded.targets]
    expected: list[int] = []
    for start, end in walk.targets:
        _, (tokens,) = embedded_backend.continuation_tokens(
            walk.text[:start], [walk.text[start:end]]
        )
        assert tokens is not None
        expected += tokens
    assert labelled == expected


def test_the_first_decision_weighs_more_and_equal_weights_give_the_library_loss(
    embedded_backend: TransformersBackend, walk: Walk
) -> None:
    model, tokenizer = embedded_backend.loaded()
    plain, weighted = train.encode(tokenizer, walk), train.encode(tokenizer, walk, 4.0)
    assert plain is not None and weighted is not None
    _, (first,) = embedded_backend.continuation_tokens(
        walk.text[: walk.targets[0][0]], [walk.text[slice(*walk.targets[0])]]
    )
    assert first is not None and len(walk.targets) > 1
    weights = [w for _, w in weighted.targets]
    assert weights == [4.0] * len(first) + [1.0] * (len(weights) - len(first))
    labels = [-100] * len(plain.ids)
    for position, _ in plain.targets:
        labels[position] = plain.ids[position]
    with torch.no_grad():
        library = model(input_ids=torch.tensor([plain.ids]), labels=torch.tensor([labels])).loss
        ours = train.walk_loss(model, plain)
        heavier = train.walk_loss(model, weighted)
    assert abs(float(ours) - float(library)) < 1e-4
    assert abs(float(heavier) - float(ours)) > 1e-4


def _fresh(backend: TransformersBackend) -> object:
    model, _ = backend.loaded()
    return copy.deepcopy(model)


def test_the_loss_falls_and_a_resumed_run_ends_where_an_unbroken_one_does(
    embedded_backend: TransformersBackend, sequences: list[train.TokenWalk], tmp_path: Path
) -> None:
    torch.set_num_threads(1)
    # The shortest walk, four times: the steps' cost grows with its tokens, and four steps
    # leave three to resume after the broken run's first.
    data = [min(sequences, key=lambda s: len(s.ids))] * 4
    settings = train.Settings(learning_rate=2e-3, warmup=1, checkpoint_every=2, seed=3)
    seen: list[float] = []
    whole, result = train.train(
        _fresh(embedded_backend),
        data,
        settings,
        tmp_path / "a",
        progress=lambda p: seen.append(p.loss),
    )
    assert result.steps == 4 and seen[-1] < seen[0]
    broken = replace(settings, minutes=1e-6)
    _, first = train.train(_fresh(embedded_backend), data, broken, tmp_path / "b")
    assert first.steps == 1
    resumed, _ = train.train(_fresh(embedded_backend), data, settings, tmp_path / "b", resume=True)
    from peft import get_peft_model_state_dict

    a, b = get_peft_model_state_dict(whole), get_peft_model_state_dict(resumed)
    assert all(torch.allclose(a[k], b[k], atol=1e-5) for k in a)
    with pytest.raises(UserError, match="other data or settings"):
        train.train(_fresh(embedded_backend), data[:3], settings, tmp_path / "b", resume=True)


def test_a_written_adapter_loads_changes_scores_and_names_itself(
    embedded_backend: TransformersBackend, sequences: list[train.TokenWalk], tmp_path: Path
) -> None:
    torch.set_num_threads(1)
    settings = train.Settings(learning_rate=2e-3, warmup=1, checkpoint_every=100)
    peft_model, _ = train.train(_fresh(embedded_backend), sequences, settings, tmp_path)
    write_adapter(tmp_path, peft_model, embedded_backend, settings, TEMPLATES)
    adapted = backend_for(str(tmp_path), threads=1, dtype="float32")
    assert isinstance(adapted, TransformersBackend)
    assert adapted.templates == tmp_path / adapter.TEMPLATES
    assert adapted.model != embedded_backend.model and "adapter" in adapted.model
    adapted.load()
    prompt = "Task: Deliver the pen to location A.\nStep 1:"
    options = [" go to the drawer", " remain idle"]
    before = embedded_backend.score(prompt, options).logprobs
    after = adapted.score(prompt, options).logprobs
    assert max(abs(x - y) for x, y in zip(before, after, strict=True)) > 1e-3
    from peft import get_peft_model, get_peft_model_state_dict, set_peft_model_state_dict

    # The trained model's forward runs under training's autocast; compare with a float32
    # LoRA model holding the same matrices.
    reference = get_peft_model(_fresh(embedded_backend), train.lora_config(settings, 30))
    set_peft_model_state_dict(reference, get_peft_model_state_dict(peft_model))
    ids = torch.tensor([embedded_backend.encode(prompt)])
    with torch.no_grad():
        merged = adapted.loaded()[0](input_ids=ids).logits
        unmerged = reference(input_ids=ids).logits
    assert torch.allclose(merged, unmerged, atol=1e-3), "merging matches the LoRA forward"


def test_an_adapter_for_another_base_model_is_refused(tmp_path: Path) -> None:
    adapter.write_config(tmp_path, adapter.AdapterConfig(16, 32, "other", "0123456789ab"))
    (tmp_path / adapter.TENSORS).write_bytes(b"")
    with pytest.raises(UserError, match="another base model"):
        adapter.merge(torch.nn.Linear(2, 2), tmp_path, "fedcba987654")


def test_the_manifest_round_trips(tmp_path: Path) -> None:
    manifest = Manifest(
        model="m",
        base_model="b",
        base_fingerprint="f",
        recipe={"walks": 3},
        templates_digest="t",
        settings={"rank": 16},
        bf16_autocast=True,
        walks=3,
        walks_skipped=0,
        tokens=900,
        steps=3,
        steps_planned=3,
        final_loss=0.5,
        train_seconds=1.0,
        wall_seconds=2.0,
        held_out={"top1": 1.0},
        command="heracles finetune",
        machine="x86_64, 2 cores",
    )
    manifest.write(tmp_path)
    assert Manifest.read(tmp_path) == manifest
    (tmp_path / adapter.MANIFEST).write_text('{"version": 1}')
    with pytest.raises(UserError, match="lacks"):
        Manifest.read(tmp_path)


def test_the_adapted_and_the_base_model_never_share_an_identity() -> None:
    from core.help import NoHelp
    from core.llm.cached_backend import score_key
    from core.scenario.loader import load
    from core.session import RunConfig, build_setup, prompt_builder, provenance, session_header

    adapted, base = backend_for(None), backend_for(EMBEDDED_BASE)
    assert adapted.model != base.model
    assert score_key(adapted.model, "m", {}, "p", ["o"]) != score_key(
        base.model, "m", {}, "p", ["o"]
    )
    kitchen = load("kitchen")
    config = RunConfig(scenario=kitchen, mission=kitchen.missions[0])
    headers = []
    for scorer in (adapted, base):
        setup = build_setup(config, scorer, NoHelp(), None)
        digest = prompt_builder(config, scorer).digest
        assert provenance(config, scorer, digest).model == scorer.model
        headers.append(session_header(config, setup, None))
    assert headers[0].model != headers[1].model
    assert headers[0].templates != headers[1].templates
