"""This installation's signing key, and what a file's signature says about where it came from.

The hash chain of a session log and the consistency checks of a calibration file find a
file edited by hand, but both can be recomputed by anyone who edits it: floor every score
and recompute q_bar, or rewrite a log and its chain. A signature cannot be recomputed
without the key. So every session log and calibration this installation writes is signed
with its Ed25519 key, and every reader says which of these a file is (:class:`Origin`):
signed by this installation, signed by another key (named by its short fingerprint),
unsigned (written before files were signed, or by something else), or shipped with the
package (a calibration listed by digest in ``scenarios/calibrations/SHA256SUMS``). A file
whose signature does not verify is refused by its reader with a sentence naming it.

The key is ``$XDG_CONFIG_HOME/heracles/signing-key.pem`` (or ``~/.config/heracles/...``), an
unencrypted PKCS #8 PEM file readable by its owner only (0600), in a folder of 0700. It is
made on first use, when something is first signed, and written atomically and exclusively,
so two processes starting at once end up with the same key. Reading a file never makes a
key: without one, nothing is this installation's. A key file that others can read, or that
is not an Ed25519 key, is refused with a sentence saying what to do.

A signature covers a purpose (what kind of file, and its format) and the bytes it vouches
for, so a calibration's signature cannot pass for a log line's. Signed files carry the
signer's public key, so one signed elsewhere is still checked: it verifies under its own key
and is reported as another key's. What a signature proves, and what it does not:
``docs/reliability.md``, "Signatures".
"""

from __future__ import annotations

import hashlib
import os
import re
import stat
from dataclasses import dataclass
from enum import StrEnum
from pathlib import Path
from typing import TYPE_CHECKING

from core import atomic_file
from core.bounded_read import read_bytes
from core.errors import UserError

if TYPE_CHECKING:
    from cryptography.hazmat.primitives.asymmetric.ed25519 import Ed25519PrivateKey

KEY_FILE = "signing-key.pem"
MAX_KEY_BYTES = 4096
"""The largest key file read; an Ed25519 key in PEM is 119 bytes."""
FINGERPRINT_LENGTH = 16
"""Hex digits of a key's SHA-256 shown to name it."""
PUBLIC_HEX = re.compile(r"[0-9a-f]{64}")
SIGNATURE_HEX = re.compile(r"[0-9a-f]{128}")


class SignatureError(UserError):
    """A file whose signature is there but does not verify: refused, never passed over."""


class Purpose(StrEnum):
    """What a signature is for; part of what is signed."""

    LOG_LINE = "heracles session log line, schema version 3"
    """The chain value of a session log's line (which covers every line up to it)."""
    CALIBRATION = "heracles calibration file, version 1"
    """A calibration file's bytes without its signature."""


class Origin(StrEnum):
    """Where a file came from, as far as its signature tells."""

    THIS_INSTALLATION = "this installation"
    OTHER_KEY = "another key"
    UNSIGNED = "unsigned"
    SHIPPED = "shipped"


@dataclass(frozen=True, slots=True)
class Signature:
    """What a file's signature, already verified, says: its origin and the signer's key."""

    origin: Origin
    key: str | None = None
    """The signer's public key (hex); None when unsigned or shipped unsigned."""

    @property
    def fingerprint(self) -> str | None:
        """The signer's short fingerprint, or None."""
        return None if self.key is None else fingerprint(self.key)

    def describe(self) -> str:
        """A phrase for "FILE: ...": who signed the file and what that means."""
        if self.origin is Origin.THIS_INSTALLATION:
            return f"signed by this installation (key {self.fingerprint})"
        if self.origin is Origin.OTHER_KEY:
            return (
                f"signed by another key, {self.fingerprint}, not this installation's "
                f"({installation_fingerprint() or 'none yet'}); it is unchanged since that "
                "key's holder wrote it"
            )
        if self.origin is Origin.SHIPPED:
            return "shipped with heracles (its digest is in the package's SHA256SUMS)"
        return (
            "unsigned (written before heracles signed its files, or by something else), so "
            "changes made to it that keep it consistent cannot be detected"
        )


UNSIGNED = Signature(Origin.UNSIGNED)
"""The signature of a file that has none."""


def config_folder() -> Path:
    """``$XDG_CONFIG_HOME/heracles``, or ``~/.config/heracles`` (not created here)."""
    base = os.environ.get("XDG_CONFIG_HOME") or str(Path.home() / ".config")
    return Path(base) / "heracles"


def key_path() -> Path:
    """Where this installation's private key is kept."""
    return config_folder() / KEY_FILE


