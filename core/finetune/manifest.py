"""The manifest written beside a trained adapter: how it was made and how well it did.

It names the base model (and its fingerprint), the data recipe with its seeds, the digest of
the templates it was trained with, the training settings, how many steps ran, the final
loss, the held-out accuracy, the wall time, the machine and the command line, so an adapter
can be judged and remade from its directory alone.
"""

from __future__ import annotations

import json
from dataclasses import asdict, dataclass, fields
from pathlib import Path
from typing import Any

from core import atomic_file
from core.errors import UserError
from core.llm.adapter import MANIFEST

VERSION = 1


@dataclass(frozen=True, slots=True)
class Manifest:
    """What ``manifest.json`` records."""

    model: str
    base_model: str
    base_fingerprint: str
    recipe: dict[str, Any]
    templates_digest: str
    settings: dict[str, Any]
    bf16_autocast: bool
    walks: int
    walks_skipped: int
    tokens: int
    steps: int
    steps_planned: int
    final_loss: float
    train_seconds: float
    wall_seconds: float
    held_out: dict[str, Any]
    command: str
    machine: str

    def write(self, directory: Path) -> None:
        """Write ``manifest.json`` into ``directory``."""
        record = {"version": VERSION, **asdict(self)}
        atomic_file.write_text(directory / MANIFEST, json.dumps(record, indent=1) + "\n")

    @classmethod
    def read(cls, directory: Path) -> Manifest:
        """The manifest in ``directory``; a missing or malformed one is a clear error."""
        path = directory / MANIFEST
        try:
            record = json.loads(path.read_text(encoding="utf-8"))
        except (OSError, ValueError) as error:
            raise UserError(f"{path}: no readable adapter manifest ({error}).") from None
        if not isinstance(record, dict) or record.get("version") != VERSION:
            raise UserError(f"{path}: not an adapter manifest of version {VERSION}.")
        names = [f.name for f in fields(cls)]
        missing = [name for name in names if name not in record]
        if missing:
            raise UserError(f"{path}: the manifest lacks {', '.join(missing)}.")
        return cls(**{name: record[name] for name in names})
