"""Where dequantised GGUF weights are kept so the second start skips the dequantisation.

Loading a GGUF file makes transformers dequantise every tensor, which takes tens of seconds;
the result is saved once as safetensors (plus the tokenizer) under the user's cache directory,
``$XDG_CACHE_HOME/heracles`` or ``~/.cache/heracles``. An entry is keyed by the GGUF file's
name, size and a BLAKE2 digest of its first and last 4 MiB plus the size, so a changed file gets
a new entry without hashing gigabytes on every start. An entry counts only once its
``complete`` marker exists, which is written last.

The marker lists every file of the entry with its size and SHA-256, so a damaged entry (a
file cut short by a full disk, overwritten or removed) is found before transformers trips
over it: :func:`damage` says what is wrong, and the back end rebuilds the entry from the GGUF
file, with a :class:`DamagedCacheWarning`. Markers written before they listed files hold
``ok``; such an entry is used as it is, and rebuilt if it fails to load.
"""

from __future__ import annotations

import hashlib
import json
from pathlib import Path

from core.cache_dir import cache_root

_SAMPLE = 4 * 1024 * 1024
_CHUNK = 1024 * 1024
COMPLETE_MARKER = "complete"


class DamagedCacheWarning(UserWarning):
    """A cache entry was damaged and has been rebuilt from its GGUF file."""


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


def write_marker(staging: Path) -> None:
    """Mark a fully written entry complete, listing each of its files' size and digest."""
    files = {
        item.name: {"size": item.stat().st_size, "sha256": _sha256(item)}
        for item in sorted(staging.iterdir())
        if item.is_file() and item.name != COMPLETE_MARKER
    }
    (staging / COMPLETE_MARKER).write_text(json.dumps({"files": files}, indent=1) + "\n")


def damage(entry: Path) -> str | None:
    """What is wrong with a complete entry, as a phrase; None when every file the marker
    lists is there with its recorded size and digest (an older ``ok`` marker lists none)."""
    marker = (entry / COMPLETE_MARKER).read_text(encoding="utf-8", errors="replace")
    if marker.strip() == "ok":
        return None
    try:
        files = json.loads(marker)["files"]
        listed = {str(name): (int(f["size"]), str(f["sha256"])) for name, f in files.items()}
    except (ValueError, TypeError, KeyError, AttributeError):
        return f"its {COMPLETE_MARKER} marker is unreadable"
    for name, (size, digest) in listed.items():
        path = entry / name
        if not path.is_file():
            return f"{name} is missing"
        if path.stat().st_size != size:
            return f"{name} has {path.stat().st_size} bytes, not the {size} written"
        if _sha256(path) != digest:
            return f"{name} has changed since it was written (its SHA-256 differs)"
    return None


def _sha256(path: Path) -> str:
    digest = hashlib.sha256()
    with path.open("rb") as handle:
        while chunk := handle.read(_CHUNK):
            digest.update(chunk)
    return digest.hexdigest()
