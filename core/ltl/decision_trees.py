"""Reduced ordered decision trees: the transition function of one automaton state.

A tree tests atoms in a fixed order (the formula's atom order) and ends in leaves (successor
states). It is *reduced*: no node has two equal children. For a fixed order the reduced tree of
a function is unique, so two states have the same transition function exactly when their trees
compare equal, which is what minimisation needs, and reading a letter costs one test per atom
on the path, not one per edge.
"""

from __future__ import annotations

from collections.abc import Hashable, Iterator
from dataclasses import dataclass
from typing import Generic, TypeAlias, TypeVar

Leaf = TypeVar("Leaf", bound=Hashable)
Other = TypeVar("Other", bound=Hashable)


@dataclass(frozen=True, slots=True)
class Branch(Generic[Leaf]):
    """Test ``atom``: follow ``high`` when it is in the letter, ``low`` otherwise."""

    atom: str
    low: DecisionTree[Leaf]
    high: DecisionTree[Leaf]


DecisionTree: TypeAlias = Branch[Leaf] | Leaf
"""A tree: a :class:`Branch`, or a leaf. A leaf is never a :class:`Branch` itself (leaves are
state names or numbers), which is what lets ``isinstance(tree, Branch)`` tell nodes apart."""


def branch(atom: str, low: DecisionTree[Leaf], high: DecisionTree[Leaf]) -> DecisionTree[Leaf]:
    """The reduced tree testing ``atom``: just ``low`` when both children are equal."""
    return low if low == high else Branch(atom, low, high)


def evaluate(tree: DecisionTree[Leaf], letter: frozenset[str]) -> Leaf:
    """The leaf that ``letter`` (the set of atoms true now) reaches."""
    while isinstance(tree, Branch):
        tree = tree.high if tree.atom in letter else tree.low
    return tree


Cube = tuple[tuple[str, bool], ...]


def paths(tree: DecisionTree[Leaf], prefix: Cube = ()) -> Iterator[tuple[Cube, Leaf]]:
    """Every root-to-leaf path as the cube of tested atoms and their values, low side first.

    The cubes are pairwise disjoint and together cover every letter.
    """
    if isinstance(tree, Branch):
        node: Branch[Leaf] = tree
        yield from paths(node.low, (*prefix, (node.atom, False)))
        yield from paths(node.high, (*prefix, (node.atom, True)))
    else:
        yield prefix, tree
