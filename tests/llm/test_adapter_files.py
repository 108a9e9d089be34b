"""An adapter's files checked at load: a config or tensors that cannot be merged are refused
with the file and the tensor named, before any weight is changed (no model is loaded)."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
import torch
from safetensors.torch import save_file

from core.errors import UserError
from core.llm import adapter

FINGERPRINT = "0123456789ab"


class _Model(torch.nn.Module):
    """A model with one projection of 3 outputs and 4 inputs, as LoRA adapts them."""

    def __init__(self) -> None:
        super().__init__()
        self.proj = torch.nn.Linear(4, 3, bias=False)


def _adapter(
    folder: Path, rank: int = 2, a: torch.Tensor | None = None, b: torch.Tensor | None = None
) -> Path:
    adapter.write_config(folder, adapter.AdapterConfig(rank, 4, "base", FINGERPRINT))
    tensors = {
        "proj.lora_A.weight": torch.ones(2, 4) if a is None else a,
        "proj.lora_B.weight": torch.ones(3, 2) if b is None else b,
    }
    save_file(tensors, str(folder / adapter.TENSORS))
    return folder / adapter.TENSORS


def test_a_well_formed_adapter_merges(tmp_path: Path) -> None:
    _adapter(tmp_path)
    model = _Model()
    before = model.proj.weight.detach().clone()
    adapter.merge(model, tmp_path, FINGERPRINT)
    assert torch.allclose(model.proj.weight - before, torch.full((3, 4), 2 * 4 / 2))


@pytest.mark.parametrize(
    ("value", "message"),
    [
        (0, "'rank' is 0, but a LoRA adapter's rank is a whole number from 1 to 4096"),
        (-3, "'rank' is -3, but"),
        (True, "'rank' is True, not a whole number"),
        (2.5, "'rank' is 2.5, not a whole number"),
        (10**400, "'rank' has 401 digits; no adapter's has a dozen"),
    ],
)
def test_a_rank_that_is_no_rank_is_refused(tmp_path: Path, value: object, message: str) -> None:
    """rank 0 divided alpha by zero: an internal error (ZeroDivisionError) at load."""
    _adapter(tmp_path)
    config = tmp_path / adapter.CONFIG
    config.write_text(json.dumps({**json.loads(config.read_text()), "rank": value}))
    with pytest.raises(UserError, match=rf"{config}: .*{message}") as raised:
        adapter.merge(_Model(), tmp_path, FINGERPRINT)
    assert len(raised.value.message) < 400


@pytest.mark.parametrize(
    ("tensors", "named", "shape"),
    [
        ({"a": torch.ones(2, 5)}, "proj.lora_A.weight", "(2, 5), but rank 2 on this model's proj "
         "needs (2, 4)"),
        ({"b": torch.ones(3, 3)}, "proj.lora_B.weight", "(3, 3), but rank 2 on this model's proj "
         "needs (3, 2)"),
        ({"a": torch.ones(8)}, "proj.lora_A.weight", "(8,), but"),
    ],
)  # fmt: skip
def test_tensors_of_the_wrong_shape_are_refused_by_name(
    tmp_path: Path, tensors: dict[str, torch.Tensor], named: str, shape: str
) -> None:
    """They made the matrix product fail: an internal error (RuntimeError) at load."""
    path = _adapter(tmp_path, **tensors)
    model = _Model()
    before = model.proj.weight.detach().clone()
    with pytest.raises(UserError) as raised:
        adapter.merge(model, tmp_path, FINGERPRINT)
    assert raised.value.message.startswith(f"{path}: the tensor {named} has the shape {shape}")
    assert torch.equal(model.proj.weight, before)


@pytest.mark.parametrize("bad", [float("nan"), float("inf")])
def test_weights_that_are_not_finite_are_refused_by_name(tmp_path: Path, bad: float) -> None:
    """They merged silently, and every score of the model became NaN."""
    b = torch.ones(3, 2)
    b[1, 1] = bad
    path = _adapter(tmp_path, b=b)
    with pytest.raises(UserError) as raised:
        adapter.merge(_Model(), tmp_path, FINGERPRINT)
    assert raised.value.message.startswith(
        f"{path}: the tensor proj.lora_B.weight holds NaN or infinite values"
    )


def test_a_pair_without_its_b_is_refused_by_name(tmp_path: Path) -> None:
    adapter.write_config(tmp_path, adapter.AdapterConfig(2, 4, "base", FINGERPRINT))
    save_file({"proj.lora_A.weight": torch.ones(2, 4)}, str(tmp_path / adapter.TENSORS))
    with pytest.raises(UserError, match=r"the tensor proj\.lora_B\.weight is missing"):
        adapter.merge(_Model(), tmp_path, FINGERPRINT)
