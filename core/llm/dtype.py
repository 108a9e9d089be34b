"""The number type a local model computes in, and the machine's support for bfloat16.

float32 is the reference, which the library's back ends compute in unless told otherwise.
bfloat16 halves the bytes streamed from memory for each token, which is what a decision on
the CPU waits for, and runs natively on CPUs with AMX or AVX-512 bf16 and on most GPUs; its
scores differ from float32's in the third decimal, so the dtype is part of the model's
identity (:attr:`core.llm.transformers_backend.TransformersBackend.model`) and a calibration
or log made with one never passes for the other. ``auto``, the command line's default, picks
bfloat16 where it runs natively and float32 elsewhere; the default model's calibrations ship
in both dtypes (``make calibrations``), so either way a run starts without calibrating.
"""

from __future__ import annotations

from pathlib import Path
from typing import Literal

from core.errors import Setting, UserError

Dtype = Literal["float32", "bfloat16"]
DTYPES: tuple[Dtype, ...] = ("float32", "bfloat16")
REFERENCE: Dtype = "float32"
AUTO = "auto"


def native_bf16() -> bool:
    """Whether bf16 matrix products run natively here (a CUDA GPU with bf16, or AMX/AVX-512
    bf16 on the CPU), which is when bf16 pays."""
    import torch

    if torch.cuda.is_available():
        return bool(torch.cuda.is_bf16_supported())
    try:
        flags = Path("/proc/cpuinfo").read_text(encoding="utf-8")
    except OSError:
        return False
    return "amx_bf16" in flags or "avx512_bf16" in flags


def resolved(choice: str) -> Dtype:
    """The dtype ``choice`` (a dtype's name, or ``auto``) means on this machine."""
    if choice == AUTO:
        return "bfloat16" if native_bf16() else "float32"
    for dtype in DTYPES:
        if choice == dtype:
            return dtype
    raise UserError(
        f"{choice!r} is not a dtype heracles computes in; choose {', '.join(DTYPES)} or {AUTO}.",
        [Setting.DTYPE],
    )
