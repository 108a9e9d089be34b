"""bfloat16 linear layers whose weights are laid out once for oneDNN instead of at every call.

On the CPU a bfloat16 ``nn.Linear`` hands its weight to oneDNN, which reorders it into the
blocked layout its AMX and AVX-512 kernels read, on every call: for a 135M model that is
most of a decision's time (about 60 ms of matrix products per pass, whether the pass has
one token or forty). Reordering once at load, as PyTorch's own compiler does when it
freezes a model, leaves only the products. The results are the same numbers: the kernel and
its accumulation order do not change, only when the layout is made (a test checks the
scores bit for bit).
"""

from __future__ import annotations

from functools import cache

import torch
from torch import nn


class PackedLinear(nn.Module):
    """``nn.Linear`` (bfloat16, CPU) with its weight reordered for oneDNN at construction."""

    def __init__(self, linear: nn.Linear) -> None:
        super().__init__()
        self.in_features, self.out_features = linear.in_features, linear.out_features
        weight = linear.weight.detach()
        self.packed = torch.ops.mkldnn._reorder_linear_weight(weight, None)
        self.bias = None if linear.bias is None else linear.bias.detach()

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        """``x @ W.T + b``, as ``nn.Linear`` computes it."""
        product: torch.Tensor = torch.ops.mkldnn._linear_pointwise(
            x, self.packed, self.bias, "none", [], ""
        )
        return product


@cache
def available() -> bool:
    """Whether this PyTorch and this CPU can hand oneDNN packed bfloat16 weights: a build with
    oneDNN, on a CPU whose bf16 path oneDNN supports (AVX-512 or AVX-NE-CONVERT; an AVX2-only
    CPU refuses the reorder). Tried once on a tiny layer, since neither is visible otherwise."""
    if not (
        torch.backends.mkldnn.is_available()  # type: ignore[no-untyped-call]
        and hasattr(torch.ops.mkldnn, "_reorder_linear_weight")
    ):
        return False
    try:
        PackedLinear(nn.Linear(8, 8, dtype=torch.bfloat16))
    except RuntimeError:
        return False
    return True


def pack_linears(model: nn.Module) -> int:
    """Replace every ``nn.Linear`` of ``model`` (bfloat16, on the CPU) by a
    :class:`PackedLinear`; how many."""
    targets = [
        (parent, name, child)
        for parent in model.modules()
        for name, child in parent.named_children()
        if type(child) is nn.Linear
    ]
    for parent, name, child in targets:
        setattr(parent, name, PackedLinear(child))
    return len(targets)
