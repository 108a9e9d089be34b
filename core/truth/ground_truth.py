"""Ground-truth plans: the shortest decision sequences that complete a sub-task.

A sub-task is a pair (pi_next, Sigma_unsafe) from the symbolic planner. Its ground truth,
in a given symbolic state, is every shortest sequence of decisions whose last step makes
pi_next's goal become true while no step makes a goal in Sigma_unsafe become true, found by
breadth-first search over symbolic states. "go to" decisions the true map blocks are never
used. Plans are padded with "remain idle" to the horizon T; the canonical plan is the first
in decision order. These label calibration data and grade the LLM's plans; more than one
shortest plan is the paper's "multiple feasible plans" case.

For a whole mission, :func:`mission_truth` strings sub-task ground truths together along
the symbolic planner's choices, as Algorithm 1 would with an LLM that is never wrong.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass
from enum import StrEnum
from functools import cache

from core.errors import UserError
from core.ltl.dfa import build_dfa
from core.ltl.parser import parse
from core.ltl.planner import SymbolicPlanner
from core.scenario.model import (
    At,
    Condition,
    Deliver,
    Holding,
    Mission,
    Open,
    Predicate,
    Scenario,
    Skill,
)
from core.truth.reachability import blocked_reason, unreachable_locations
from core.world.decisions import Decision, decisions, idle
from core.world.goals import holds
from core.world.outcome import Done
from core.world.state import SymbolicState, initial_state
from core.world.symbolic import apply, events

DEFAULT_SEARCH_LIMIT = 10_000
"""States a sub-task search may visit past the horizon before it stops deciding feasibility
(a few seconds; the kitchen's whole state space is far larger, the city's is smaller)."""


class Feasibility(StrEnum):
    """Whether a sub-task can be completed from a state, and within the horizon."""

    FEASIBLE = "feasible"
    """Completed within the horizon T; ``plans`` holds every shortest plan, padded to T."""
    BEYOND_HORIZON = "beyond_horizon"
    """Possible, but the shortest plan needs more than T decisions."""
    INFEASIBLE = "infeasible"
    """No sequence of decisions completes it (e.g. its object cannot be reached)."""
    UNDECIDED = "undecided"
    """Not completed within T; the search stopped before deciding whether it can be at all."""


@dataclass(frozen=True, slots=True)
class SubTaskTruth:
    """The ground truth of one sub-task in one state."""

    target: str
    unsafe: frozenset[str]
    status: Feasibility
    length: int | None
    """Decisions in a shortest plan, without padding; None when none was found."""
    plans: tuple[tuple[Decision, ...], ...]
    """Every shortest plan, canonical first; padded to T when feasible."""

    @property
    def canonical(self) -> tuple[Decision, ...]:
        """The first shortest plan in decision order (empty when there is none)."""
        return self.plans[0] if self.plans else ()

    @property
    def unique(self) -> bool:
        """Whether exactly one shortest plan exists."""
        return len(self.plans) == 1

    def describe(self) -> str:
        """A sentence on the status, for reports and logs."""
        match self.status:
            case Feasibility.FEASIBLE:
                plans = "1 shortest plan" if self.unique else f"{len(self.plans)} shortest plans"
                return f"{self.target} takes {self.length} decisions ({plans})."
            case Feasibility.BEYOND_HORIZON:
                return f"{self.target} needs {self.length} decisions, more than the horizon."
            case Feasibility.INFEASIBLE:
                return f"{self.target} cannot be completed from this state."
            case Feasibility.UNDECIDED:
                return f"{self.target} cannot be completed within the horizon."


def subtask_truth(
    scenario: Scenario,
    predicates: Mapping[str, Predicate],
    state: SymbolicState,
    target: str,
    unsafe: frozenset[str] = frozenset(),
    *,
    unreachable: frozenset[str] = frozenset(),
    search_limit: int = DEFAULT_SEARCH_LIMIT,
    past_horizon: bool = True,
) -> SubTaskTruth:
    """Every shortest plan completing ``target`` from ``state`` without touching ``unsafe``.

    ``unreachable`` are the locations the true map blocks (see
    :func:`core.truth.reachability.unreachable_locations`). The horizon is the target's own
    (:meth:`Scenario.horizon_of`). Past it the search goes on, up to ``search_limit`` states,
    only to tell "longer than T" from "impossible"; with ``past_horizon=False`` it stops at
    T and reports anything longer as undecided.

    The search first uses only the decisions that touch the goal's objects, places and
    containers (a step on anything else can only lengthen a plan), deepening on a lower
    bound of the decisions left, which keeps a grouped goal of several deliveries
    tractable; when that finds no plan within the horizon, none exists within it, and the
    search over every decision decides what lies past it (with ``past_horizon=False`` nothing
    is searched past it: a grouped goal's horizon of 28 made that search the slowest part of
    drawing calibration missions). A property test checks the two against an unpruned search.
    """
    predicate = predicates.get(target)
    goal = None if predicate is None else predicate.goal
    if predicate is None or goal is None:
        raise UserError(
            f"The predicate {target!r} has no machine-checkable goal, so it has no ground "
            "truth; give it a goal (deliver, open, at or holding) in the scenario file."
        )
    if any(_cut_off(scenario, c, state, unreachable) for c in goal.conditions):
        return SubTaskTruth(target, unsafe, Feasibility.INFEASIBLE, None, ())
    usable = [d for d in decisions(scenario) if blocked_reason(scenario, d, unreachable) is None]
    search = _Search(scenario, predicates, state, target, unsafe, scenario.horizon_of(predicate))
    touching = _touching(scenario, goal.conditions, state)
    focused = [d for d in usable if (d.skill, d.argument) in touching]
    found = search.within_horizon(focused, lambda s: _lower_bound(scenario, goal.conditions, s))
    if found is not None:
        return found
    if not past_horizon:
        return SubTaskTruth(target, unsafe, Feasibility.UNDECIDED, None, ())
    return search.run(usable, search_limit, past_horizon)


_Target = tuple[Skill, str | None]
"""A decision by its skill and argument."""


def _touching(
    scenario: Scenario, conditions: tuple[Condition, ...], state: SymbolicState
) -> frozenset[_Target]:
    """The decisions on the objects, places and containers the conditions name, and put down.

    An object in the robot's hand that the conditions do not name must go down somewhere
    first, and where is free, so then every "go to" is kept; so too when the robot already
    stands where an ``at`` condition wants it, since the goal must become true (leave, come
    back) and where it goes meanwhile is free.
    """
    found: set[_Target] = {(Skill.PUT_DOWN, None)}
    named = {c.object for c in conditions if isinstance(c, Deliver | Holding)}
    there = any(isinstance(c, At) and c.location == state.robot for c in conditions)
    if there or (state.holding is not None and state.holding not in named):
        found |= {(Skill.GO_TO, location.id) for location in scenario.locations}
    for condition in conditions:
        match condition:
            case Deliver(object=obj, to=to):
                found |= _reaching(obj, state) | {(Skill.GO_TO, to)}
            case Holding(object=obj):
                found |= _reaching(obj, state)
            case At(location=location):
                found.add((Skill.GO_TO, location))
            case Open(container=container):
                found |= {(Skill.GO_TO, scenario.container(container).location)}
                found.add((Skill.OPEN, container))
    return frozenset(found)


def _reaching(obj: str, state: SymbolicState) -> set[_Target]:
    """Going to the object, opening what holds it, and picking it up."""
    found: set[_Target] = {(Skill.PICK_UP, obj)}
    place = state.place_of(obj)
    if place is not None:
        found.add((Skill.GO_TO, place.location))
        if place.container is not None:
            found.add((Skill.OPEN, place.container))
    return found


@dataclass(frozen=True, slots=True)
class _Search:
    """A breadth-first search for the shortest plans of one sub-task from one state."""

    scenario: Scenario
    predicates: Mapping[str, Predicate]
    state: SymbolicState
    target: str
    unsafe: frozenset[str]
    horizon: int

    def run(self, options: list[Decision], search_limit: int, past_horizon: bool) -> SubTaskTruth:
        """Search with ``options``; every shortest plan padded to the horizon, or why none."""
        depth_limit = None if past_horizon else self.horizon
        found = self._layers(options, search_limit, depth_limit, None)
        return self._truth(found)

    def within_horizon(
        self, options: list[Decision], bound: Callable[[SymbolicState], int]
    ) -> SubTaskTruth | None:
        """The shortest plans within the horizon, or None if there are none with ``options``.

        ``bound`` never overestimates the decisions a state still needs, so a state from
        which no plan of ``length`` decisions can pass is never expanded, and each length
        from the start's bound up to the horizon is tried in turn (iterative deepening on
        ``depth + bound``): every shortest plan survives, and little else is visited.
        """
        for length in range(bound(self.state), self.horizon + 1):

            def passes(state: SymbolicState, depth: int, length: int = length) -> bool:
                return depth + bound(state) <= length

            found = self._layers(options, None, length, passes)
            if found.finishing:
                return self._truth(found)
        return None

    def _layers(
        self,
        options: list[Decision],
        search_limit: int | None,
        depth_limit: int | None,
        keep: Callable[[SymbolicState, int], bool] | None,
    ) -> _Layers:
        """Breadth-first layers until a layer finishes the target (or a limit is hit)."""
        target, unsafe = self.target, self.unsafe
        depth: dict[SymbolicState, int] = {self.state: 0}
        parents: dict[SymbolicState, list[tuple[SymbolicState, Decision]]] = {self.state: []}
        frontier, finishing, level = [self.state], list[tuple[SymbolicState, Decision]](), 0
        while (
            frontier
            and not finishing
            and (search_limit is None or len(depth) <= search_limit)
            and level != depth_limit
        ):
            level += 1
            following: list[SymbolicState] = []
            for before in frontier:
                for decision in options:
                    outcome = apply(self.scenario, before, decision)
                    if not isinstance(outcome, Done):
                        continue
                    letter = events(self.predicates, before, outcome.state)
                    if letter & unsafe:
                        continue
                    if target in letter:
                        finishing.append((before, decision))
                        continue
                    seen = depth.get(outcome.state)
                    if seen is None:
                        if keep is not None and not keep(outcome.state, level):
                            continue
                        depth[outcome.state] = level
                        parents[outcome.state] = [(before, decision)]
                        following.append(outcome.state)
                    elif seen == level:
                        parents[outcome.state].append((before, decision))
            frontier = following
        return _Layers(parents, finishing, level, bool(frontier))

    def _truth(self, found: _Layers) -> SubTaskTruth:
        target, unsafe, horizon, level = self.target, self.unsafe, self.horizon, found.level
        if not found.finishing:
            status = Feasibility.UNDECIDED if found.open else Feasibility.INFEASIBLE
            return SubTaskTruth(target, unsafe, status, None, ())
        order = decisions(self.scenario)
        plans = _shortest_plans(self.state, found.parents, found.finishing, order)
        goal = self.predicates[target].goal
        if goal is not None and len(goal.conditions) > 1:
            plans = _in_written_order(self.scenario, self.state, goal.conditions, plans)
        if level > horizon:
            return SubTaskTruth(target, unsafe, Feasibility.BEYOND_HORIZON, level, plans)
        padding = (idle(self.scenario),) * (horizon - level)
        padded = tuple(plan + padding for plan in plans)
        return SubTaskTruth(target, unsafe, Feasibility.FEASIBLE, level, padded)


@dataclass(frozen=True, slots=True)
class _Layers:
    """What a breadth-first search found: shortest-path parents and the finishing steps."""

    parents: dict[SymbolicState, list[tuple[SymbolicState, Decision]]]
    finishing: list[tuple[SymbolicState, Decision]]
    level: int
    open: bool
    """Whether states were left to expand when it stopped."""


def _lower_bound(
    scenario: Scenario, conditions: tuple[Condition, ...], state: SymbolicState
) -> int:
    """Decisions any plan still needs before every condition holds (never too many).

    Each object to deliver still needs a pick-up (unless held) and a put-down; each closed
    container in the way an opening; and every place the robot must visit besides where it
    stands at least one "go to", since a "go to" arrives at one place.
    """
    picks: set[str] = set()
    puts: set[str] = set()
    opens: set[str] = set()
    visits: set[str] = set()

    def reach(obj: str) -> None:
        place = state.place_of(obj)
        if place is None:
            return
        picks.add(obj)
        visits.add(place.location)
        if place.container is not None and place.container not in state.open:
            opens.add(place.container)

    for condition in conditions:
        if holds(condition, state):
            continue
        match condition:
            case Deliver(object=obj, to=to):
                reach(obj)
                puts.add(obj)
                visits.add(to)
            case Holding(object=obj):
                reach(obj)
            case At(location=location):
                visits.add(location)
            case Open(container=container):
                opens.add(container)
                visits.add(scenario.container(container).location)
    visits.discard(state.robot or "")
    return len(picks) + len(puts) + len(opens) + len(visits)


def _cut_off(
    scenario: Scenario, condition: Condition, state: SymbolicState, unreachable: frozenset[str]
) -> bool:
    """Whether the condition needs a place the robot can never get to (decided without search).

    Nothing moves an object the robot cannot reach, so one resting at an unreachable place
    stays there; and no goal at an unreachable place can be brought about.
    """
    match condition:
        case Deliver(object=obj, to=to):
            place = state.place_of(obj)
            return to in unreachable or (place is not None and place.location in unreachable)
        case Holding(object=obj):
            place = state.place_of(obj)
            return place is not None and place.location in unreachable
        case At(location=location):
            return location in unreachable
        case Open(container=container):
            used_from = scenario.container(container).location
            return container not in state.open and used_from in unreachable


def _in_written_order(
    scenario: Scenario,
    start: SymbolicState,
    parts: tuple[Condition, ...],
    plans: tuple[tuple[Decision, ...], ...],
) -> tuple[tuple[Decision, ...], ...]:
    """The plans, those that complete a goal's parts in the order they are written first.

    Any order completes a group; the canonical plan, which calibration and training label as
    the truth, takes its parts as the operator wrote them ("the headset, the kettle and the
    clipboard": the headset first), an order the prompt shows, rather than the order of the
    decision list. Plans that tie keep their decision order (the sort is stable).
    """

    def completion(plan: tuple[Decision, ...]) -> list[int]:
        state, done = start, list[int]()
        for decision in plan:
            outcome = apply(scenario, state, decision)
            assert isinstance(outcome, Done), "shortest plans only use applicable decisions"
            state = outcome.state
            done.extend(i for i, c in enumerate(parts) if i not in done and holds(c, state))
        return done

    return tuple(sorted(plans, key=completion))


def _shortest_plans(
    start: SymbolicState,
    parents: dict[SymbolicState, list[tuple[SymbolicState, Decision]]],
    finishing: list[tuple[SymbolicState, Decision]],
    order: tuple[Decision, ...],
) -> tuple[tuple[Decision, ...], ...]:
    @cache
    def to(state: SymbolicState) -> tuple[tuple[Decision, ...], ...]:
        if state == start:
            return ((),)
        return tuple((*p, d) for parent, d in parents[state] for p in to(parent))

    rank = {decision: index for index, decision in enumerate(order)}
    plans = {(*p, d) for state, d in finishing for p in to(state)}
    return tuple(sorted(plans, key=lambda plan: [rank[d] for d in plan]))


@dataclass(frozen=True, slots=True)
class MissionStep:
    """One sub-task the symbolic planner handed out, and what its ground truth did."""

    dfa_state: str
    """The DFA state the sub-task was asked for in."""
    truth: SubTaskTruth
    letters: tuple[frozenset[str], ...]
    """The events of each executed decision (none when the sub-task could not be done)."""
    perceptions: tuple[str, ...]

    @property
    def executed(self) -> tuple[Decision, ...]:
        """The decisions carried out for this sub-task (its canonical plan, or nothing)."""
        return self.truth.canonical if self.letters else ()


@dataclass(frozen=True, slots=True)
class MissionTruth:
    """The ground truth of a whole mission along the symbolic planner's sub-tasks."""

    mission: str
    steps: tuple[MissionStep, ...]
    unc: frozenset[str]
    """Sub-tasks set aside as impossible (blocked on the true map or beyond the horizon)."""
    accepted: bool
    dfa_state: str
    state: SymbolicState

    @property
    def plan(self) -> tuple[Decision, ...]:
        """The concatenated plan tau_phi: each executed sub-task's plan, padded to T."""
        return tuple(d for step in self.steps for d in step.executed)


def mission_truth(
    scenario: Scenario,
    mission: Mission,
    *,
    unreachable: frozenset[str] | None = None,
    search_limit: int = DEFAULT_SEARCH_LIMIT,
) -> MissionTruth:
    """Follow Algorithm 1 with a perfect neural planner: ground truth for every sub-task.

    The planner proposes (pi_next, Sigma_unsafe) from the current DFA state; a sub-task that
    cannot be completed within the horizon on the true map joins Sigma_unc for good and the
    planner is asked again; otherwise its canonical plan is carried out, and the events of
    each decision step the DFA. It ends when the DFA accepts or the planner has nothing left.
    """
    blocked = unreachable_locations(scenario) if unreachable is None else unreachable
    dfa = build_dfa(parse(mission.formula))
    planner = SymbolicPlanner(dfa)
    q, state, unc = dfa.initial, initial_state(scenario), frozenset[str]()
    steps: list[MissionStep] = []
    rounds = (len(dfa.aps) + 1) * (len(dfa.states) + 1)
    while not dfa.is_accepting(q) and len(steps) < rounds:
        subtask = planner.plan(q, unc)
        if subtask.next is None:
            break
        truth = subtask_truth(
            scenario,
            mission.predicates,
            state,
            subtask.next,
            subtask.unsafe,
            unreachable=blocked,
            search_limit=search_limit,
        )
        if truth.status is not Feasibility.FEASIBLE:
            unc |= {subtask.next}
            steps.append(MissionStep(q, truth, (), ()))
            continue
        start, letters, perceptions = q, [], []
        for decision in truth.canonical:
            outcome = apply(scenario, state, decision)
            assert isinstance(outcome, Done), "ground-truth plans only use applicable steps"
            letter = events(mission.predicates, state, outcome.state)
            q, state = dfa.step(q, letter), outcome.state
            letters.append(letter)
            perceptions.append(outcome.perception)
        steps.append(MissionStep(start, truth, tuple(letters), tuple(perceptions)))
    return MissionTruth(mission.id, tuple(steps), unc, dfa.is_accepting(q), q, state)
