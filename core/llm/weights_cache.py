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

An entry is written in a staging folder beside it, named after the writing process, and
renamed into place when whole. A start killed meanwhile leaves its staging folder behind,
as large as the model; every later start removes the staging folders whose writer is gone
(:func:`remove_stale_staging`).
"""

from __future__ import annotations

import hashlib
import json
import os
import re
import shutil
import tempfile
import time
from pathlib import Path

from core import atomic_file
from core.cache_dir import cache_root

_SAMPLE = 4 * 1024 * 1024
_CHUNK = 1024 * 1024
COMPLETE_MARKER = "complete"
_STAGING = re.compile(r"\.staging-(?P<pid>\d+)-[a-z0-9_]{8}\Z")
"""A staging folder's name ends so: its writer's process id, then mkdtemp's random part."""
_UNNAMED_STAGING = re.compile(r"-[0-9a-f]{16}\.[a-z0-9_]{8}\Z")
"""The staging folders of versions before staging folders named their writer."""
UNNAMED_STAGING_AGE = 3600.0
"""Seconds after which an unnamed staging folder left unchanged counts as abandoned (a
rebuild takes well under a minute)."""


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


def new_staging(entry: Path) -> Path:
    """A new empty folder beside ``entry`` to write it in, named after this process so that
    a later start can tell whether its writer still runs (OSError: the cache is not
    writable)."""
    entry.parent.mkdir(parents=True, exist_ok=True)
    prefix = f"{entry.name}.staging-{os.getpid()}-"
    return Path(tempfile.mkdtemp(prefix=prefix, dir=entry.parent))


def remove_stale_staging(models: Path) -> None:
    """Remove the staging folders in ``models`` whose writer is gone: the process it names
    has ended, or (an unnamed one) it has not changed for :data:`UNNAMED_STAGING_AGE`. A
    folder that cannot be removed is left for a later start."""
    try:
        folders = [item for item in models.iterdir() if item.is_dir() and not item.is_symlink()]
    except OSError:
        return
    for folder in folders:
        if _abandoned(folder):
            shutil.rmtree(folder, ignore_errors=True)


def _abandoned(folder: Path) -> bool:
    named = _STAGING.search(folder.name)
    if named is not None:
        return not _running(int(named["pid"]))
    if _UNNAMED_STAGING.search(folder.name) is None:
        return False
    try:
        return time.time() - folder.stat().st_mtime > UNNAMED_STAGING_AGE
    except OSError:
        return False


def _running(pid: int) -> bool:
    """Whether a process with this id exists (signal 0 checks without sending anything)."""
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        return True  # another user's process
    return True


def write_marker(staging: Path) -> None:
    """Mark a fully written entry complete, listing each of its files' size and digest."""
    files = {
        item.name: {"size": item.stat().st_size, "sha256": _sha256(item)}
        for item in sorted(staging.iterdir())
        if item.is_file() and item.name != COMPLETE_MARKER
    }
    atomic_file.write_text(staging / COMPLETE_MARKER, json.dumps({"files": files}, indent=1) + "\n")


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
