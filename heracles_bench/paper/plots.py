"""The figures, as PNG files, drawn with matplotlib's Agg canvas (no display, no pyplot).

Each method's label, colour and hatch are its planner's (:func:`core.planners.look`).
"""

from __future__ import annotations

import re
from collections.abc import Mapping
from pathlib import Path
from typing import Any

from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

from core import atomic_file
from core.planners import look


def _figure() -> Figure:
    figure = Figure(figsize=(6.4, 4.4), dpi=110, layout="constrained")
    FigureCanvasAgg(figure)
    return figure


def _title(results: Mapping[str, Any], text: str, scenarios: str | None = None) -> str:
    quick = "QUICK run, a pipeline test, not a result: " if results["quick"] else ""
    counted = scenarios or f"{results['validation_scenarios']} scenarios"
    return f"{text}\n{quick}{counted}, {model_label(results['model'])}"


def model_label(model: str) -> str:
    """The model as a figure's title names it: its first word, then its adapter and dtype when
    it has them, so that figures of the pre-trained and the adapted model never look alike."""
    adapter = re.search(r"\+ adapter (\w{8})", model)
    dtype = re.search(r"\((bfloat16|float32)\)$", model)
    return (
        model.split(maxsplit=1)[0]
        + (f" + adapter {adapter[1]}" if adapter else "")
        + (f" ({dtype[1]})" if dtype else "")
    )


def success_plot(results: Mapping[str, Any], path: Path) -> Path:
    """Empirical mission success against the target 1 - alpha, with the diagonal.

    KnowNo is drawn first with large markers and HERACLEs over it with small ones, each
    nudged sideways, so that both stay visible where their success coincides.
    """
    figure = _figure()
    axes = figure.add_subplot()
    levels = sorted({row["target"] for row in results["sweep"]})
    axes.plot([levels[0], 1.0], [levels[0], 1.0], ":", color="grey", label="target (diagonal)")
    for method, size, nudge in (("knowno", 9, 0.003), ("heracles", 5, -0.003)):
        rows = sorted((r for r in results["sweep"] if r["method"] == method), key=_target)
        axes.errorbar(
            [r["target"] + nudge for r in rows],
            [r["success"] for r in rows],
            yerr=[r["success_sd"] for r in rows],
            marker="o",
            markersize=size,
            capsize=3,
            color=look(method).colour,
            label=look(method).label,
        )
    axes.set_xlabel("target mission success 1 - alpha")
    axes.set_ylabel("empirical mission success (mean over draws, ±1 sd)")
    axes.set_ylim(0.0, 1.02)
    axes.grid(alpha=0.3)
    axes.legend(loc="lower right")
    axes.set_title(_title(results, "Mission success with the oracle user"))
    _save(figure, path)
    return path


def help_plot(results: Mapping[str, Any], path: Path) -> Path:
    """Both help rates of both methods against the target 1 - alpha, one panel per rate.

    KnowNo is drawn first with large markers and HERACLEs over it with small ones, so both
    stay visible where they coincide (often at 100%); the legend sits below the panels, where
    it covers neither line.
    """
    figure = Figure(figsize=(9.6, 4.4), dpi=110, layout="constrained")
    FigureCanvasAgg(figure)
    panels = figure.subplots(1, 2, sharey=True)
    rates = (("help_mission", "missions that asked"), ("help_step", "decisions that asked"))
    for axes, (key, name) in zip(panels, rates, strict=True):
        for method, size in (("knowno", 10), ("heracles", 5)):
            rows = sorted((r for r in results["sweep"] if r["method"] == method), key=_target)
            axes.plot(
                [r["target"] for r in rows],
                [r[key] for r in rows],
                "o-",
                markersize=size,
                color=look(method).colour,
                label=look(method).label,
            )
        axes.set_title(f"help rate: {name}")
        axes.set_xlabel("target mission success 1 - alpha")
        axes.set_ylim(0.0, 1.05)
        axes.grid(alpha=0.3)
    panels[0].set_ylabel("help rate (mean over draws)")
    figure.legend(*panels[0].get_legend_handles_labels(), loc="outside lower center", ncols=2)
    figure.suptitle(_title(results, "Help with the oracle user"))
    _save(figure, path)
    return path


def accuracy_plot(results: Mapping[str, Any], path: Path) -> Path:
    """Mission success without help, grouped by difficulty, one bar per method."""
    figure = _figure()
    axes = figure.add_subplot()
    difficulties = ("easy", "medium", "hard")
    methods = list(dict.fromkeys(r["method"] for r in results["no_help"]))
    width = 0.8 / max(len(methods), 1)
    for k, method in enumerate(methods):
        cells = {
            r["difficulty"]: r["accuracy"] for r in results["no_help"] if r["method"] == method
        }
        xs = [d + (k - (len(methods) - 1) / 2) * width for d in range(len(difficulties))]
        values = [cells.get(d, 0.0) for d in difficulties]
        shown = look(method)
        bars = axes.bar(xs, values, width, color=shown.colour, hatch=shown.hatch, label=shown.label)
        axes.bar_label(bars, labels=[f"{v:.0%}" for v in values], fontsize="small")
    axes.set_xticks(range(len(difficulties)), [d.capitalize() for d in difficulties])
    axes.set_ylabel("mission success without help")
    axes.set_ylim(0.0, 1.1)
    axes.grid(alpha=0.3, axis="y")
    axes.legend(loc="upper right", fontsize="small")
    axes.set_title(_title(results, "Planning accuracy without help"))
    _save(figure, path)
    return path


def granularity_plot(results: Mapping[str, Any], path: Path) -> Path:
    """HERACLEs' two help rates for each way of cutting the same mission into predicates."""
    figure = _figure()
    axes = figure.add_subplot()
    rows = results["granularity"]
    rates = (
        ("help_mission", "missions that asked", None),
        ("help_step", "decisions that asked", "//"),
    )
    for k, (key, name, hatch) in enumerate(rates):
        xs = [i + (k - 0.5) * 0.4 for i in range(len(rows))]
        values = [r[key] for r in rows]
        bars = axes.bar(xs, values, 0.4, color=look("heracles").colour, hatch=hatch, label=name)
        axes.bar_label(bars, labels=[f"{v:.0%}" for v in values], fontsize="small")
    axes.set_xticks(range(len(rows)), [f"{r['formula']}\n({r['grouping']})" for r in rows])
    axes.set_ylabel(f"help rate at 1 - alpha = {rows[0]['target']:.2f}" if rows else "help rate")
    axes.set_ylim(0.0, 1.25)
    axes.grid(alpha=0.3, axis="y")
    axes.legend(loc="upper center", ncols=2, fontsize="small")
    missions = f"{rows[0]['missions'] if rows else 0} missions per formula"
    axes.set_title(_title(results, "Help as predicates group more deliveries", missions))
    _save(figure, path)
    return path


def draw_all(results: Mapping[str, Any], out: Path) -> list[Path]:
    """Every figure into ``out``."""
    return [
        success_plot(results, out / "success_vs_target.png"),
        help_plot(results, out / "help_vs_target.png"),
        accuracy_plot(results, out / "accuracy_no_help.png"),
        granularity_plot(results, out / "granularity.png"),
    ]


def _save(figure: Figure, path: Path) -> None:
    """Write the figure atomically, in the format its file name's suffix names."""
    with atomic_file.replacing(path) as temporary:
        figure.savefig(temporary, format=path.suffix.removeprefix("."))


def _target(row: Mapping[str, Any]) -> float:
    return float(row["target"])
