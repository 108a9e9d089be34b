"""This installation's signing key: made on first use, private to its owner, found where the
XDG base directories say; signatures bind their purpose."""

from __future__ import annotations

import stat
from pathlib import Path

import pytest

from core.errors import UserError
from core.signing import (
    KEY_FILE,
    Origin,
    Purpose,
    config_folder,
    fingerprint,
    installation_fingerprint,
    installation_key,
    installation_public_key,
    signature_of,
    verifies,
)


@pytest.fixture
def config(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> Path:
    monkeypatch.setenv("XDG_CONFIG_HOME", str(tmp_path / "config"))
    return tmp_path / "config" / "heracles"


def test_the_key_is_made_on_first_use_readable_by_its_owner_only(config: Path) -> None:
    assert installation_public_key() is None and not config.exists()  # reading makes nothing
    key = installation_key()
    path = config / KEY_FILE
    assert stat.S_IMODE(path.stat().st_mode) == 0o600
    assert stat.S_IMODE(config.stat().st_mode) == 0o700
    assert path.read_bytes().startswith(b"-----BEGIN PRIVATE KEY-----")
    assert installation_key().public == installation_public_key() == key.public
    assert installation_fingerprint() == fingerprint(key.public)
    assert len(fingerprint(key.public)) == 16
    assert [p.name for p in config.iterdir()] == [KEY_FILE]  # no temporary file left


def test_without_xdg_config_home_the_key_is_in_dot_config(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.delenv("XDG_CONFIG_HOME")
    monkeypatch.setenv("HOME", str(tmp_path))
    assert config_folder() == tmp_path / ".config" / "heracles"
    installation_key()
    assert (tmp_path / ".config" / "heracles" / KEY_FILE).is_file()


@pytest.mark.parametrize("mode", [0o644, 0o640, 0o602])
def test_a_key_others_can_read_or_change_is_refused(config: Path, mode: int) -> None:
    installation_key()
    path = config / KEY_FILE
    path.chmod(mode)
    with pytest.raises(UserError, match=rf"permissions 0{mode:o}\).* chmod 600 {path}"):
        installation_key()
    with pytest.raises(UserError, match="can be read or changed by other users"):
        installation_public_key()


def test_a_key_file_that_is_not_a_key_is_refused(config: Path) -> None:
    config.mkdir(parents=True)
    path = config / KEY_FILE
    path.write_text("not a key")
    path.chmod(0o600)
    with pytest.raises(UserError, match=r"not an unencrypted Ed25519 private key in PEM\. Move it"):
        installation_key()


def test_a_key_made_meanwhile_by_another_process_is_kept(config: Path) -> None:
    from core.signing import _create

    first = installation_key()
    _create(config / KEY_FILE)  # as a second process that found no key a moment ago would
    assert installation_key().public == first.public


def test_a_signature_binds_its_purpose_and_payload(config: Path) -> None:
    key = installation_key()
    signature = key.sign(Purpose.CALIBRATION, b"content")
    assert verifies(key.public, signature, Purpose.CALIBRATION, b"content")
    assert not verifies(key.public, signature, Purpose.LOG_LINE, b"content")
    assert not verifies(key.public, signature, Purpose.CALIBRATION, b"contenT")
    assert not verifies(key.public, "00" * 64, Purpose.CALIBRATION, b"content")
    assert not verifies("zz", signature, Purpose.CALIBRATION, b"content")


def test_whose_signature_it_is(config: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    assert signature_of(None).origin is Origin.UNSIGNED
    other = installation_key().public
    monkeypatch.setenv("XDG_CONFIG_HOME", str(config.parent.parent / "elsewhere"))
    found = signature_of(other)
    assert found.origin is Origin.OTHER_KEY and found.fingerprint == fingerprint(other)
    assert f"another key, {fingerprint(other)}, not this installation's (none yet)" in (
        found.describe()
    )
    mine = installation_key().public
    assert signature_of(mine).origin is Origin.THIS_INSTALLATION
