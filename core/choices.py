"""The choices a run is made of besides its planner: which world, who answers help requests.

One definition of each, as string enums: the command line offers their values, the run
configuration holds them, and the session log header records them (a member equals its
string, so JSON and comparisons need no conversion). The planner is named by its registered
name (:mod:`core.planners`), which the registry checks.
"""

from __future__ import annotations

from enum import StrEnum


class WorldKind(StrEnum):
    """Where decisions are carried out: the pybullet world, or the symbolic one."""

    PHYSICAL = "physical"
    SYMBOLIC = "symbolic"


class HelpPolicy(StrEnum):
    """Who answers help requests (:mod:`core.help`).

    ``operator``: a person at the console or terminal; ``oracle``: the paper's evaluation
    user, the ground truth picked from the prediction set (a halt when the set misses it);
    ``expert``: an operator who knows the answer, the ground truth picked from every
    decision (a halt only when no decision is correct); ``none``: nobody, the robot takes
    its top-scored decision.
    """

    OPERATOR = "operator"
    ORACLE = "oracle"
    EXPERT = "expert"
    NONE = "none"


DEFAULT_DISTRIBUTION = "paper"
"""The mission distribution (:mod:`core.truth.distributions`) a run and ``heracles calibrate``
calibrate on unless told otherwise: the paper's, single deliveries. ``mixed`` (every kind of
predicate) is what a mission with groups, ``at`` or ``holding`` goals should be calibrated on,
since the guarantee covers only the kinds the calibration draws hold; it is not the default
yet because the shipped adapter is unsure of those kinds, so its threshold would ask at almost
every step of every mission (docs/finetune.md, session 11)."""
