"""The minimal DFA of the good prefixes of a co-safe formula.

A finite word ``u`` is a *good prefix* of ``f`` when every infinite continuation of ``u``
satisfies ``f``; the DFA accepts exactly those. Its letters are sets of atoms true at one step.

Construction, in four steps:

1. *Progression.* States are residual formulas in the normal form of
   :mod:`core.ltl.progression`, explored breadth-first from the input. The transitions of one
   state are a reduced ordered decision tree (:mod:`core.ltl.decisions`) obtained by Shannon
   expansion of its present form, one atom at a time in the formula's atom order, so only the
   atoms the residual reads now are branched on, never all ``2^|AP|`` letters.
2. *Acceptance.* A state is good when its residual holds on every infinite word. Syntactic
   ``true`` is not enough (``X a | X !a`` is valid, and so is any residual all of whose
   successors are valid), but for co-safe formulas a word satisfies a residual exactly when some
   prefix progresses it to ``true``. So a state is good iff every infinite path from it reaches
   the ``true`` state: the least fixpoint "``true``, or every successor is good". Good states
   only lead to good states.
3. *Dead states.* States from which no good state is reachable accept nothing.
4. *Minimisation.* Moore partition refinement, starting from {good, dead, the rest} and
   splitting blocks by their transition trees relabelled with block numbers (reduced trees
   are canonical, so equal trees mean equal transition functions). The good block becomes one
   accepting sink, the dead block (if any) one rejecting sink.

States are named ``"0"``, ``"1"``, ... in breadth-first order from the initial state. The graph
keeps the shortest residual of each state as the node attribute ``formula`` (text) and
``accepting``; each edge carries a ``guard``, a propositional formula over the atoms.
"""

from __future__ import annotations

from collections import deque
from collections.abc import Callable, Iterable, Mapping
from dataclasses import dataclass

import networkx as nx

from core.errors import UserError
from core.ltl.ast import Atom, Binary, Const, Formula, Unary
from core.ltl.cosafe import check_cosafe, to_nnf
from core.ltl.decisions import Cube, Decision, branch, evaluate, paths, relabel
from core.ltl.guards import guard
from core.ltl.printer import to_string
from core.ltl.progression import (
    Term,
    canonical,
    cofactor,
    from_formula,
    present_atoms,
    strip,
    to_formula,
    unfold,
)

DEFAULT_MAX_STATES = 2000
"""Progression states explored before giving up; the minimal DFA is never larger."""

DEFAULT_MAX_APS = 12
"""Distinct atoms allowed in one formula; guards are simplified over at most this many."""


class AutomatonTooLargeError(UserError):
    """The formula needs more states or atoms than the configured bound."""


@dataclass(frozen=True, eq=False)
class Dfa:
    """A complete, minimal DFA over letters ``frozenset[str]`` of atoms true at one step.

    ``graph`` holds one edge per (source, target) pair with its ``guard``; ``transitions``
    holds the same function as one decision tree per state, for fast stepping. Atoms outside
    ``aps`` in a letter are ignored.
    """

    aps: tuple[str, ...]
    initial: str
    accepting: frozenset[str]
    graph: nx.DiGraph
    transitions: Mapping[str, Decision[str]]

    @property
    def states(self) -> tuple[str, ...]:
        """All states, in breadth-first order from the initial state."""
        return tuple(self.transitions)

    def step(self, state: str, letter: frozenset[str]) -> str:
        """The state reached from ``state`` by reading ``letter``."""
        return evaluate(self.transitions[state], letter)

    def run(self, trace: Iterable[frozenset[str]], start: str | None = None) -> str:
        """The state reached by reading ``trace`` from ``start`` (default: the initial state)."""
        state = self.initial if start is None else start
        for letter in trace:
            state = evaluate(self.transitions[state], letter)
        return state

    def is_accepting(self, state: str) -> bool:
        """Whether ``state`` is the accepting sink: every continuation satisfies the formula."""
        return state in self.accepting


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
            "split the mission into smaller formulas or raise the limit (max_aps, "
            "--max-aps on the command line)."
        )
    explored = _explore(canonical(from_formula(to_nnf(formula))), aps, max_states)
    good = _good(explored)
    blocks = _refine(explored, good, _reaching(explored, good))
    return _quotient(explored, blocks, good, aps)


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
    """The progression automaton: residual ``i`` is ``terms[i]``, its transitions
    ``trees[i]`` (leaves are residual numbers); residual 0 is the start."""

    terms: list[Term]
    trees: list[Decision[int]]

    def successors(self, state: int) -> set[int]:
        return {target for _, target in paths(self.trees[state])}


