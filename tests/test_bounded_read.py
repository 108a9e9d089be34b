"""Files the user names are read bounded: FIFOs, devices and directories are refused with a
sentence, sizes are capped, digests are streamed (issue 28, item 3).

Every test that could block on a FIFO or read forever from a device has a timeout, so a
regression fails the test instead of hanging the suite.
"""

from __future__ import annotations

import hashlib
import os
import shutil
import tempfile
from pathlib import Path

import pytest
from hypothesis import given
from hypothesis import strategies as st

from core.bounded_read import digest_into, read_bytes
from core.calibration import CalibrationFile, file_digest
from core.errors import UserError
from core.llm import adapter
from core.scenario.loader import load
from core.session_log import MAX_LOG_BYTES, read_session_log

ADVICE = "Do something else."
QUICK = pytest.mark.timeout(10, method="signal")
"""A refusal must come at once; a read that blocks or never ends fails the test."""


def _fifo(tmp_path: Path, name: str) -> Path:
    path = tmp_path / name
    os.mkfifo(path)
    return path


def _sparse(path: Path, size: int) -> Path:
    with path.open("wb") as handle:
        handle.truncate(size)
    return path


@QUICK
def test_a_fifo_is_refused_without_waiting_for_a_writer(tmp_path: Path) -> None:
    fifo = _fifo(tmp_path, "pipe")
    with pytest.raises(UserError, match=r"pipe is a named pipe \(FIFO\), not a thing .*Do some"):
        read_bytes(fifo, "thing", 100, ADVICE)


@QUICK
def test_a_device_is_refused_before_any_byte_is_read() -> None:
    with pytest.raises(UserError, match=r"/dev/zero is a device, not a thing"):
        read_bytes(Path("/dev/zero"), "thing", 100, ADVICE)


def test_a_directory_is_refused_with_its_sentence(tmp_path: Path) -> None:
    with pytest.raises(UserError, match=r"is a directory, not a thing \(a regular file\)\. Do"):
        read_bytes(tmp_path, "thing", 100, ADVICE)


def test_a_missing_file_is_named_with_the_advice(tmp_path: Path) -> None:
    with pytest.raises(UserError, match=r"none: there is no such thing\. Do something else\."):
        read_bytes(tmp_path / "none", "thing", 100, ADVICE)


@QUICK
def test_a_huge_sparse_file_is_refused_by_its_size(tmp_path: Path) -> None:
    huge = _sparse(tmp_path / "huge", 20 * 1024**3)
    with pytest.raises(UserError, match=r"huge is larger than 100 bytes, the most a thing"):
        read_bytes(huge, "thing", 100, ADVICE)
    with pytest.raises(UserError, match="larger than 100 bytes"):
        digest_into(hashlib.sha256(), huge, "thing", 100, ADVICE)


@given(data=st.binary(max_size=3000), limit=st.integers(0, 3000))
def test_reads_and_digests_agree_with_the_whole_file_up_to_the_limit(
    data: bytes, limit: int
) -> None:
    folder = Path(tempfile.mkdtemp())
    try:
        path = folder / "f"
        path.write_bytes(data)
        hashed = hashlib.sha256()
        if len(data) <= limit:
            assert read_bytes(path, "thing", limit, ADVICE) == data
            digest_into(hashed, path, "thing", limit, ADVICE)
            assert hashed.hexdigest() == hashlib.sha256(data).hexdigest()
        else:
            with pytest.raises(UserError, match="larger than"):
                read_bytes(path, "thing", limit, ADVICE)
            with pytest.raises(UserError, match="larger than"):
                digest_into(hashed, path, "thing", limit, ADVICE)
    finally:
        shutil.rmtree(folder)


