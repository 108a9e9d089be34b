"""Shared reduced ordered decision diagrams with integer leaves: symbolic transition functions.

A diagram maps letters (sets of atoms true at one step) to integers. It tests atoms in a
fixed order (the formula's atom order) and is *reduced* (no node has two equal children) and
*shared*: every node lives once in a :class:`Diagrams` store, so a diagram is one ``int`` and
two diagrams of the same function are the same ``int``. A leaf ``v`` (``v >= 0``) is the
negative number ``~v``; a node is an index ``>= 0`` into the store's arrays.

Sharing is what makes the automaton builder symbolic: the transition functions of states
that agree on part of the alphabet share that part, and an operation on diagrams
(:meth:`Diagrams.combine`, :meth:`Diagrams.relabel`) visits each shared node once with a memo,
never the ``2^|AP|`` letters. Unfolded into a tree (:meth:`Diagrams.tree`) a diagram is the
reduced ordered decision tree of :mod:`core.ltl.decision_trees`.
"""

from __future__ import annotations

from collections.abc import Callable, Hashable
from typing import TypeVar

from core.ltl.decision_trees import Branch, DecisionTree

Leaf = TypeVar("Leaf", bound=Hashable)


def leaf(value: int) -> int:
    """The diagram that maps every letter to ``value`` (``value >= 0``)."""
    return ~value


class Diagrams:
    """A store of shared diagram nodes over the atoms ``atoms``, tested in that order."""

    def __init__(self, atoms: tuple[str, ...]) -> None:
        self.atoms = atoms
        self.level: list[int] = []
        """The position in ``atoms`` of the atom each node tests."""
        self.atom: list[str] = []
        """The atom each node tests."""
        self.low: list[int] = []
        """The child followed when the node's atom is false."""
        self.high: list[int] = []
        """The child followed when the node's atom is true."""
        self._unique: dict[tuple[int, int, int], int] = {}

    def node(self, level: int, low: int, high: int) -> int:
        """The diagram testing atom number ``level``: ``low`` if both children are equal."""
        if low == high:
            return low
        key = (level, low, high)
        found = self._unique.get(key)
        if found is None:
            found = self._unique[key] = len(self.level)
            self.level.append(level)
            self.atom.append(self.atoms[level])
            self.low.append(low)
            self.high.append(high)
        return found

    def evaluate(self, root: int, letter: frozenset[str]) -> int:
        """The leaf value that ``letter`` reaches."""
        atom, low, high = self.atom, self.low, self.high
        while root >= 0:
            root = high[root] if atom[root] in letter else low[root]
        return ~root

    def relabel(self, root: int, label: Callable[[int], int], memo: dict[int, int]) -> int:
        """``root`` with every leaf value ``v`` replaced by ``label(v)``, reduced again.

        Leaves are visited low side first, in the order of :func:`core.ltl.decision_trees.paths`,
        so a ``label`` that numbers new values sees them in path order. ``memo`` may be shared
        between calls that use the same ``label``.
        """
        level, low, high, node = self.level, self.low, self.high, self.node

        def walk(at: int) -> int:
            done = memo.get(at)
            if done is None:
                if at < 0:
                    done = ~label(~at)
                else:
                    below = walk(low[at])
                    done = node(level[at], below, walk(high[at]))
                memo[at] = done
            return done

        return walk(root)

    def combine(
        self,
        first: int,
        second: int,
        join: Callable[[int, int], int],
        memo: dict[tuple[int, int], int],
        *,
        unit: int,
        zero: int,
    ) -> int:
        """The diagram of ``join(first(x), second(x))`` for every letter ``x``.

        ``join`` is commutative on leaf values, with ``unit`` as its neutral value and
        ``zero`` as its absorbing one (true and false for a conjunction); ``memo`` may be
        shared between calls with the same ``join``.
        """
        level, low, high, node = self.level, self.low, self.high, self.node
        unit_leaf, zero_leaf = ~unit, ~zero

        def walk(u: int, v: int) -> int:
            if zero_leaf in (u, v):
                return zero_leaf
            if u == unit_leaf:
                return v
            if v == unit_leaf:
                return u
            key = (u, v) if u <= v else (v, u)
            done = memo.get(key)
            if done is None:
                if u < 0 and v < 0:
                    done = ~join(~u, ~v)
                else:
                    top_u = level[u] if u >= 0 else len(self.atoms)
                    top_v = level[v] if v >= 0 else len(self.atoms)
                    top = min(top_u, top_v)
                    u0, u1 = (low[u], high[u]) if top_u == top else (u, u)
                    v0, v1 = (low[v], high[v]) if top_v == top else (v, v)
                    below = walk(u0, v0)
                    done = node(top, below, walk(u1, v1))
                memo[key] = done
            return done

        return walk(first, second)

    def leaves(self, root: int, memo: dict[int, frozenset[int]]) -> frozenset[int]:
        """The leaf values of ``root``; ``memo`` may be shared between calls."""
        low, high = self.low, self.high

        def walk(at: int) -> frozenset[int]:
            done = memo.get(at)
            if done is None:
                done = frozenset((~at,)) if at < 0 else walk(low[at]) | walk(high[at])
                memo[at] = done
            return done

        return walk(root)

    def tree(
        self, root: int, name: Callable[[int], Leaf], memo: dict[int, DecisionTree[Leaf]]
    ) -> DecisionTree[Leaf]:
        """``root`` unfolded into a decision tree with leaf values renamed by ``name``.

        ``name`` must be one-to-one: the tree is built node for node, without reducing again.
        """
        atom, low, high = self.atom, self.low, self.high

        def walk(at: int) -> DecisionTree[Leaf]:
            done = memo.get(at)
            if done is None:
                done = name(~at) if at < 0 else Branch(atom[at], walk(low[at]), walk(high[at]))
                memo[at] = done
            return done

        return walk(root)
