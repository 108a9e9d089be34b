"""Reduced ordered decision trees: the transition function of one automaton state.

A tree tests atoms in a fixed order (the formula's atom order) and ends in leaves (successor
states). It is *reduced*: no node has two equal children. For a fixed order the reduced tree of
a function is unique, so two states have the same transition function exactly when their trees
compare equal, which is what minimisation needs, and reading a letter costs one test per atom
on the path, not one per edge.
"""

from __future__ import annotations

from collections.abc import Callable, Hashable, Iterator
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


def branch(atom: str, low: DecisionTree[Leaf], high: DecisionTree[Leaf]) -> DecisionTree[Leaf]:
    """The reduced tree testing ``atom``: just ``low`` when both children are equal."""
    return low if low == high else Branch(atom, low, high)


def evaluate(tree: DecisionTree[Leaf], letter: frozenset[str]) -> Leaf:
    """The leaf that ``letter`` (the set of atoms true now) reaches."""
    while isinstance(tree, Branch):
        tree = tree.high if tree.atom in letter else tree.low
    return tree


def relabel(tree: DecisionTree[Leaf], label: Callable[[Leaf], Other]) -> DecisionTree[Other]:
    """The reduced tree with every leaf replaced by ``label(leaf)``."""
    if isinstance(tree, Branch):
        return branch(tree.atom, relabel(tree.low, label), relabel(tree.high, label))
    return label(tree)


Cube = tuple[tuple[str, bool], ...]


def paths(tree: DecisionTree[Leaf], prefix: Cube = ()) -> Iterator[tuple[Cube, Leaf]]:
    """Every root-to-leaf path as the cube of tested atoms and their values, low side first.

    The cubes are pairwise disjoint and together cover every letter.
    """
    if isinstance(tree, Branch):
        yield from paths(tree.low, (*prefix, (tree.atom, False)))
        yield from paths(tree.high, (*prefix, (tree.atom, True)))
    else:
        yield prefix, tree
