"""The weights cache: entries list their files' sizes and digests, and a damaged entry is
rebuilt from its GGUF file with a warning instead of failing every later start."""

from __future__ import annotations

import os
import time
from pathlib import Path
from typing import Any

import pytest
import torch
from safetensors import SafetensorError

from core.llm import transformers_backend, weights_cache
from core.llm.transformers_backend import TransformersBackend
from core.llm.weights_cache import DamagedCacheWarning, damage, write_marker


def _entry(folder: Path) -> Path:
    folder.mkdir(parents=True)
    (folder / "model.safetensors").write_bytes(b"w" * 1000)
    (folder / "config.json").write_text("{}")
    write_marker(folder)
    return folder


def test_an_intact_entry_has_no_damage(tmp_path: Path) -> None:
    assert damage(_entry(tmp_path / "e")) is None


@pytest.mark.parametrize(
    ("spoil", "message"),
    [
        (lambda e: (e / "model.safetensors").write_bytes(b"w" * 10), "has 10 bytes, not the 1000"),
        (lambda e: (e / "model.safetensors").write_bytes(b"x" * 1000), "SHA-256 differs"),
        (lambda e: (e / "config.json").unlink(), "config.json is missing"),
        (lambda e: (e / "complete").write_text("{"), "marker is unreadable"),
    ],
    ids=["truncated", "overwritten", "removed", "marker"],
)
def test_a_damaged_entry_says_what_is_wrong(tmp_path: Path, spoil: Any, message: str) -> None:
    entry = _entry(tmp_path / "e")
    spoil(entry)
    problem = damage(entry)
    assert problem is not None and message in problem


def test_an_entry_from_before_the_file_list_is_taken_as_it_is(tmp_path: Path) -> None:
    entry = _entry(tmp_path / "e")
    (entry / "complete").write_text("ok\n")
    assert damage(entry) is None


class _Model:
    def eval(self) -> None:
        return None


@pytest.fixture
def loads(monkeypatch: pytest.MonkeyPatch) -> list[str]:
    """Stand-ins for reading and writing weights: record where each load read from, and
    write an entry of one weights file; a load from a spoilt entry fails as safetensors
    does."""
    where: list[str] = []

    def load(source: Path, extra: dict[str, str], device: torch.device) -> tuple[Any, Any]:
        where.append("gguf" if extra else "cache")
        if not extra and (source / "model.safetensors").read_bytes() != b"w" * 1000:
            raise SafetensorError("Error while deserializing header: invalid")
        return _Model(), object()

    def save(entry: Path, model: Any, tokenizer: Any) -> None:
        entry.mkdir(parents=True, exist_ok=True)
        (entry / "model.safetensors").write_bytes(b"w" * 1000)
        write_marker(entry)

    monkeypatch.setattr(transformers_backend, "_load_pretrained", load)
    monkeypatch.setattr(transformers_backend, "_save_entry", save)
    return where


def _start(gguf: Path, cache: Path) -> TransformersBackend:
    backend = TransformersBackend(gguf, cache_root=cache)
    backend.load()
    return backend


def test_a_truncated_entry_is_rebuilt_and_said_so(loads: list[str], tmp_path: Path) -> None:
    gguf = tmp_path / "tiny.gguf"
    gguf.write_bytes(b"GGUF" + b"\0" * 100)
    assert _start(gguf, tmp_path).origin == "gguf"
    assert _start(gguf, tmp_path).origin == "cache"
    weights = weights_cache.entry_for(gguf, tmp_path) / "model.safetensors"
    weights.write_bytes(weights.read_bytes()[:100])
    with pytest.warns(DamagedCacheWarning, match=r"has 100 bytes, not the 1000 written\); rebu"):
        assert _start(gguf, tmp_path).origin == "gguf"
    assert _start(gguf, tmp_path).origin == "cache"
    # A start that builds the entry reads it back, so every start scores the same weights.
    assert loads == ["gguf", "cache", "cache", "gguf", "cache", "cache"]


def test_an_entry_that_fails_to_load_is_rebuilt(loads: list[str], tmp_path: Path) -> None:
    gguf = tmp_path / "tiny.gguf"
    gguf.write_bytes(b"GGUF" + b"\0" * 100)
    _start(gguf, tmp_path)
    entry = weights_cache.entry_for(gguf, tmp_path)
    (entry / "model.safetensors").write_bytes(b"v" * 1000)
    (entry / "complete").write_text("ok\n")
    with pytest.warns(DamagedCacheWarning, match=r"it does not load: Error while deserializing"):
        assert _start(gguf, tmp_path).origin == "gguf"
    assert damage(entry) is None and loads == ["gguf", "cache", "cache", "gguf", "cache"]


GONE = 2**22 + 1
"""A process id above the kernel's limit (PID_MAX_LIMIT), so no process has it."""


def test_a_start_removes_staging_folders_whose_writer_is_gone(
    loads: list[str], tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    """A start killed while writing an entry leaves its staging folder (as large as the
    model); the next start removes it, and the older unnamed ones untouched for an hour,
    but not a folder a running writer is filling."""
    gguf = tmp_path / "tiny.gguf"
    gguf.write_bytes(b"GGUF" + b"\0" * 100)
    entry = weights_cache.entry_for(gguf, tmp_path)
    with monkeypatch.context() as killed:
        killed.setattr(weights_cache.os, "getpid", lambda: GONE)
        abandoned = weights_cache.new_staging(entry)
    (abandoned / "model.safetensors").write_bytes(b"w" * 1000)
    running = weights_cache.new_staging(entry)
    old, recent = (
        entry.with_name(entry.name + ".k3x_9abc"),
        entry.with_name(entry.name + ".a1b2c3d4"),
    )
    for unnamed in (old, recent):
        unnamed.mkdir()
    hours_ago = time.time() - 2 * weights_cache.UNNAMED_STAGING_AGE
    os.utime(old, (hours_ago, hours_ago))
    _start(gguf, tmp_path)
    assert sorted(p.name for p in entry.parent.iterdir()) == sorted(
        [entry.name, running.name, recent.name]
    )
