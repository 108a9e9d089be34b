"""A planner's prompt style, apart from the prompts, so that naming one loads nothing else."""

from __future__ import annotations

from enum import StrEnum


class PromptStyle(StrEnum):
    """How a planner's prompts cover a mission: one prompt per sub-task of the symbolic
    planner (HERACLEs), or the whole mission in one prompt (KnowNo, SayCan).

    The values are what calibration files record as their ``method``, named after the
    planner that brought each style, so that every file written so far reads as before.
    """

    SUBTASKS = "heracles"
    MISSION = "knowno"
