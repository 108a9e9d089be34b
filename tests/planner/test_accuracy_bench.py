"""The accuracy benchmark covers every difficulty and prompt style with consistent counts."""

from benchmarks.accuracy import DIFFICULTIES, measure, table
from tests.planner.scripted import ScriptedBackend


def test_every_difficulty_and_prompt_style_is_measured_over_whole_plans() -> None:
    rows = measure(ScriptedBackend({}), missions=1, seed=5)
    assert [(r.difficulty, r.method) for r in rows] == [
        (d, m) for d in DIFFICULTIES for m in ("heracles", "knowno")
    ]
    # The scripted scorer always favours "remain idle": only HERACLEs' padding steps are
    # right, and the whole-mission plan, sub-tasks back to back, has none.
    for row in rows:
        assert row.missions == 1 and row.steps > 0
        if row.method == "heracles":
            assert row.steps % 7 == 0 and 0.0 < row.top1 < 1.0
        else:
            assert row.top1 == 0.0
    assert "| hard | whole mission (KnowNo/SayCan) | 1 |" in table(rows, "scripted")
