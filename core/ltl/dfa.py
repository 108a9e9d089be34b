"""The minimal DFA of the good prefixes of a co-safe formula.

A finite word ``u`` is a *good prefix* of ``f`` when every infinite continuation of ``u``
satisfies ``f``; the DFA accepts exactly those. Its letters are sets of atoms true at one step.

Transition functions are symbolic throughout: each state's is a shared decision diagram
(:mod:`core.ltl.diagrams`) over the atoms in the formula's order, so no step enumerates the
``2^|AP|`` letters, and states whose functions agree on part of the alphabet share that part.
Construction, in four steps:

1. *Progression.* States are residual formulas in the normal form of
   :mod:`core.ltl.progression`, explored breadth-first from the input; the diagram of a
   residual is combined from those of its elements (:mod:`core.ltl.residuals`).
2. *Acceptance.* A state is good when its residual holds on every infinite word. Syntactic
   ``true`` is not enough (``X a | X !a`` is valid, and so is any residual all of whose
   successors are valid), but for co-safe formulas a word satisfies a residual exactly when some
   prefix progresses it to ``true``. So a state is good iff every infinite path from it reaches
   the ``true`` state: the least fixpoint "``true``, or every successor is good". Good states
   only lead to good states.
3. *Dead states.* States from which no good state is reachable accept nothing.
4. *Minimisation.* The coarsest partition of the states by language. When the only cycles
   are self-loops (``F a & F b & ...``, most missions), one pass from the sinks up decides
   each state against the classes already found: a new class unless its transitions, with
   itself (or a class it moves to) read as "stay", equal those of a known class, tried only
   for classes whose sets of successor classes fit. Otherwise Moore partition refinement,
   from {good, dead, the rest}, splitting blocks by their diagrams relabelled with block
   numbers (shared reduced diagrams are canonical, so equal numbers mean equal functions).
   The good block becomes one accepting sink, the dead block (if any) one rejecting sink.

States are named ``"0"``, ``"1"``, ... in breadth-first order from the initial state. The graph
keeps, as the node attribute ``formula``, the text of the first residual reached in each state
(``true`` for the accepting sink, ``false`` for the dead one when a residual is that constant),
and ``accepting``; each edge carries a ``guard``, a propositional formula over the atoms. The
graph, and the decision trees of ``transitions``, are built from the diagrams when first asked
for; stepping and running words use the diagrams directly.
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from functools import cached_property
from typing import TYPE_CHECKING

from core.errors import Setting, UserError
from core.ltl.ast import Atom, Binary, Const, Formula, Unary
from core.ltl.cosafe import check_cosafe, to_nnf
from core.ltl.decision_trees import DecisionTree
from core.ltl.diagrams import Diagrams
from core.ltl.guards import guards
from core.ltl.printer import to_string
from core.ltl.progression import Term, canonical, from_formula, to_formula
from core.ltl.residuals import FALSE, TRUE, Residuals, TooManyResidualsError

if TYPE_CHECKING:
    import networkx as nx

DEFAULT_MAX_STATES = 5000
"""Progression states explored before giving up; the minimal DFA is never larger."""

DEFAULT_MAX_APS = 12
"""Distinct atoms allowed in one formula; guards are simplified over at most this many."""

MAX_STATES = 100_000
"""The largest ``max_states`` accepted (``--max-states``)."""

MAX_APS = 64
"""The largest ``max_aps`` accepted (``--max-aps``)."""

RESIDUALS_PER_STATE = 32
"""Residual formulas that may be numbered while building, per state ``max_states`` allows.

