"""The planning core must stay UI-free: importing any ``core`` module never loads textual."""

import pkgutil
import subprocess
import sys

import core


def _core_modules() -> list[str]:
    found = (info.name for info in pkgutil.walk_packages(core.__path__, prefix="core."))
    return ["core", *sorted(found)]


def test_core_modules_are_found() -> None:
    assert "core.ltl.ast" in _core_modules()


def test_no_core_module_loads_textual() -> None:
    modules = _core_modules()
    script = (
        "import importlib, sys\n"
        f"for name in {modules!r}:\n"
        "    importlib.import_module(name)\n"
        "    assert 'textual' not in sys.modules, name\n"
        "    assert not any(m.startswith('heracles_tui') for m in sys.modules), name\n"
    )
    result = subprocess.run(
        [sys.executable, "-c", script], capture_output=True, text=True, check=False
    )
    assert result.returncode == 0, result.stderr
