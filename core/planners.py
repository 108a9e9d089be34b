"""The planners, and what each needs: one table, so no other module tests a planner's name.

HERACLEs (Algorithm 1) plans sub-task by sub-task with sub-task prompts, asks for help when
its prediction set is not one decision, and sets a halted or blocked sub-task aside in
Sigma_unc for the symbolic planner to propose another. KnowNo plans the whole mission with
one prompt and asks the same way, without Sigma_unc. SayCan plans the whole mission and
never asks (no calibration, no prediction sets). Each planner's "without help" variant is
the same planner with the help policy ``none`` (:class:`core.choices.HelpPolicy`).
"""

from __future__ import annotations

from collections.abc import Iterator
from dataclasses import dataclass
from typing import TYPE_CHECKING

from core.choices import PlannerName
from core.prompt.walk import Method

if TYPE_CHECKING:
    from core.events import Event
    from core.runner import Run


@dataclass(frozen=True, slots=True)
class PlannerSpec:
    """What one planner is and needs."""

    name: PlannerName
    title: str
    """How tables and the console name it."""
    subtask_prompts: bool
    """True: one prompt per sub-task of the symbolic planner (HERACLEs); False: one prompt
    for the whole mission (KnowNo, SayCan)."""
    conformal: bool
    """Whether it builds prediction sets from a calibration and asks for help."""
    replans: bool
    """Whether a halted or blocked sub-task goes to Sigma_unc and another is proposed."""

    @property
    def method(self) -> Method:
        """The prompt style its calibration and scores use."""
        return "heracles" if self.subtask_prompts else "knowno"

    def events(self, run: Run) -> Iterator[Event]:
        """The run's events under this planner."""
        return run.heracles() if self.subtask_prompts else run.whole_mission()


PLANNERS: dict[PlannerName, PlannerSpec] = {
    spec.name: spec
    for spec in (
        PlannerSpec(
            PlannerName.HERACLES, "HERACLEs", subtask_prompts=True, conformal=True, replans=True
        ),
        PlannerSpec(
            PlannerName.KNOWNO, "KnowNo", subtask_prompts=False, conformal=True, replans=False
        ),
        PlannerSpec(
            PlannerName.SAYCAN, "SayCan", subtask_prompts=False, conformal=False, replans=False
        ),
    )
}


def planner(name: str) -> PlannerSpec:
    """The planner called ``name`` (a :class:`PlannerName` or its value)."""
    return PLANNERS[PlannerName(name)]