A state's transition diagram is built by combining its elements' diagrams, and every leaf
of every partial combination is a numbered residual; ``F a0 & ... & F a29`` numbers 2^30 of
them for its initial state alone. So the construction stops once ``RESIDUALS_PER_STATE *
max_states`` residuals are numbered: within seconds at the default bound. Wide conjunctions
number about one residual per state, and ``F (a0 & X b0) & ... & F (a6 & X b6)`` (2,187
states) 64 per state, which still builds within the default bound's 160,000.
"""


class AutomatonTooLargeError(UserError):
    """The formula needs more states or atoms than the configured bound."""


@dataclass(frozen=True, eq=False)
class Dfa:
    """A complete, minimal DFA over letters ``frozenset[str]`` of atoms true at one step.

    State ``i`` (named ``str(i)``) moves by the diagram ``roots[i]`` of ``store``, whose
    leaves are state numbers, and stands for the residual ``residuals[i]``. ``graph`` holds
    one edge per (source, target) pair with its ``guard`` (also given by :meth:`edges`);
    ``transitions`` holds the same function as one decision tree per state. Atoms outside
    ``aps`` in a letter are ignored.
    """

    aps: tuple[str, ...]
    initial: str
    accepting: frozenset[str]
    store: Diagrams
    roots: tuple[int, ...]
    residuals: tuple[Term, ...]

    @cached_property
    def states(self) -> tuple[str, ...]:
        """All states, in breadth-first order from the initial state."""
        return tuple(str(i) for i in range(len(self.roots)))

    @cached_property
    def _numbers(self) -> dict[str, int]:
        return {name: i for i, name in enumerate(self.states)}

    def step(self, state: str, letter: frozenset[str]) -> str:
        """The state reached from ``state`` by reading ``letter``."""
        return self.states[self.store.evaluate(self.roots[self._numbers[state]], letter)]

    def run(self, trace: Iterable[frozenset[str]], start: str | None = None) -> str:
        """The state reached by reading ``trace`` from ``start`` (default: the initial state)."""
        number = self._numbers[self.initial if start is None else start]
        evaluate, roots = self.store.evaluate, self.roots
        for letter in trace:
            number = evaluate(roots[number], letter)
        return self.states[number]

    @cached_property
    def live(self) -> frozenset[str]:
        """The states from which some word reaches the accepting sink: all but the dead sink.

        A backward search over the diagrams' leaves, so that the planner needs neither the
        guards nor networkx."""
        memo: dict[int, frozenset[int]] = {}
        successors = [self.store.leaves(root, memo) for root in self.roots]
        accepting = {self._numbers[state] for state in self.accepting}
        return frozenset(self.states[number] for number in _reaching(successors, accepting))

    def is_accepting(self, state: str) -> bool:
        """Whether ``state`` is the accepting sink: every continuation satisfies the formula."""
        return state in self.accepting

    @cached_property
    def transitions(self) -> dict[str, DecisionTree[str]]:
        """Each state's transition function as a reduced ordered decision tree."""
        memo: dict[int, DecisionTree[str]] = {}
        name = self.states.__getitem__
        return {
            state: self.store.tree(root, name, memo)
            for state, root in zip(self.states, self.roots, strict=True)
        }

    def edges(self, state: str) -> dict[str, Formula]:
        """The guard of each edge out of ``state``, by target, in the order of the targets'
        first paths: what ``graph`` holds, without building the graph (or importing
        networkx)."""
        found = self._edges.get(state)
        if found is None:
            found = self._edges[state] = guards(self.transitions[state], self.aps)
        return found

    def residual(self, state: str) -> str:
        """The text of the residual formula that ``state`` stands for."""
        return to_string(to_formula(self.residuals[self._numbers[state]]))

    @cached_property
    def _edges(self) -> dict[str, dict[str, Formula]]:
        return {}

    @cached_property
    def graph(self) -> nx.DiGraph:
        """States with their ``formula`` and ``accepting``, edges with their ``guard``."""
        import networkx as nx

        graph = nx.DiGraph()
        for name in self.states:
            graph.add_node(name, formula=self.residual(name), accepting=name in self.accepting)
        for name in self.states:
            for target, formula in self.edges(name).items():
                graph.add_edge(name, target, guard=formula)
        return graph


def build_dfa(
    formula: Formula, *, max_states: int = DEFAULT_MAX_STATES, max_aps: int = DEFAULT_MAX_APS
) -> Dfa:
    """The minimal good-prefix DFA of the co-safe ``formula``.

    Raises :class:`core.ltl.cosafe.NotCoSafeError` for a formula outside the co-safe fragment
    and :class:`AutomatonTooLargeError` past ``max_states`` or ``max_aps``.
    """
    check_cosafe(formula)
    aps = atom_order(formula)
    if len(aps) > max_aps:
        raise AutomatonTooLargeError(
            f"The formula has {len(aps)} distinct atoms, more than the limit of {max_aps}; "
            "split the mission into smaller formulas or raise the limit max_aps.",
            [Setting.MAX_APS],
        )
    budget = RESIDUALS_PER_STATE * max(max_states, 1)
    residuals = Residuals(Diagrams(aps), limit=budget)
    try:
        start = residuals.number(canonical(from_formula(to_nnf(formula))))
        explored = _explore(residuals, start, max_states)
        order = _sinks_first(explored.successors)
        if order is None:
            good = _good(explored)
            blocks = _refine(explored, good, _reaching(explored.successors, good))
        else:
            good, blocks = _merge(explored, order)
        return _quotient(explored, blocks, good, residuals)
    except TooManyResidualsError:
        raise AutomatonTooLargeError(
            f"The automaton of this formula is too large to build within max_states = "
            f"{max_states}: its construction met more than {budget:,} intermediate formulas "
            f"({RESIDUALS_PER_STATE} per state allowed) before finishing; simplify the "
            "formula or raise the bound max_states.",
            [Setting.MAX_STATES],
        ) from None


