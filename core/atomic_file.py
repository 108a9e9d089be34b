"""Files written whole or not at all: every file HERACLEs writes goes through here.

The content goes to a temporary file in the target's folder (``.NAME.<random>.partial``),
which is flushed and fsynced and then renamed over the target with :func:`os.replace`; the
folder is fsynced after the rename. A reader therefore sees the old file or the new one,
never a half-written one: a kill, an error or a full disk (ENOSPC) mid-write leaves the old
file as it was, and the temporary file is removed (a ``kill -9`` can leave one behind; it is
never read). The rename replaces a symbolic link at the target, never the file it points to.

With ``exclusive=True`` the file is moved into place only if nothing is at the target yet,
not even a dangling symbolic link (it is hard-linked there, which fails on any existing
name, and so never overwrites a file that appeared while it was being written): for files
that must not replace another, such as the calibration written next to a session log.
``mode`` sets the new file's permissions exactly (whatever the umask), before anything is
written to it: ``0o600`` for a secret such as the installation's signing key.

A write that fails (a full disk, a folder one may not write to, a read-only file system) is a
:class:`core.errors.UserError` naming the file: it says what happened and that nothing was
written, not an internal error. :func:`check_folder` finds most of these before any work.
"""

from __future__ import annotations

import errno
import os
import secrets
import tempfile
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path

from core.errors import UserError
from core.terminal_text import clip

TEMPORARY_SUFFIX = ".partial"


def write_error(path: Path, error: OSError, what: str = "file") -> UserError:
    """The sentence for a failed write of ``path`` (a ``what``): why, and what to do."""
    remedy = (
        "free some space on that disk, or choose a file on another one"
        if error.errno in (errno.ENOSPC, errno.EDQUOT)
        else "choose a place you can write to"
    )
    reason = error.strerror or type(error).__name__
    return UserError(f"{clip(str(path), 300)}: cannot write the {what} ({reason}); {remedy}.")


def check_folder(path: Path, what: str) -> None:
    """Refuse, before any work, a ``path`` whose folder does not exist, is not a folder, or
    does not let a file be created in it (permissions, a read-only file system): a file is
    created there and removed at once, which is the only test that does not guess."""
    folder = path.parent
    shown = clip(str(path), 300)
    if not folder.exists():
        raise UserError(f"{shown}: the folder {folder} does not exist; create it first.")
    if not folder.is_dir():
        raise UserError(
            f"{shown}: {folder} is a file, not a folder, so the {what} cannot go in it; "
            "choose a path in a folder."
        )
    try:
        descriptor, probe = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".probe", dir=folder)
    except OSError as error:
        raise UserError(
            f"{shown}: cannot create the {what} in the folder {folder} "
            f"({error.strerror or type(error).__name__}); choose a folder you can write to."
        ) from None
    os.close(descriptor)
    os.unlink(probe)


@contextmanager
def replacing(path: Path, *, exclusive: bool = False) -> Iterator[Path]:
    """A temporary path next to ``path`` for the block to write to (by name, for libraries
    that save to a file name); when the block ends, that file is made durable and becomes
    ``path``. On any error the temporary file is removed and ``path`` is left as it was.

    Raises FileExistsError when ``exclusive`` and something is at ``path`` already; any other
    failure to write (ENOSPC, EACCES, EROFS) is a UserError naming ``path``.
    """
    temporary = path.with_name(f".{path.name}.{secrets.token_hex(6)}{TEMPORARY_SUFFIX}")
    try:
        yield temporary
        _fsync(temporary, os.O_RDONLY)
        if exclusive:
            os.link(temporary, path)
        else:
            os.replace(temporary, path)
        _fsync(path.parent, os.O_RDONLY | os.O_DIRECTORY)
    except OSError as error:
        if exclusive and isinstance(error, FileExistsError):
            raise
        raise write_error(path, error) from None
    finally:
        temporary.unlink(missing_ok=True)


def write_bytes(
    path: Path, data: bytes, *, exclusive: bool = False, mode: int | None = None
) -> None:
    """Write ``data`` to ``path`` atomically (see the module's docstring); ``mode``: the
    file's exact permissions, set before the data is written (default: as the umask says)."""
    with replacing(path, exclusive=exclusive) as temporary:
        if mode is None:
            stream = temporary.open("xb")
        else:
            flags = os.O_WRONLY | os.O_CREAT | os.O_EXCL | os.O_CLOEXEC
            stream = os.fdopen(os.open(temporary, flags, mode), "wb")
            os.fchmod(stream.fileno(), mode)  # the umask may have taken bits away
        with stream:
            stream.write(data)


def write_text(path: Path, text: str, *, exclusive: bool = False) -> None:
    """Write ``text`` to ``path`` atomically as UTF-8 (see the module's docstring)."""
    write_bytes(path, text.encode("utf-8"), exclusive=exclusive)


def _fsync(path: Path, flags: int) -> None:
    descriptor = os.open(path, flags)
    try:
        os.fsync(descriptor)
    finally:
        os.close(descriptor)
