"""Our top-level packages are the ones Python imports, from this checkout, wherever it starts.

A package installed under the same name (dash once shipped a ``benchmarks``) would take the
place of ours outside the checkout's directory, where ``heracles`` runs.
"""

import subprocess
import sys
import tomllib
from pathlib import Path

ROOT = Path(__file__).parents[1]


def _our_packages() -> list[str]:
    setup = tomllib.loads((ROOT / "pyproject.toml").read_text())["tool"]["setuptools"]
    return [pattern.rstrip("*") for pattern in setup["packages"]["find"]["include"]]


def test_the_packages_are_found() -> None:
    assert "heracles_bench" in _our_packages()


def test_no_installed_package_shadows_ours(tmp_path: Path) -> None:
    names = _our_packages()
    script = (
        "import importlib, sys\n"
        "for name in sys.argv[1:]:\n"
        "    print(importlib.import_module(name).__file__)\n"
    )
    result = subprocess.run(
        [sys.executable, "-c", script, *names],
        capture_output=True,
        text=True,
        cwd=tmp_path,
        check=False,
    )
    assert result.returncode == 0, result.stderr
    found = [Path(line).resolve() for line in result.stdout.splitlines()]
    assert found == [ROOT.resolve() / name / "__init__.py" for name in names]