def atom_order(formula: Formula) -> tuple[str, ...]:
    """The atoms of ``formula`` in order of first appearance, left to right."""
    seen: dict[str, None] = {}
    pending: list[Formula] = [formula]
    while pending:
        match pending.pop():
            case Atom(name):
                seen.setdefault(name)
            case Unary(_, operand):
                pending.append(operand)
            case Binary(_, left, right):
                pending.extend((right, left))
            case Const():
                pass
    return tuple(seen)


@dataclass(frozen=True, slots=True)
class _Explored:
    """The progression automaton: state ``i`` is the residual numbered ``residuals[i]``, its
    transitions the diagram ``roots[i]`` (leaves are state numbers), its successors
    ``successors[i]``; state 0 is the start."""

    store: Diagrams
    residuals: list[int]
    roots: list[int]
    successors: list[frozenset[int]]


def _explore(residuals: Residuals, start: int, max_states: int) -> _Explored:
    """Every residual reachable from ``start``, numbered in breadth-first order (successors
    of one state in the order of their first path)."""
    index: dict[int, int] = {start: 0}
    order = [start]

    def intern(residual: int) -> int:
        found = index.get(residual)
        if found is None:
            if len(index) >= max_states:
                raise AutomatonTooLargeError(
                    f"The automaton of this formula needs more than {max_states} states "
                    "(max_states); simplify the formula or raise the bound max_states.",
                    [Setting.MAX_STATES],
                )
            found = index[residual] = len(order)
            order.append(residual)
        return found

    store = residuals.store
    roots: list[int] = []
    memo: dict[int, int] = {}
    while len(roots) < len(order):
        roots.append(store.relabel(residuals.transitions(order[len(roots)]), intern, memo))
    found: dict[int, frozenset[int]] = {}
    return _Explored(store, order, roots, [store.leaves(root, found) for root in roots])


def _sinks_first(successors: list[frozenset[int]]) -> list[int] | None:
    """The states, each after all its other successors; ``None`` if some cycle is longer
    than a self-loop."""
    waiting = [len(after) - (state in after) for state, after in enumerate(successors)]
    predecessors: list[list[int]] = [[] for _ in successors]
    for state, after in enumerate(successors):
        for target in after:
            if target != state:
                predecessors[target].append(state)
    order = [state for state, count in enumerate(waiting) if count == 0]
    for state in order:
        for before in predecessors[state]:
            waiting[before] -= 1
            if not waiting[before]:
                order.append(before)
    return order if len(order) == len(successors) else None


_STAY = 0
"""The class number that stands for "this state's own class" in :func:`_merge`."""


def _merge(explored: _Explored, order: list[int]) -> tuple[set[int], list[int]]:
    """Good states and language classes of an automaton whose only cycles are self-loops,
    deciding the states in ``order`` (each after its successors).

    State ``q`` joins class ``c`` iff its diagram, with ``q`` and ``c`` read as :data:`_STAY`,
    equals that of ``c`` with ``c`` read so (then "equal or both in ``c``" is a bisimulation).
    Candidates are found by the set of successor classes, the same with ``c`` as
    :data:`_STAY`: exactly, or for ``c`` among ``q``'s successors by an XOR hash of the set
    (one lookup per successor).
    """
    store, successors = explored.store, explored.successors
    classes = [-1] * len(successors)
    good: set[int] = set()
    member: list[int] = [-1]
    exact: dict[tuple[bool, frozenset[int]], list[int]] = {}
    hashed: dict[tuple[bool, int], list[int]] = {}
    sizes: set[tuple[bool, int]] = set()

    def same(state: int, number: int, also: int) -> bool:
        def mine(target: int) -> int:
            return _STAY if target == state or classes[target] == also else classes[target]

        def theirs(target: int) -> int:
            return _STAY if classes[target] == number else classes[target]

        return store.relabel(explored.roots[state], mine, {}) == store.relabel(
            explored.roots[member[number]], theirs, {}
        )

    for state in order:
        after = successors[state]
        loops = state in after
        accepting = explored.residuals[state] == TRUE or (
            not loops and all(target in good for target in after)
        )
        targets = {classes[target] for target in after if target != state}
        key = frozenset(targets | {_STAY}) if loops else frozenset(targets)
        found = next((c for c in exact.get((accepting, key), ()) if same(state, c, -1)), None)
        fingerprint: int | None = None
        if found is None and (accepting, len(key) - loops) in sizes:
            fingerprint = _xor(key)
            for target in targets:
                wanted = fingerprint ^ _code(target) ^ (0 if loops else _code(_STAY))
                if target in hashed.get((accepting, wanted), ()) and same(state, target, target):
                    found = target
                    break
        if found is None:
            found = len(member)
            member.append(state)
            exact.setdefault((accepting, key), []).append(found)
            if loops:
                fingerprint = _xor(key) if fingerprint is None else fingerprint
                hashed.setdefault((accepting, fingerprint), []).append(found)
                sizes.add((accepting, len(key)))
        classes[state] = found
        if accepting:
            good.add(state)
    return good, classes


