"""The practice mission (``heracles run kitchen --practice``): a new operator's first run,
made so that the robot really asks for help.

The kitchen's own missions name every object ("Deliver the pen to location B"), and the
default model is sure of each decision along them, so it never asks. The practice
mission's sub-tasks name none ("something to write with", "something cold from the
fridge"): the model is torn between decisions and asks, and the operator picks, halts and
confirms. The mission is kept out of ``scenarios/kitchen.yaml``: it is a mission over the
kitchen, not part of it, so the kitchen's digest, and with it the calibrations shipped for
it, stay as they are, and the run reads the kitchen's shipped calibration. Its sub-tasks
are of the kind that calibration was drawn on (single deliveries), worded as it never is.
"""

from __future__ import annotations

from core.errors import Advice, Setting, UserError
from core.scenario.model import Deliver, Goal, Mission, Predicate, Scenario

SCENARIO = "kitchen"
"""The scenario the practice mission is written for."""

NOTE = (
    "Its sub-tasks do not name their objects, so the model is unsure and the robot asks "
    "for help. When it asks, try h first (halting here would end the "
    "mission, so the box asks you to confirm; n goes back), then pick the decision the "
    "sub-task needs by its number: it need not be the first."
)
"""What the console says about a practice run (titled "Practice run"), before the robot
first asks."""


def practice_mission(scenario: Scenario) -> Mission:
    """The practice mission over ``scenario``, which must be the shipped kitchen's."""
    if scenario.name != SCENARIO:
        raise UserError(
            f"The practice mission is a mission over the {SCENARIO} scenario, not "
            f"{scenario.name!r}; practise on the {SCENARIO}.",
            [Advice(Setting.PRACTICE, SCENARIO)],
        )
    return Mission(
        id="practice",
        description=(
            "Practice; the pen to location B, then the water bottle to location A, each "
            "worded without naming its object so that the robot asks for help."
        ),
        formula="F pi2 & (!pi2 U pi1)",
        predicates={
            "pi1": Predicate(
                text="Bring something to write with to location B",
                goal=Goal(deliver=Deliver(object="pen", to="location_B")),
            ),
            "pi2": Predicate(
                text="Fetch something cold from the fridge and leave it at location A",
                goal=Goal(deliver=Deliver(object="water_bottle", to="location_A")),
            ),
        },
    )
