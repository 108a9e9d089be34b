"""Edge guards: a short sum-of-products formula for a set of letters.

An edge's letters are the paths of the source state's decision tree that end in the edge's
target: disjoint cubes. Each cube not yet inside a prime implicant found so far is expanded
into one by dropping every literal it can lose while every path of the tree under the wider
cube still ends in the target (a walk of that part of the tree, stopping at the first other
leaf); then implicants covered by the others are dropped, a cube containment test decided by
Shannon-splitting tautology checking. Nothing is enumerated letter by letter, and a guard
costs about its tree paths times the atoms, so wide guards such as ``p1 | ... | p12`` and
states with hundreds of successors stay cheap. This is the expand and irredundant step of
Espresso, which is minimal on the guards of the small automata met in practice. A leaf
reached by one path alone has that path as its guard (no literal can be dropped: the other
side of each test leads elsewhere), built along the walk so that paths share their prefixes.
Literals shared by all products are factored out (``!a & (b | c)``). The result is an AST
(``true`` for the universal guard) that the printer turns into formula syntax, atoms in the
formula's order.
"""

from __future__ import annotations

from collections import Counter
from collections.abc import Iterator, Mapping, Sequence
from functools import reduce

from core.ltl.ast import TRUE, Atom, Binary, BinaryOp, Formula, Unary, UnaryOp
from core.ltl.decision_trees import Branch, Cube, DecisionTree, Leaf

Literals = Mapping[str, bool]


def guards(tree: DecisionTree[Leaf], order: Sequence[str]) -> dict[Leaf, Formula]:
    """The guard of every leaf of ``tree``: the letters that reach it, as a simplified
    formula testing atoms in ``order``; leaves in the order their first path is found."""
    cubes: dict[Leaf, list[tuple[Cube, Formula | None]]] = {}
    for cube, leaf, product in _paths(tree, {atom: i for i, atom in enumerate(order)}):
        cubes.setdefault(leaf, []).append((cube, product))
    result: dict[Leaf, Formula] = {}
    for leaf, on in cubes.items():
        if len(on) == 1:
            cube, product = on[0]
            result[leaf] = _product(dict(cube), order) if product is None else product
        else:
            result[leaf] = _guard(tree, leaf, [dict(cube) for cube, _ in on], order)
    return result


def _paths(
    tree: DecisionTree[Leaf], rank: Mapping[str, int]
) -> Iterator[tuple[Cube, Leaf, Formula | None]]:
    """:func:`~core.ltl.decision_trees.paths`, each with its product of literals built along the
    way (shared by the paths through one node), or ``None`` where the tree's tests are out
    of ``rank`` order."""
    literals: dict[tuple[str, bool], Formula] = {}

    def walk(
        node: DecisionTree[Leaf], cube: Cube, product: Formula | None, top: int
    ) -> Iterator[tuple[Cube, Leaf, Formula | None]]:
        if not isinstance(node, Branch):
            yield cube, node, product
            return
        level = rank[node.atom]
        for value, child in ((False, node.low), (True, node.high)):
            literal = literals.get((node.atom, value))
            if literal is None:
                atom = Atom(node.atom)
                literal = literals[node.atom, value] = atom if value else Unary(UnaryOp.NOT, atom)
            longer: Formula | None = None
            if product is not None and level > top:
                longer = literal if not cube else Binary(BinaryOp.AND, product, literal)
            yield from walk(child, (*cube, (node.atom, value)), longer, level)

    return walk(tree, (), TRUE, -1)


def _guard(
    tree: DecisionTree[Leaf], target: Leaf, cubes: list[dict[str, bool]], order: Sequence[str]
) -> Formula:
    primes: list[dict[str, bool]] = []
    for cube in cubes:
        if any(_within(cube, prime) for prime in primes):
            continue
        prime = _expand(cube, tree, target, order)
        primes = [other for other in primes if not _within(other, prime)] + [prime]
    cover = sorted(primes, key=len)
    for prime in sorted(primes, key=len, reverse=True):
        others = [other for other in cover if other is not prime]
        if others and _contained(prime, others):
            cover = others
    return _formula(sorted(cover, key=lambda c: (len(c), _key(c, order))), order)


def _expand(
    cube: dict[str, bool], tree: DecisionTree[Leaf], target: Leaf, order: Sequence[str]
) -> dict[str, bool]:
    """``cube`` with every literal dropped, in ``order``, that keeps it inside ``target``."""
    grown = dict(cube)
    for atom in sorted(cube, key=order.index):
        wider = {name: value for name, value in grown.items() if name != atom}
        if _only(tree, wider, target):
            grown = wider
    return grown


def _only(tree: DecisionTree[Leaf], cube: Literals, target: Leaf) -> bool:
    """Whether every path of ``tree`` inside ``cube`` ends in ``target``."""
    if not isinstance(tree, Branch):
        return tree == target
    value = cube.get(tree.atom)
    if value is None:
        return _only(tree.low, cube, target) and _only(tree.high, cube, target)
    return _only(tree.high if value else tree.low, cube, target)


def _meet(first: Literals, second: Literals) -> bool:
    """Whether two cubes share a letter (no atom is fixed to opposite values)."""
    return all(second.get(atom, value) == value for atom, value in first.items())


def _within(inner: Literals, outer: Literals) -> bool:
    """Whether the cube ``inner`` lies inside the cube ``outer``."""
    return all(inner.get(atom) == value for atom, value in outer.items())


def _contained(cube: Literals, cubes: list[dict[str, bool]]) -> bool:
    """Whether every letter of ``cube`` is in the union of ``cubes``."""
    restricted = [
        {a: v for a, v in other.items() if a not in cube} for other in cubes if _meet(cube, other)
    ]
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
