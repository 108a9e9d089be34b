"""A LoRA adapter on disk: its files, its identity, and merging it into a model's weights.

An adapter directory holds ``adapter.safetensors`` (the LoRA matrices A and B of each
adapted projection, keyed by the projection's module path), ``adapter.json`` (rank,
alpha, the base model's fingerprint), ``manifest.json`` (how it was trained, see
:mod:`core.finetune`) and ``templates/`` (the prompt templates it was trained with, which
a run with this adapter must use). Its digest, a SHA-256 of the tensors, the config and the
templates, is part of the model's name, so scores, calibrations and logs made with one
adapter never pass for another's or for the base model's.

Merging adds ``alpha / r * B @ A`` to each projection's weight, after which the model runs
at the base model's speed.
"""

from __future__ import annotations

import hashlib
import json
from dataclasses import dataclass
from importlib import resources
from pathlib import Path
from typing import Any

from core import atomic_file
from core.bounded_read import digest_into, read_bytes
from core.errors import UserError

TENSORS = "adapter.safetensors"
CONFIG = "adapter.json"
MANIFEST = "manifest.json"
TEMPLATES = "templates"

MAX_TENSORS_BYTES = 1024 * 1024 * 1024
"""The largest ``adapter.safetensors`` read; the shipped one is 20 MB, and an adapter of the
embedded model is smaller than the model itself."""
MAX_CONFIG_BYTES = 1024 * 1024
"""The largest ``adapter.json`` or template read; the shipped ones are under 1 kB."""


def _advice(directory: Path) -> str:
    return f"Copy the whole adapter directory {directory} that `heracles finetune --out` wrote."


@dataclass(frozen=True, slots=True)
class AdapterConfig:
    """The adapter's shape and the base model it was trained on."""

    rank: int
    alpha: int
    base: str
    """The base model's name as the back end reports it."""
    base_fingerprint: str
    """A digest of the base model's weights file, checked before merging."""

    @property
    def scaling(self) -> float:
        """The factor LoRA's product B @ A is added with."""
        return self.alpha / self.rank


def shipped() -> Path:
    """The adapter that ships with the package (the default model's)."""
    return Path(str(resources.files("core.llm") / "adapted"))


def read_config(directory: Path) -> AdapterConfig:
    """The adapter's config; a missing or malformed one is a clear error."""
    path = directory / CONFIG
    if not path.exists():
        raise UserError(
            f"{directory} is not an adapter directory: it has no {CONFIG}. Pass the directory "
            "`heracles finetune --out` wrote."
        )
    data = read_bytes(path, "adapter config", MAX_CONFIG_BYTES, _advice(directory))
    try:
        record = json.loads(data)
        return AdapterConfig(
            rank=int(record["rank"]),
            alpha=int(record["alpha"]),
            base=str(record["base"]),
            base_fingerprint=str(record["base_fingerprint"]),
        )
    except (ValueError, KeyError, TypeError) as error:
        raise UserError(f"{path}: not an adapter config ({error}).") from None


def write_config(directory: Path, config: AdapterConfig) -> None:
    """Write ``adapter.json``."""
    record = {
        "rank": config.rank,
        "alpha": config.alpha,
        "base": config.base,
        "base_fingerprint": config.base_fingerprint,
    }
    atomic_file.write_text(directory / CONFIG, json.dumps(record, indent=1) + "\n")


def digest(directory: Path) -> str:
    """SHA-256 over the adapter's tensors, config and templates: its identity. Each file is
    streamed into the digest, so a huge one costs a refusal, not its size in memory."""
    hashed = hashlib.sha256()
    files = [(directory / TENSORS, "adapter's tensors file", MAX_TENSORS_BYTES)]
    files.append((directory / CONFIG, "adapter config", MAX_CONFIG_BYTES))
    files.extend(
        (path, "prompt template", MAX_CONFIG_BYTES)
        for path in sorted((directory / TEMPLATES).glob("*.txt"))
    )
    for path, what, limit in files:
        if not path.exists():
            raise UserError(
                f"{path}: missing from the adapter directory {directory}; copy the whole "
                "directory `heracles finetune --out` wrote."
            )
        hashed.update(path.name.encode() + b"\0")
        digest_into(hashed, path, what, limit, _advice(directory))
        hashed.update(b"\0")
    return hashed.hexdigest()


def model_name(base: str, directory: Path) -> str:
    """The name a model with this adapter is known by: the base and the adapter's digest."""
    return f"{base} + adapter {digest(directory)[:16]}"


def merge(model: Any, directory: Path, base_fingerprint: str) -> None:
    """Add the adapter's products into ``model``'s projection weights, in place.

    Refuses an adapter trained on another base model, and one whose tensors name modules
    the model does not have.
    """
    import torch
    from safetensors import SafetensorError
    from safetensors.torch import load

    config = read_config(directory)
    if config.base_fingerprint != base_fingerprint:
        raise UserError(
            f"The adapter in {directory} was trained on another base model ({config.base}, "
            f"fingerprint {config.base_fingerprint[:12]}), not this one "
            f"({base_fingerprint[:12]}); train one for this model with heracles finetune."
        )
    path = directory / TENSORS
    data = read_bytes(path, "adapter's tensors file", MAX_TENSORS_BYTES, _advice(directory))
    try:
        tensors = load(data)
    except SafetensorError as error:
        raise UserError(f"{path}: cannot read the adapter ({error}).") from None
    pairs = sorted({key.rsplit(".lora_", 1)[0] for key in tensors})
    with torch.no_grad():
        for module_path in pairs:
            try:
                module = model.get_submodule(module_path)
                a = tensors[f"{module_path}.lora_A.weight"].float()
                b = tensors[f"{module_path}.lora_B.weight"].float()
            except (AttributeError, KeyError):
                raise UserError(
                    f"{path}: the adapter names {module_path}, which this model "
                    "has no LoRA pair for; it was made for another architecture."
                ) from None
            delta = (b @ a) * config.scaling
            module.weight += delta.to(module.weight.dtype)