def test_digests_are_streamed_in_chunks(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setattr("core.bounded_read.CHUNK", 7)
    data = bytes(range(256)) * 3
    path = tmp_path / "f"
    path.write_bytes(data)
    chunks: list[int] = []

    class Recorder:
        def update(self, piece: bytes, /) -> None:
            chunks.append(len(piece))

    digest_into(Recorder(), path, "thing", len(data), ADVICE)
    assert max(chunks) == 7 and sum(chunks) == len(data)


# Each reader of a user-named file goes through it.


@QUICK
def test_a_fifo_as_a_session_log_is_refused(tmp_path: Path) -> None:
    fifo = _fifo(tmp_path, "run.jsonl")
    with pytest.raises(UserError, match=r"run\.jsonl is a named pipe \(FIFO\), not a session"):
        read_session_log(fifo)


@QUICK
def test_dev_zero_as_a_session_log_or_calibration_is_refused_at_once() -> None:
    with pytest.raises(UserError, match="is a device, not a session log"):
        read_session_log(Path("/dev/zero"))
    with pytest.raises(UserError, match="is a device, not a calibration file"):
        CalibrationFile.read(Path("/dev/zero"))


def test_a_directory_as_a_session_log_says_what_to_give(tmp_path: Path) -> None:
    with pytest.raises(UserError, match=r"is a directory, not a session log.*heracles run wrote"):
        read_session_log(tmp_path)


@QUICK
def test_a_huge_sparse_session_log_is_refused_by_its_size(tmp_path: Path) -> None:
    log = _sparse(tmp_path / "big.jsonl", MAX_LOG_BYTES + 1)
    with pytest.raises(UserError, match=f"larger than {MAX_LOG_BYTES:,} bytes.*session log"):
        read_session_log(log)


@QUICK
def test_a_fifo_as_a_calibration_file_is_refused_also_for_its_digest(tmp_path: Path) -> None:
    fifo = _fifo(tmp_path, "c.json")
    with pytest.raises(UserError, match=r"named pipe \(FIFO\), not a calibration file"):
        CalibrationFile.read(fifo)
    with pytest.raises(UserError, match=r"named pipe \(FIFO\), not a calibration file"):
        file_digest(fifo)


def _adapter_copy(tmp_path: Path) -> Path:
    copy = tmp_path / "adapter"
    shutil.copytree(adapter.shipped(), copy)
    return copy


@QUICK
def test_a_huge_sparse_adapter_is_refused_before_its_digest_is_taken(tmp_path: Path) -> None:
    directory = _adapter_copy(tmp_path)
    _sparse(directory / adapter.TENSORS, 20 * 1024**3)
    with pytest.raises(UserError, match=r"adapter\.safetensors is larger than 1,073,741,824 bytes"):
        adapter.digest(directory)


@QUICK
def test_a_fifo_in_an_adapter_is_refused(tmp_path: Path) -> None:
    directory = _adapter_copy(tmp_path)
    (directory / adapter.CONFIG).unlink()
    _fifo(directory, adapter.CONFIG)
    with pytest.raises(UserError, match=r"adapter\.json is a named pipe \(FIFO\), not an? adapt"):
        adapter.read_config(directory)
    with pytest.raises(UserError, match=r"adapter\.json is a named pipe \(FIFO\)"):
        adapter.digest(directory)


def test_the_streamed_adapter_digest_is_the_shipped_adapters_identity() -> None:
    """The digest is part of the model's name in shipped calibrations: streaming it must
    give the bytes-at-once value."""
    directory = adapter.shipped()
    files = [directory / adapter.TENSORS, directory / adapter.CONFIG]
    files.extend(sorted((directory / adapter.TEMPLATES).glob("*.txt")))
    whole = hashlib.sha256()
    for path in files:
        whole.update(path.name.encode() + b"\0" + path.read_bytes() + b"\0")
    assert adapter.digest(directory) == whole.hexdigest()


@QUICK
def test_a_fifo_in_a_model_directory_is_refused_before_transformers_opens_it(
    tmp_path: Path,
) -> None:
    from core.llm.transformers_backend import TransformersBackend

    _fifo(tmp_path, "config.json")
    with pytest.raises(UserError, match=r"config\.json is a named pipe \(FIFO\), not a model"):
        TransformersBackend(tmp_path).load()


@QUICK
def test_a_fifo_as_a_scenario_is_called_a_fifo(tmp_path: Path) -> None:
    fifo = _fifo(tmp_path, "s.yaml")
    with pytest.raises(UserError, match=r"s\.yaml is a named pipe \(FIFO\), not a scenario file"):
        load(fifo)