def _explore(start: Term, aps: tuple[str, ...], max_states: int) -> _Explored:
    """Every residual reachable from ``start``, numbered in breadth-first order."""
    rank = {atom: i for i, atom in enumerate(aps)}
    number: dict[Term, int] = {start: 0}
    explored = _Explored([start], [])

    def intern(term: Term) -> int:
        if term not in number:
            if len(number) == max_states:
                raise AutomatonTooLargeError(
                    f"The automaton of this formula needs more than {max_states} states "
                    "(max_states); simplify the formula or raise the bound (max_states, "
                    "--max-states on the command line)."
                )
            number[term] = len(explored.terms)
            explored.terms.append(term)
        return number[term]

    while len(explored.trees) < len(explored.terms):
        present = unfold(explored.terms[len(explored.trees)])
        explored.trees.append(_expand(present, rank, intern))
    return explored


def _expand(present: Term, rank: Mapping[str, int], intern: Callable[[Term], int]) -> Decision[int]:
    """Shannon expansion of a present form into a reduced ordered tree of residual numbers."""
    reading = present_atoms(present)
    if not reading:
        return intern(strip(present))
    atom = min(reading, key=rank.__getitem__)
    return branch(
        atom,
        _expand(cofactor(present, atom, False), rank, intern),
        _expand(cofactor(present, atom, True), rank, intern),
    )


def _good(explored: _Explored) -> set[int]:
    """States from which every infinite path reaches ``true`` (least fixpoint)."""
    successors = [explored.successors(state) for state in range(len(explored.terms))]
    good = {state for state, term in enumerate(explored.terms) if term is True}
    changed = True
    while changed:
        changed = False
        for state, after in enumerate(successors):
            if state not in good and after <= good:
                good.add(state)
                changed = True
    return good


def _reaching(explored: _Explored, targets: set[int]) -> set[int]:
    """States from which some path reaches ``targets``."""
    predecessors: list[set[int]] = [set() for _ in explored.terms]
    for state in range(len(explored.terms)):
        for target in explored.successors(state):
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
        for state in range(len(explored.terms))
    ]
    count = len(set(blocks))
    while True:
        signatures: dict[tuple[int, Decision[int]], int] = {}
        refined = [
            signatures.setdefault(
                (blocks[state], relabel(tree, blocks.__getitem__)), len(signatures)
            )
            for state, tree in enumerate(explored.trees)
        ]
        if len(signatures) == count:
            return refined
        blocks, count = refined, len(signatures)


def _quotient(explored: _Explored, blocks: list[int], good: set[int], aps: tuple[str, ...]) -> Dfa:
    """The automaton of the blocks, named in breadth-first order from the initial block.

    Each block is shown by its first residual in breadth-first order, by ``true``
    (``false``) if the block has it.
    """
    representative: dict[int, int] = {}
    constants_first = sorted(
        range(len(explored.terms)), key=lambda state: not isinstance(explored.terms[state], bool)
    )
    for state in constants_first:
        representative.setdefault(blocks[state], state)
    names: dict[int, str] = {blocks[0]: "0"}
    order = deque([blocks[0]])
    transitions: dict[str, Decision[str]] = {}
    while order:
        block = order.popleft()
        between = relabel(explored.trees[representative[block]], blocks.__getitem__)
        for _, successor in paths(between):
            if successor not in names:
                names[successor] = str(len(names))
                order.append(successor)
        transitions[names[block]] = relabel(between, names.__getitem__)
    accepting = frozenset(names[blocks[state]] for state in good)
    graph = nx.DiGraph()
    for block, name in names.items():
        residual = to_string(to_formula(explored.terms[representative[block]]))
        graph.add_node(name, formula=residual, accepting=name in accepting)
    for name, tree in transitions.items():
        cubes: dict[str, list[Cube]] = {}
        for cube, target in paths(tree):
            cubes.setdefault(target, []).append(cube)
        for target, letters in cubes.items():
            graph.add_edge(name, target, guard=guard(letters, aps))
    return Dfa(aps, "0", accepting, graph, transitions)
