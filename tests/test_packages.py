"""What ships: our own top-level packages, imported from this checkout, and no test doubles.

A package installed under the same name (dash once shipped a ``benchmarks``) would take the
place of ours outside the checkout's directory, where ``heracles`` runs. Test doubles such as
the hash-based scorer live in ``tests/``, so that no shipped code can make one a default.
"""

import ast
import subprocess
import sys
import tomllib
from pathlib import Path

from tests.llm import deterministic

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


def _imported_modules(source: str) -> list[str]:
    found: list[str] = []
    for node in ast.walk(ast.parse(source)):
        if isinstance(node, ast.ImportFrom):
            found.append(node.module or "")
        elif isinstance(node, ast.Import):
            found.extend(alias.name for alias in node.names)
    return found


def test_no_test_double_ships() -> None:
    sources = [path for name in _our_packages() for path in sorted((ROOT / name).rglob("*.py"))]
    assert len(sources) > 50
    for path in sources:
        text = path.read_text()
        assert deterministic.NAME not in text, path
        imported = _imported_modules(text)
        assert not [m for m in imported if m == "tests" or m.startswith("tests.")], path
