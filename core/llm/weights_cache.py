"""Where dequantised GGUF weights are kept so the second start skips the dequantisation.

Loading a GGUF file makes transformers dequantise every tensor, which takes tens of seconds;
the result is saved once as safetensors (plus the tokenizer) under the user's cache directory,
``$XDG_CACHE_HOME/heracles`` or ``~/.cache/heracles``. An entry is keyed by the GGUF file's
name, size and a BLAKE2 digest of its first and last 4 MiB plus the size, so a changed file gets
a new entry without hashing gigabytes on every start. An entry counts only once its
``complete`` marker exists, which is written last.
"""

from __future__ import annotations

import hashlib
import os
from pathlib import Path

_SAMPLE = 4 * 1024 * 1024
COMPLETE_MARKER = "complete"


def cache_root() -> Path:
    """The HERACLEs cache directory (not created here)."""
    base = os.environ.get("XDG_CACHE_HOME") or str(Path.home() / ".cache")
    return Path(base) / "heracles"


def gguf_fingerprint(path: Path) -> str:
    """Short digest of a GGUF file's size, head and tail."""
    size = path.stat().st_size
    digest = hashlib.blake2b(str(size).encode(), digest_size=8)
    with path.open("rb") as handle:
        digest.update(handle.read(_SAMPLE))
        if size > _SAMPLE:
            handle.seek(max(size - _SAMPLE, _SAMPLE))
            digest.update(handle.read(_SAMPLE))
    return digest.hexdigest()


def entry_for(gguf: Path, root: Path | None = None) -> Path:
    """The cache entry directory for ``gguf`` (which may not exist yet)."""
    base = root if root is not None else cache_root()
    return base / "models" / f"{gguf.stem}-{gguf_fingerprint(gguf)}"


def is_complete(entry: Path) -> bool:
    """Whether ``entry`` holds a fully written model and tokenizer."""
    return (entry / COMPLETE_MARKER).is_file()
