"""The robot's map in a recorded session, rebuilt by carrying the logged decisions out again.

A session log records what the planner decided and what the world answered, not the
robot's occupancy map (a map a step would make the log large). The physical world is
deterministic for a scenario and a sequence of decisions: poses are set, not simulated,
and the depth scans are rendered. So the map after each step is rebuilt by running the
logged decisions, in order, in a fresh world of the same scenario. The scenario must be the
one the log names, with the same digest, and every step must come out as logged (carried
out, or blocked); otherwise the map would not be the one the operator saw, and the rebuild
stops with a :class:`UserError` that says why.
"""

from __future__ import annotations

from collections.abc import Generator, Sequence
from pathlib import Path

from core.calibration import scenario_digest
from core.errors import UserError
from core.events import ActionBlocked, ActionExecuted, Event
from core.operation.worlds import WorldOpener, physical_world
from core.scenario.loader import load
from core.scenario.model import Scenario
from core.session_header import SessionHeader, embedded_scenario
from core.simulation.snapshot import WorldPicture
from core.world.decisions import decisions
from core.world.outcome import Blocked


def recorded_scenario(header: SessionHeader, path: Path) -> Scenario:
    """The scenario the log at ``path`` was recorded in: the one its header embeds, or, for
    a log written before headers embedded it, the shipped scenario of that name with the
    recorded digest."""
    if header.scenario_model is not None:
        return embedded_scenario(path, header)
    name = header.scenario
    try:
        scenario = load(name)
    except UserError as error:
        raise UserError(
            f"No map: the log was recorded in scenario {name!r}, which cannot be loaded "
            f"({error.message}) and is not embedded in this older log."
        ) from None
    if scenario_digest(scenario) != header.scenario_digest:
        raise UserError(
            f"No map: scenario {name!r} has changed since {path.name} was recorded (its digest "
            "differs), and this older log does not embed the original."
        )
    return scenario


def rebuilt_pictures(
    scenario: Scenario, events: Sequence[Event], open_world: WorldOpener = physical_world
) -> Generator[WorldPicture, None, None]:
    """The world's picture before the first step and after each logged step, in order."""
    options = decisions(scenario)
    with open_world(scenario) as opened:
        if opened.picture is None:
            raise UserError("No map: this world draws none.")
        yield opened.picture()
        steps = (e for e in events if isinstance(e, ActionExecuted | ActionBlocked))
        for number, step in enumerate(steps, start=1):
            outcome = opened.executor.execute(options[step.decision])
            if isinstance(outcome, Blocked) != isinstance(step, ActionBlocked):
                logged = "blocked" if isinstance(step, ActionBlocked) else "carried out"
                raise UserError(
                    f"The map stops at step {number}: the log says {step.text!r} was {logged}, "
                    "but rebuilding it came out otherwise (the world or the scenario changed)."
                )
            yield opened.picture()