def _xor(numbers: Iterable[int]) -> int:
    """The XOR of the :func:`_code` of ``numbers``: a set's hash, updated in O(1) per change."""
    result = 0
    for number in numbers:
        result ^= _code(number)
    return result


def _code(number: int) -> int:
    """A 64-bit mix of ``number`` (splitmix64), so that XORs of codes rarely collide."""
    mixed = (number + 0x9E3779B97F4A7C15) & _MASK
    mixed = ((mixed ^ (mixed >> 30)) * 0xBF58476D1CE4E5B9) & _MASK
    mixed = ((mixed ^ (mixed >> 27)) * 0x94D049BB133111EB) & _MASK
    return mixed ^ (mixed >> 31)


_MASK = (1 << 64) - 1


def _good(explored: _Explored) -> set[int]:
    """States from which every infinite path reaches ``true`` (least fixpoint)."""
    good = {state for state, residual in enumerate(explored.residuals) if residual == TRUE}
    changed = True
    while changed:
        changed = False
        for state, after in enumerate(explored.successors):
            if state not in good and after <= good:
                good.add(state)
                changed = True
    return good


def _reaching(successors: Sequence[frozenset[int]], targets: set[int]) -> set[int]:
    """States from which some path reaches ``targets``, state ``i`` moving to
    ``successors[i]``."""
    predecessors: list[set[int]] = [set() for _ in successors]
    for state, after in enumerate(successors):
        for target in after:
            predecessors[target].add(state)
    reached = set(targets)
    frontier = list(targets)
    while frontier:
        for before in predecessors[frontier.pop()]:
            if before not in reached:
                reached.add(before)
                frontier.append(before)
    return reached


def _refine(explored: _Explored, good: set[int], live: set[int]) -> list[int]:
    """Moore refinement: the block number of every state of the minimal automaton."""
    blocks = [
        0 if state in good else 1 if state not in live else 2
        for state in range(len(explored.roots))
    ]
    count = len(set(blocks))
    while True:
        signatures: dict[tuple[int, int], int] = {}
        memo: dict[int, int] = {}
        refined = [
            signatures.setdefault(
                (blocks[state], explored.store.relabel(root, blocks.__getitem__, memo)),
                len(signatures),
            )
            for state, root in enumerate(explored.roots)
        ]
        if len(signatures) == count:
            return refined
        blocks, count = refined, len(signatures)


def _quotient(explored: _Explored, blocks: list[int], good: set[int], residuals: Residuals) -> Dfa:
    """The automaton of the blocks, named in breadth-first order from the initial block.

    Each block is shown by its first residual in breadth-first order, by ``true``
    (``false``) if the block has it.
    """
    representative: dict[int, int] = {}
    constants_first = sorted(
        range(len(explored.roots)), key=lambda state: explored.residuals[state] not in (TRUE, FALSE)
    )
    for state in constants_first:
        representative.setdefault(blocks[state], state)
    names: dict[int, int] = {blocks[0]: 0}
    order = [blocks[0]]

    def name(block: int) -> int:
        found = names.get(block)
        if found is None:
            found = names[block] = len(order)
            order.append(block)
        return found

    store = explored.store
    by_block: dict[int, int] = {}
    by_name: dict[int, int] = {}
    roots: list[int] = []
    for block in order:
        between = store.relabel(explored.roots[representative[block]], blocks.__getitem__, by_block)
        roots.append(store.relabel(between, name, by_name))
    accepting = frozenset(str(names[blocks[state]]) for state in good)
    terms = tuple(residuals.term(explored.residuals[representative[block]]) for block in order)
    return Dfa(store.atoms, "0", accepting, store, tuple(roots), terms)
