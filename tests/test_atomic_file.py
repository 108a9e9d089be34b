"""Files are written whole or not at all: a write that fails half way (a full disk) leaves
the old file as it was and no temporary file; an exclusive write never replaces anything."""

from __future__ import annotations

import errno
import os
import re
from collections.abc import Callable
from pathlib import Path
from typing import Any

import pytest

from core import atomic_file
from core.calibration import CalibrationFile, Provenance
from core.conformal import calibrate
from core.errors import UserError
from core.llm import adapter

FULL = OSError(errno.ENOSPC, "No space left on device")


def _full(path: Path) -> str:
    """The sentence a write that fills the disk ends in, naming the file."""
    return (
        f"{path}: cannot write the file (No space left on device); free some space on that "
        "disk, or choose a file on another one."
    )


class _FullDisk:
    """A file opened for writing on a disk that fills up: it writes half of what it is given,
    then fails as the operating system does."""

    def __init__(self, stream: Any) -> None:
        self._stream = stream

    def write(self, data: Any) -> int:
        self._stream.write(data[: len(data) // 2])
        self._stream.flush()
        raise FULL

    def __enter__(self) -> _FullDisk:
        return self

    def __exit__(self, *exc: object) -> None:
        self._stream.close()

    def __getattr__(self, name: str) -> Any:
        return getattr(self._stream, name)


@pytest.fixture
def full_disk(monkeypatch: pytest.MonkeyPatch) -> None:
    """Every file opened for writing from here on fills the disk half way through."""
    real = Path.open

    def opened(self: Path, mode: str = "r", *args: Any, **kwargs: Any) -> Any:
        stream = real(self, mode, *args, **kwargs)
        return _FullDisk(stream) if set(mode) & set("wxa") else stream

    monkeypatch.setattr(Path, "open", opened)


def _calibration(seed: int) -> CalibrationFile:
    return CalibrationFile(
        calibration=calibrate([0.1, 0.2, 0.3], 0.25),
        provenance=Provenance("heracles", "m", "option_likelihood", "t", "kitchen", "0" * 64),
        distribution="paper",
        seed=seed,
        missions=("a", "b", "c"),
        scores=((0.9,), (0.8, 0.95), (0.7,)),
    )


def _adapter_config(rank: int) -> adapter.AdapterConfig:
    return adapter.AdapterConfig(rank=rank, alpha=16, base="base", base_fingerprint="f")


WRITERS: dict[str, tuple[str, Callable[[Path, int], None]]] = {
    "calibration": ("c.json", lambda path, n: _calibration(n).save(path)),
    "adapter config": (
        adapter.CONFIG,
        lambda path, n: adapter.write_config(path.parent, _adapter_config(n)),
    ),
}


@pytest.mark.parametrize("writer", WRITERS.values(), ids=WRITERS.keys())
def test_a_write_that_fills_the_disk_leaves_the_old_file(
    tmp_path: Path, request: pytest.FixtureRequest, writer: tuple[str, Any]
) -> None:
    name, write = writer
    path = tmp_path / name
    write(path, 1)
    old = path.read_bytes()
    request.getfixturevalue("full_disk")
    with pytest.raises(UserError) as raised:
        write(path, 2)
    assert raised.value.message == _full(path)
    assert path.read_bytes() == old
    assert os.listdir(tmp_path) == [name]


def test_a_failed_rename_leaves_the_old_file_and_no_temporary(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    path = tmp_path / "results.json"
    atomic_file.write_text(path, "old")

    def fail(*_: object) -> None:
        raise FULL

    monkeypatch.setattr(os, "replace", fail)
    with pytest.raises(UserError, match=re.escape(_full(path))):
        atomic_file.write_text(path, "new")
    with (
        pytest.raises(UserError, match=re.escape(_full(path))),
        atomic_file.replacing(path) as temporary,
    ):
        temporary.write_text("written by a library, by name")
    assert path.read_text() == "old" and os.listdir(tmp_path) == ["results.json"]


def test_a_replacing_write_replaces_a_symbolic_link_not_its_target(tmp_path: Path) -> None:
    target, link = tmp_path / "target", tmp_path / "link"
    target.write_text("keep")
    link.symlink_to(target)
    atomic_file.write_text(link, "new")
    assert target.read_text() == "keep" and not link.is_symlink() and link.read_text() == "new"


@pytest.mark.parametrize("occupant", ["file", "symbolic link", "dangling symbolic link"])
def test_an_exclusive_write_replaces_nothing(tmp_path: Path, occupant: str) -> None:
    target, path = tmp_path / "target", tmp_path / "new.json"
    if occupant == "file":
        path.write_text("keep")
    else:
        path.symlink_to(target)
        if occupant == "symbolic link":
            target.write_text("keep")
    with pytest.raises(FileExistsError):
        atomic_file.write_text(path, "new", exclusive=True)
    kept = {"new.json", "target"} if occupant == "symbolic link" else {"new.json"}
    assert set(os.listdir(tmp_path)) == kept
    assert path.is_symlink() == (occupant != "file")
    assert not path.exists() or path.read_text() == "keep"


@pytest.mark.parametrize("mode", [0o600, 0o640])
def test_a_write_with_a_mode_has_exactly_that_mode_whatever_the_umask(
    tmp_path: Path, mode: int
) -> None:
    path = tmp_path / "secret"
    old = os.umask(0o077 if mode == 0o640 else 0)
    try:
        atomic_file.write_bytes(path, b"key", exclusive=True, mode=mode)
    finally:
        os.umask(old)
    assert path.stat().st_mode & 0o777 == mode and path.read_bytes() == b"key"


def test_a_folder_that_takes_no_new_file_is_refused_before_any_work(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    path = tmp_path / "run.jsonl"
    atomic_file.check_folder(path, "session log")
    assert os.listdir(tmp_path) == [], "the probe file is removed"
    (tmp_path / "file").write_text("")
    with pytest.raises(UserError, match="file is a file, not a folder, so the session log"):
        atomic_file.check_folder(tmp_path / "file" / "run.jsonl", "session log")
    with pytest.raises(UserError, match="missing does not exist; create it first"):
        atomic_file.check_folder(tmp_path / "missing" / "run.jsonl", "session log")

    def refused(*_: object, **__: object) -> None:
        raise PermissionError(errno.EACCES, "Permission denied")

    monkeypatch.setattr(atomic_file.tempfile, "mkstemp", refused)
    with pytest.raises(UserError) as raised:
        atomic_file.check_folder(path, "session log")
    assert raised.value.message == (
        f"{path}: cannot create the session log in the folder {tmp_path} (Permission denied); "
        "choose a folder you can write to."
    )
