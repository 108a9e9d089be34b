"""Reading a file the user named, as hostile input: a regular file of bounded size.

Every file a user points the program at (a scenario, a session log, a calibration, an
adapter's files, a local model's files) may be anything the path leads to: a named pipe
(FIFO), whose reading blocks until some other process writes; a device such as
``/dev/zero``, which never ends; a directory; or a sparse file that claims gigabytes. So a
file is opened without blocking (``O_NONBLOCK``, which only matters for a FIFO), checked
with ``fstat`` on the open descriptor (so the check and the read concern the same file) to
be a regular file no larger than the caller's limit, and read no further than that limit,
in case it grows meanwhile. Digests are computed in chunks, never by reading a file whole.
Every refusal is a :class:`core.errors.UserError` that names the file, what it was meant to
be, and what to do.
"""

from __future__ import annotations

import os
import stat
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import IO, Protocol

from core.errors import Advised, UserError
from core.terminal_text import clip

CHUNK = 1 << 20
"""Bytes read at a time when a file is streamed into a digest."""


class Hasher(Protocol):
    """What :func:`digest_into` feeds: a ``hashlib`` object."""

    def update(self, data: bytes, /) -> None:
        """Add ``data`` to the digest."""


def _shown(path: Path) -> str:
    """``path`` as printed in a message: escaped, and long enough to keep the file's name."""
    return clip(str(path), 300)


def _a(noun: str) -> str:
    """``noun`` with its indefinite article."""
    return f"{'an' if noun[:1] in tuple('aeiou') else 'a'} {noun}"


def _kind(mode: int) -> str | None:
    """What a file that is not a regular one is, as a noun phrase; None for a regular file."""
    if stat.S_ISREG(mode):
        return None
    if stat.S_ISDIR(mode):
        return "a directory"
    if stat.S_ISFIFO(mode):
        return "a named pipe (FIFO)"
    if stat.S_ISCHR(mode) or stat.S_ISBLK(mode):
        return "a device"
    if stat.S_ISSOCK(mode):
        return "a socket"
    return "not a regular file"


@contextmanager
def open_bounded(
    path: Path, what: str, limit: int, advice: str, *, settings: Advised = ()
) -> Iterator[IO[bytes]]:
    """``path`` opened for reading in binary, once it is known to be a regular file of at
    most ``limit`` bytes.

    ``what`` names the file in messages ("session log"); ``advice`` is the sentence that
    tells the user what to do instead ("Give the path of a log that heracles run wrote."),
    ``settings`` those it advises changing (:attr:`core.errors.UserError.advice`).
    """
    shown = _shown(path)
    try:
        descriptor = os.open(path, os.O_RDONLY | os.O_NONBLOCK | os.O_CLOEXEC)
    except FileNotFoundError:
        raise UserError(f"{shown}: there is no such {what}. {advice}", settings) from None
    except OSError as error:
        raise UserError(
            f"{shown}: cannot read the {what} ({error.strerror}). {advice}", settings
        ) from None
    try:
        status = os.fstat(descriptor)
        kind = _kind(status.st_mode)
        if kind is not None:
            raise UserError(
                f"{shown} is {kind}, not {_a(what)} (a regular file). {advice}", settings
            )
        if status.st_size > limit:
            raise UserError(_too_large(shown, what, limit))
    except BaseException:
        os.close(descriptor)
        raise
    with os.fdopen(descriptor, "rb") as stream:
        yield stream


def _too_large(shown: str, what: str, limit: int) -> str:
    return (
        f"{shown} is larger than {limit:,} bytes, the most {_a(what)} may hold; check that "
        "this is the file you meant."
    )


def read_bytes(path: Path, what: str, limit: int, advice: str, *, settings: Advised = ()) -> bytes:
    """The whole content of ``path``, refused (see :func:`open_bounded`) unless it is a
    regular file of at most ``limit`` bytes."""
    with open_bounded(path, what, limit, advice, settings=settings) as stream:
        data = stream.read(limit + 1)
    if len(data) > limit:
        raise UserError(_too_large(_shown(path), what, limit))
    return data


def digest_into(
    hasher: Hasher, path: Path, what: str, limit: int, advice: str, *, settings: Advised = ()
) -> None:
    """Feed the content of ``path`` to ``hasher`` in chunks of :data:`CHUNK` bytes, refused
    (see :func:`open_bounded`) unless it is a regular file of at most ``limit`` bytes."""
    with open_bounded(path, what, limit, advice, settings=settings) as stream:
        left = limit + 1
        while left > 0 and (chunk := stream.read(min(CHUNK, left))):
            hasher.update(chunk)
            left -= len(chunk)
    if left <= 0:
        raise UserError(_too_large(_shown(path), what, limit))


def check_regular(
    path: Path, what: str, limit: int, advice: str, *, settings: Advised = ()
) -> None:
    """Refuse ``path`` as :func:`open_bounded` would, without reading it: for files that a
    library (transformers, safetensors) reads by itself."""
    with open_bounded(path, what, limit, advice, settings=settings):
        pass
