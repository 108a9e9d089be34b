"""The planner registry: every planner is described once, and nobody else tests its name."""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

from core.choices import PlannerName
from core.planners import PLANNERS, planner

ROOT = Path(__file__).parents[2]
REGISTRY = ROOT / "core" / "planners.py"


def test_every_planner_is_in_the_registry_with_what_it_needs() -> None:
    assert set(PLANNERS) == set(PlannerName)
    heracles, knowno, saycan = (planner(n) for n in ("heracles", "knowno", "saycan"))
    assert heracles.method == "heracles" and heracles.replans and heracles.conformal
    assert knowno.method == "knowno" and not knowno.replans and knowno.conformal
    assert saycan.method == "knowno" and not saycan.conformal


def test_an_unknown_planner_is_refused() -> None:
    with pytest.raises(ValueError, match="random"):
        planner("random")


def _is_planner_name(node: ast.expr) -> bool:
    if isinstance(node, ast.Constant):
        return node.value in set(PlannerName)
    return ast.unparse(node) in {f"PlannerName.{n.name}" for n in PlannerName}


def _planner_name_tests(source: str) -> list[str]:
    """Comparisons of something named like a planner with a planner's name in ``source``."""
    found = []
    for node in ast.walk(ast.parse(source)):
        if isinstance(node, ast.Compare):
            sides = [node.left, *node.comparators]
            named = [side for side in sides if not _is_planner_name(side)]
            if len(named) < len(sides) and any("planner" in ast.unparse(n).lower() for n in named):
                found.append(f"line {node.lineno}: {ast.unparse(node)}")
    return found


def test_the_check_finds_a_planner_name_test() -> None:
    assert _planner_name_tests('x = 1 if config.planner == "saycan" else 2') != []
    assert _planner_name_tests("ok = planner is PlannerName.HERACLES") != []
    assert _planner_name_tests('ok = method == "heracles"') == [], "a prompt style is no planner"


def test_no_code_outside_the_registry_tests_a_planner_name() -> None:
    sources = [
        p
        for package in ("core", "heracles_tui", "heracles_bench")
        for p in sorted((ROOT / package).rglob("*.py"))
        if p != REGISTRY
    ]
    assert sources, "the packages were found"
    hits = [
        f"{path.relative_to(ROOT)} {hit}"
        for path in sources
        for hit in _planner_name_tests(path.read_text(encoding="utf-8"))
    ]
    assert hits == []
