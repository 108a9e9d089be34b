"""Edge guards: a short sum-of-products formula for a set of letters.

An edge's letters arrive as disjoint cubes (paths of a decision tree). Each cube is expanded
into a prime implicant by dropping every literal it can lose while staying inside the edge's
letters, then implicants covered by the others are dropped; both tests are cube containment,
decided by a Shannon-splitting tautology check, so nothing is enumerated letter by letter
and wide guards such as ``p1 | ... | p12`` stay cheap. This is the expand and irredundant
step of Espresso, which is minimal on the guards of the small automata met in practice.
Literals shared by all products are factored out (``!a & (b | c)``). The result is an AST
(``true`` for the universal guard) that the printer turns into formula syntax, atoms in the
formula's order.
"""

from __future__ import annotations

from collections import Counter
from collections.abc import Iterable, Mapping, Sequence
from functools import reduce

from core.ltl.ast import FALSE, TRUE, Atom, Binary, BinaryOp, Formula, Unary, UnaryOp
from core.ltl.decisions import Cube

Literals = Mapping[str, bool]


def guard(cubes: Iterable[Cube], order: Sequence[str]) -> Formula:
    """A simplified disjunction equivalent to ``cubes``, testing atoms in ``order``."""
    on = [dict(cube) for cube in cubes]
    if not on:
        return FALSE
    primes: list[dict[str, bool]] = []
    for cube in on:
        prime = _expand(cube, on, order)
        if not any(_within(prime, other) for other in primes):
            primes = [other for other in primes if not _within(other, prime)] + [prime]
    cover = sorted(primes, key=len)
    for prime in sorted(primes, key=len, reverse=True):
        others = [other for other in cover if other is not prime]
        if others and _contained(prime, others):
            cover = others
    return _formula(sorted(cover, key=lambda c: (len(c), _key(c, order))), order)


def _expand(
    cube: dict[str, bool], on: list[dict[str, bool]], order: Sequence[str]
) -> dict[str, bool]:
    """``cube`` with every literal dropped, in ``order``, that keeps it inside ``on``."""
    grown = dict(cube)
    for atom in sorted(cube, key=order.index):
        wider = {name: value for name, value in grown.items() if name != atom}
        if _contained(wider, on):
            grown = wider
    return grown


def _within(inner: Literals, outer: Literals) -> bool:
    """Whether the cube ``inner`` lies inside the cube ``outer``."""
    return all(inner.get(atom) == value for atom, value in outer.items())


def _contained(cube: Literals, cubes: list[dict[str, bool]]) -> bool:
    """Whether every letter of ``cube`` is in the union of ``cubes``."""
    restricted = []
    for other in cubes:
        if all(cube.get(atom, value) == value for atom, value in other.items()):
            restricted.append({a: v for a, v in other.items() if a not in cube})
    return _tautology(restricted)


def _tautology(cubes: list[dict[str, bool]]) -> bool:
    """Whether the union of ``cubes`` is every letter (Shannon splitting)."""
    if any(not cube for cube in cubes):
        return True
    if not cubes:
        return False
    atom = Counter(a for cube in cubes for a in cube).most_common(1)[0][0]
    return all(
        _tautology(
            [
                {a: v for a, v in c.items() if a != atom}
                for c in cubes
                if c.get(atom, value) == value
            ]
        )
        for value in (False, True)
    )


def _key(cube: Literals, order: Sequence[str]) -> tuple[tuple[int, bool], ...]:
    return tuple(sorted((order.index(atom), not value) for atom, value in cube.items()))


def _formula(cover: list[dict[str, bool]], order: Sequence[str]) -> Formula:
    """The sum of ``cover``, with the literals all its products share factored out."""
    shared = {a: v for a, v in cover[0].items() if all(c.get(a) == v for c in cover[1:])}
    if len(cover) == 1 or not shared:
        return _sum([_product(cube, order) for cube in cover])
    rest = [{a: v for a, v in cube.items() if a not in shared} for cube in cover]
    return Binary(BinaryOp.AND, _product(shared, order), _sum([_product(c, order) for c in rest]))


def _sum(products: list[Formula]) -> Formula:
    return reduce(lambda left, right: Binary(BinaryOp.OR, left, right), products)


def _product(cube: Literals, order: Sequence[str]) -> Formula:
    literals: list[Formula] = [
        Atom(atom) if cube[atom] else Unary(UnaryOp.NOT, Atom(atom))
        for atom in sorted(cube, key=order.index)
    ]
    if not literals:
        return TRUE
    return reduce(lambda left, right: Binary(BinaryOp.AND, left, right), literals)