def fingerprint(public: str) -> str:
    """A public key's short name: the first hex digits of the SHA-256 of its 32 bytes."""
    return hashlib.sha256(bytes.fromhex(public)).hexdigest()[:FINGERPRINT_LENGTH]


def message(purpose: Purpose, payload: bytes) -> bytes:
    """The bytes a signature for ``purpose`` over ``payload`` signs."""
    return f"{purpose.value}\n".encode() + payload


@dataclass(frozen=True, slots=True)
class InstallationKey:
    """This installation's key pair, for signing."""

    private: Ed25519PrivateKey
    public: str
    """The public key, 64 hex digits (the 32 raw bytes)."""

    def sign(self, purpose: Purpose, payload: bytes) -> str:
        """The signature of ``payload`` for ``purpose``, 128 hex digits."""
        return self.private.sign(message(purpose, payload)).hex()


def installation_key() -> InstallationKey:
    """This installation's key, made (with its folder) on first use."""
    path = key_path()
    if not path.exists() and not path.is_symlink():
        _create(path)
    return _load(path)


def installation_public_key() -> str | None:
    """This installation's public key (hex), or None when it has none yet (none is made)."""
    path = key_path()
    if not path.exists() and not path.is_symlink():
        return None
    return _load(path).public


def installation_fingerprint() -> str | None:
    """This installation's key's short fingerprint, or None when it has none yet."""
    public = installation_public_key()
    return None if public is None else fingerprint(public)


def verifies(public: str, signature: str, purpose: Purpose, payload: bytes) -> bool:
    """Whether ``signature`` (hex) is ``public``'s (hex) signature of ``payload``."""
    from cryptography.exceptions import InvalidSignature
    from cryptography.hazmat.primitives.asymmetric.ed25519 import Ed25519PublicKey

    if PUBLIC_HEX.fullmatch(public) is None or SIGNATURE_HEX.fullmatch(signature) is None:
        return False
    try:
        key = Ed25519PublicKey.from_public_bytes(bytes.fromhex(public))
        key.verify(bytes.fromhex(signature), message(purpose, payload))
    except (InvalidSignature, ValueError):
        return False
    return True


def signature_of(signer: str | None) -> Signature:
    """The signature of a file whose signature verified under ``signer`` (None: unsigned)."""
    if signer is None:
        return UNSIGNED
    mine = installation_public_key()
    return Signature(Origin.THIS_INSTALLATION if signer == mine else Origin.OTHER_KEY, signer)


def _create(path: Path) -> None:
    """Make a new key at ``path`` unless one appears there first."""
    from cryptography.hazmat.primitives import serialization
    from cryptography.hazmat.primitives.asymmetric.ed25519 import Ed25519PrivateKey

    pem = Ed25519PrivateKey.generate().private_bytes(
        serialization.Encoding.PEM,
        serialization.PrivateFormat.PKCS8,
        serialization.NoEncryption(),
    )
    try:
        path.parent.mkdir(mode=0o700, parents=True, exist_ok=True)
        atomic_file.write_bytes(path, pem, exclusive=True, mode=0o600)
    except FileExistsError:
        pass  # another process made it meanwhile: that one is the key
    except OSError as error:
        raise UserError(
            f"{path}: cannot make this installation's signing key there ({error.strerror}); "
            "heracles signs the logs and calibrations it writes with it. Make the folder "
            "writable, or set XDG_CONFIG_HOME to a folder that is."
        ) from None


def _load(path: Path) -> InstallationKey:
    """The key in ``path``: an Ed25519 private key in PEM that only its owner can read."""
    from cryptography.hazmat.primitives import serialization
    from cryptography.hazmat.primitives.asymmetric.ed25519 import Ed25519PrivateKey

    advice = (
        "Move it away and heracles makes a new key on next use (files signed with the old "
        "one are then reported as signed by another key)."
    )
    data = read_bytes(path, "signing key", MAX_KEY_BYTES, advice)
    mode = path.stat().st_mode
    if mode & (stat.S_IRWXG | stat.S_IRWXO):
        raise UserError(
            f"{path}: this installation's signing key can be read or changed by other users "
            f"(permissions {stat.S_IMODE(mode):04o}), so anyone of them could sign files as "
            f"this installation. Run chmod 600 {path}, or move it away for a new key."
        )
    try:
        private = serialization.load_pem_private_key(data, password=None)
    except (ValueError, TypeError):
        private = None
    if not isinstance(private, Ed25519PrivateKey):
        raise UserError(f"{path}: not an unencrypted Ed25519 private key in PEM. {advice}")
    public = private.public_key().public_bytes(
        serialization.Encoding.Raw, serialization.PublicFormat.Raw
    )
    return InstallationKey(private, public.hex())
