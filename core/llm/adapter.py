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
MAX_RANK = 4096
"""The largest LoRA rank read (the shipped adapter's is 16; past the width of the model's
projections a rank adds nothing)."""
MAX_ALPHA = 1 << 20
"""The largest LoRA alpha read; the shipped adapter's is 32."""


def _advice(directory: Path) -> str:
    return f"Copy the whole adapter directory {directory} that `heracles finetune` wrote."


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
            "`heracles finetune` wrote."
        )
    data = read_bytes(path, "adapter config", MAX_CONFIG_BYTES, _advice(directory))
    try:
        record = json.loads(data)
        config = AdapterConfig(
            rank=_whole(record, "rank"),
            alpha=_whole(record, "alpha"),
            base=str(record["base"]),
            base_fingerprint=str(record["base_fingerprint"]),
        )
    except (ValueError, KeyError, TypeError) as error:
        raise UserError(f"{path}: not an adapter config ({error}).") from None
    if not 1 <= config.rank <= MAX_RANK:
        raise UserError(
            f"{path}: 'rank' is {config.rank}, but a LoRA adapter's rank is a whole number from "
            f"1 to {MAX_RANK}; the file was edited or damaged. {_advice(directory)}"
        )
    if not 1 <= config.alpha <= MAX_ALPHA:
        raise UserError(
            f"{path}: 'alpha' is {config.alpha}, but it is a whole number from 1 to "
            f"{MAX_ALPHA}; the file was edited or damaged. {_advice(directory)}"
        )
    return config


def _whole(record: Any, key: str) -> int:
    """``record[key]`` as a whole number; true, 16.5 or "16" are not one."""
    value = record[key]
    if isinstance(value, bool) or not isinstance(value, int):
        raise ValueError(f"{key!r} is {value!r:.40}, not a whole number")
    if abs(value) >= 10**12:
        raise ValueError(f"{key!r} has {len(str(abs(value)))} digits; no adapter's has a dozen")
    return value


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
                "directory `heracles finetune` wrote."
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
    checked = [_pair(model, tensors, module_path, config.rank, path) for module_path in pairs]
    with torch.no_grad():
        for weight, a, b in checked:
            delta = (b @ a) * config.scaling
            weight.add_(delta.to(weight.dtype))


def _pair(model: Any, tensors: Any, module_path: str, rank: int, path: Path) -> tuple[Any, ...]:
    """The weight of ``module_path`` and its LoRA matrices A and B (as float32), checked to
    be there, of the shapes the weight and ``rank`` need, and finite; a UserError naming the
    file and the tensor otherwise."""
    import torch

    keys = (f"{module_path}.lora_A.weight", f"{module_path}.lora_B.weight")
    try:
        weight = model.get_submodule(module_path).weight
    except AttributeError:
        raise UserError(
            f"{path}: the adapter names {module_path}, which this model has no LoRA pair for; "
            "it was made for another architecture."
        ) from None
    missing = [key for key in keys if key not in tensors]
    if missing:
        raise UserError(
            f"{path}: the tensor {missing[0]} is missing (a LoRA pair is lora_A and lora_B); "
            "the file was damaged or made by another program. Train the adapter again with "
            "heracles finetune."
        )
    out_features, in_features = weight.shape
    wanted = {keys[0]: (rank, in_features), keys[1]: (out_features, rank)}
    found = []
    for key, shape in wanted.items():
        tensor = tensors[key]
        if tuple(tensor.shape) != shape:
            raise UserError(
                f"{path}: the tensor {key} has the shape {tuple(tensor.shape)}, but rank "
                f"{rank} on this model's {module_path} needs {shape}; the adapter was made for "
                "another model or rank, or damaged. Train one for this model with heracles "
                "finetune."
            )
        tensor = tensor.float()
        if not bool(torch.isfinite(tensor).all()):
            raise UserError(
                f"{path}: the tensor {key} holds NaN or infinite values, which would make every "
                "score NaN; the adapter is damaged (a training run that diverged). Train it "
                "again with heracles finetune."
            )
        found.append(tensor)
    return weight, found[0], found[1]
