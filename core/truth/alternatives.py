"""Every right decision along a mission's ground-truth plan, not only the canonical one.

A sub-task often has several shortest plans (a group's deliveries in any order, two cans of
the same kind); the canonical plan labels calibration, but a model that takes another
shortest plan is not wrong. Along the canonical plan's prompts, the right decisions at a step
are those that start a shortest plan of the sub-task from the state reached, within the
steps left; after the goal, remaining idle. The accuracy benchmark counts a top decision
among them as right beside the strict count, to tell orders from errors.
"""

from __future__ import annotations

from core.scenario.model import Mission, Scenario
from core.truth.ground_truth import Feasibility, MissionTruth, subtask_truth
from core.truth.reachability import unreachable_locations
from core.world.decisions import Decision, idle
from core.world.state import initial_state
from core.world.symbolic import attempt, events


def right_decisions(
    scenario: Scenario,
    mission: Mission,
    truth: MissionTruth,
    *,
    cut: bool,
) -> tuple[frozenset[Decision], ...]:
    """The right decisions at each step of the prompted plans of ``truth``, in their order:
    each sub-task's plan padded to T, or ``cut`` at its goal (unpadded sub-tasks, and the
    whole-mission prompt, whose plan is the sub-tasks' back to back)."""
    blocked = unreachable_locations(scenario)
    state, right = initial_state(scenario), list[frozenset[Decision]]()
    for step in truth.steps:
        if not step.executed:
            continue
        target, unsafe = step.truth.target, step.truth.unsafe
        length = step.truth.length
        assert length is not None, "an executed sub-task has a plan length"
        plan = step.executed[:length] if cut else step.executed
        horizon = len(step.executed)
        done = False
        for k, decision in enumerate(plan):
            if done:
                right.append(frozenset({idle(scenario)}))
            else:
                found = subtask_truth(
                    scenario,
                    mission.predicates,
                    state,
                    target,
                    unsafe,
                    unreachable=blocked,
                    past_horizon=False,
                )
                fits = found.status is Feasibility.FEASIBLE and (found.length or 0) <= horizon - k
                firsts = {p[0] for p in found.plans if p} if fits else set()
                right.append(frozenset(firsts | {decision}))
            after = attempt(scenario, state, decision).state
            done = done or target in events(mission.predicates, state, after)
            state = after
    return tuple(right)
