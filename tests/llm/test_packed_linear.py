"""Packed bfloat16 linear layers: the same products as ``nn.Linear``, bit for bit."""

from __future__ import annotations

import pytest
import torch
from torch import nn

from core.llm.packed_linear import PackedLinear, available, pack_linears

pytestmark = pytest.mark.skipif(
    not available(),
    reason="needs oneDNN's bfloat16 path (a PyTorch with oneDNN, a CPU with AVX-512)",
)


def _model() -> nn.Module:
    torch.manual_seed(0)
    return nn.Sequential(
        nn.Linear(64, 96), nn.SiLU(), nn.Sequential(nn.Linear(96, 32, bias=False))
    ).to(torch.bfloat16)


@pytest.mark.parametrize("shape", [(1, 64), (7, 64), (1, 40, 64), (2, 3, 64)])
def test_a_packed_model_computes_exactly_what_the_plain_one_does(shape: tuple[int, ...]) -> None:
    plain, packed = _model(), _model()
    assert pack_linears(packed) == 2
    assert not any(type(m) is nn.Linear for m in packed.modules())
    assert sum(isinstance(m, PackedLinear) for m in packed.modules()) == 2
    x = torch.randn(*shape).to(torch.bfloat16)
    with torch.inference_mode():
        assert torch.equal(plain(x), packed(x))
