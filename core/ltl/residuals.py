"""Residual formulas as numbered clause sets, and their progression as shared diagrams.

A residual in the canonical form of :mod:`core.ltl.progression` is a disjunction of clauses,
each a conjunction of *elements* (literals and ``X``/``F``/``U``/``M`` terms), none contained
in another. Here elements and residuals are numbered once, so a residual is a ``frozenset`` of
clauses of element numbers and equal residuals are one ``int``.

Progression distributes over ``&`` and ``|``, so the transition function of a residual (the
residual reached after each letter, as a diagram of :mod:`core.ltl.diagrams`) is built from
those of its elements: the conjunction, clause by clause, then the disjunction of the clauses,
with both operations on leaves memoised and every diagram shared. The transition function of
one element is computed once, by Shannon expansion of its present form
(:func:`core.ltl.progression.unfold`, :func:`~core.ltl.progression.cofactor`), one atom at a
time in atom order. Leaves are combined as clause sets (union of clauses, products dropping
contradictory and contained clauses), which gives the same minimal clauses as putting the
whole progressed formula in canonical form; like :func:`~core.ltl.progression.canonical`,
a result with both ``a`` and ``!a`` as one-literal clauses is ``true``.
"""

from __future__ import annotations

from collections.abc import Mapping

from core.ltl.diagrams import Diagrams, leaf
from core.ltl.progression import (
    Conj,
    Disj,
    Lit,
    Term,
    cofactor,
    conj,
    disj,
    present_atoms,
    strip,
    unfold,
)

Clauses = frozenset[frozenset[int]]

TRUE = 0
"""The number of the residual ``true`` (one empty clause)."""
FALSE = 1
"""The number of the residual ``false`` (no clause)."""


class TooManyResidualsError(Exception):
    """More residuals were numbered than the :class:`Residuals` store's ``limit``."""


class Residuals:
    """Numbered elements and residuals of one formula, with their transition diagrams.

    ``limit`` bounds how many residuals may be numbered (those of the states and those met
    while combining their elements' diagrams): the diagram of one state may have ``2^|AP|``
    leaves, all numbered before any of them is a state, so the automaton's size is checked
    here, as it grows, rather than only once each state is complete.
    """

    def __init__(self, store: Diagrams, limit: int | None = None) -> None:
        self.store = store
        self._limit = limit
        self.clauses: list[Clauses] = [frozenset((frozenset(),)), frozenset()]
        """The clauses of each residual, by number."""
        self._numbers: dict[Clauses, int] = {clauses: i for i, clauses in enumerate(self.clauses)}
        self._elements: list[Term] = []
        self._element_numbers: dict[Term, int] = {}
        self._complement: dict[int, int] = {}
        self._rank: Mapping[str, int] = {atom: i for i, atom in enumerate(store.atoms)}
        self._element_diagrams: dict[int, int] = {}
        self._present_diagrams: dict[Term, int] = {}
        self._and: dict[tuple[int, int], int] = {}
        self._or: dict[tuple[int, int], int] = {}
        self._and_leaves: dict[tuple[int, int], int] = {}
        self._or_leaves: dict[tuple[int, int], int] = {}
        self._closing: dict[int, int] = {}

    def number(self, term: Term) -> int:
        """The number of a residual given in canonical form."""
        if isinstance(term, bool):
            return TRUE if term else FALSE
        parts = term.parts if isinstance(term, Disj) else (term,)
        return self._intern(
            frozenset(
                frozenset(
                    self._element(e) for e in (part.parts if isinstance(part, Conj) else (part,))
                )
                for part in parts
            )
        )

    def term(self, number: int) -> Term:
        """The canonical residual numbered ``number``."""
        return disj(conj(self._elements[e] for e in clause) for clause in self.clauses[number])

    def transitions(self, number: int) -> int:
        """The diagram mapping each letter to the number of the residual it progresses to."""
        store = self.store
        disjunction = leaf(FALSE)
        for clause in self.clauses[number]:
            conjunction = leaf(TRUE)
            for element in sorted(clause):
                conjunction = store.combine(
                    conjunction,
                    self._element_diagram(element),
                    self._conjoin,
                    self._and,
                    unit=TRUE,
                    zero=FALSE,
                )
            disjunction = store.combine(
                disjunction, conjunction, self._disjoin, self._or, unit=FALSE, zero=TRUE
            )
        return store.relabel(disjunction, self._close, self._closing)

    def _intern(self, clauses: Clauses) -> int:
        found = self._numbers.get(clauses)
        if found is None:
            if self._limit is not None and len(self.clauses) >= self._limit:
                raise TooManyResidualsError
            found = self._numbers[clauses] = len(self.clauses)
            self.clauses.append(clauses)
        return found

    def _element(self, term: Term) -> int:
        found = self._element_numbers.get(term)
        if found is None:
            found = self._element_numbers[term] = len(self._elements)
            self._elements.append(term)
            if isinstance(term, Lit):
                other = self._element_numbers.get(Lit(term.name, not term.positive))
                if other is not None:
                    self._complement[found], self._complement[other] = other, found
        return found

    def _element_diagram(self, element: int) -> int:
        found = self._element_diagrams.get(element)
        if found is None:
            found = self._element_diagrams[element] = self._expand(unfold(self._elements[element]))
        return found

    def _expand(self, present: Term) -> int:
        """Shannon expansion of a present form, atoms in order, into a shared diagram."""
        found = self._present_diagrams.get(present)
        if found is None:
            reading = present_atoms(present)
            if not reading:
                found = leaf(self.number(strip(present)))
            else:
                atom = min(reading, key=self._rank.__getitem__)
                found = self.store.node(
                    self._rank[atom],
                    self._expand(cofactor(present, atom, False)),
                    self._expand(cofactor(present, atom, True)),
                )
            self._present_diagrams[present] = found
        return found

    def _conjoin(self, first: int, second: int) -> int:
        key = (first, second) if first <= second else (second, first)
        found = self._and_leaves.get(key)
        if found is None:
            complement = self._complement
            product = []
            for left in self.clauses[first]:
                for right in self.clauses[second]:
                    both = left | right
                    if not any(complement.get(e, -1) in both for e in both):
                        product.append(both)
            found = self._and_leaves[key] = self._intern(_minimal(product))
        return found

    def _disjoin(self, first: int, second: int) -> int:
        key = (first, second) if first <= second else (second, first)
        found = self._or_leaves.get(key)
        if found is None:
            found = self._or_leaves[key] = self._intern(
                _minimal([*self.clauses[first], *self.clauses[second]])
            )
        return found

    def _close(self, number: int) -> int:
        """``true`` for a residual with complementary one-literal clauses, else itself."""
        singles = {next(iter(c)) for c in self.clauses[number] if len(c) == 1}
        complement = self._complement
        return TRUE if any(complement.get(e, -1) in singles for e in singles) else number


def _minimal(clauses: list[frozenset[int]]) -> Clauses:
    """The clauses not containing another one."""
    if len(clauses) <= 1:
        return frozenset(clauses)
    kept: list[frozenset[int]] = []
    for clause in sorted(set(clauses), key=len):
        if not any(smaller <= clause for smaller in kept):
            kept.append(clause)
    return frozenset(kept)
