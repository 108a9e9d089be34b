"""Formula progression over a normal form that keeps the set of residual formulas finite.

Progression (Bacchus and Kabanza; Kupferman and Vardi) rewrites a formula ``f`` and the letter
``s`` read now into the residual ``prog(f, s)`` that the rest of the word must satisfy:
``prog(X f) = f``, ``prog(F f) = prog(f) | F f``, ``prog(f U g) = prog(g) | (prog(f) & f U g)``,
``prog(f M g) = prog(g) & (prog(f) | f M g)``, literals become ``true`` or ``false``.

Terms (:data:`Term`) are an n-ary form kept apart from the parser's binary AST: conjunctions
and disjunctions are flattened into frozensets (order and repetition do not matter),
``true``/``false`` are absorbed, complementary literals collapse, ``x & (x | y)`` is ``x`` and
``x | (x & y)`` is ``x``, and trivial temporal operators vanish (``F true``, ``false U g``).

Flattening alone does not keep residuals finite: progression substitutes each temporal
operator's expansion in place, so the Boolean nesting can deepen at every step (``F a U F b``
grows forever). Residuals are therefore put in :func:`canonical` form, a disjunctive normal
form over *elements* (literals and ``X``/``F``/``U``/``M`` terms) with contradictory and
subsumed clauses removed. Progression never creates new elements, only re-emits the temporal
subterms of the input, so residuals are sets of sets of a fixed finite set of elements.

Progression is split into steps so that the automaton builder can branch on one atom at a
time instead of enumerating every letter: :func:`unfold` rewrites a residual into its *present
form*, literals read now combined with :class:`Next` obligations; :func:`cofactor` fixes one
atom of the present letter; once no literal is left, :func:`strip` drops the ``Next`` wrappers
and yields the canonical residual. :func:`progress` is these steps for a whole letter.

Only co-safe formulas in negation normal form are accepted (literals, ``& | X F U M``): for
those, a word satisfies the formula exactly when some prefix progresses it to ``true``.
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass
from functools import reduce

from core.ltl.ast import FALSE, TRUE, Atom, Binary, BinaryOp, Const, Formula, Unary, UnaryOp


@dataclass(frozen=True, slots=True)
class Lit:
    """An atom read at the current step, or its negation."""

    name: str
    positive: bool


@dataclass(frozen=True, slots=True)
class Conj:
    """A conjunction of at least two terms, none of them a constant or a conjunction."""

    parts: frozenset[Term]


@dataclass(frozen=True, slots=True)
class Disj:
    """A disjunction of at least two terms, none of them a constant or a disjunction."""

    parts: frozenset[Term]


@dataclass(frozen=True, slots=True)
class Next:
    """``X body``."""

    body: Term


@dataclass(frozen=True, slots=True)
class Eventually:
    """``F body``."""

    body: Term


@dataclass(frozen=True, slots=True)
class Until:
    """``hold U goal`` (strong until)."""

    hold: Term
    goal: Term


@dataclass(frozen=True, slots=True)
class StrongRelease:
    """``trigger M hold``: ``hold`` holds up to and including a step where ``trigger`` holds."""

    trigger: Term
    hold: Term


Term = bool | Lit | Conj | Disj | Next | Eventually | Until | StrongRelease


def conj(parts: Iterable[Term]) -> Term:
    """The normal form of the conjunction of ``parts``."""
    return _junction(parts, Conj, Disj, absorbing=False)


def disj(parts: Iterable[Term]) -> Term:
    """The normal form of the disjunction of ``parts``."""
    return _junction(parts, Disj, Conj, absorbing=True)


def _junction(
    parts: Iterable[Term],
    kind: type[Conj] | type[Disj],
    dual: type[Conj] | type[Disj],
    absorbing: bool,
) -> Term:
    """The normal form of a conjunction or disjunction (``kind``), written once for both.

    ``absorbing`` is the constant that decides the whole junction (false for a conjunction,
    true for a disjunction), the other constant is its unit. Nested junctions of the same
    kind are flattened, complementary literals give ``absorbing``, and a member of the
    ``dual`` kind that shares a part with the junction is absorbed by it.
    """
    flat: set[Term] = set()
    for part in parts:
        if part is absorbing:
            return absorbing
        if isinstance(part, kind):
            flat.update(part.parts)
        elif part is not (not absorbing):
            flat.add(part)
    if any(isinstance(p, Lit) and Lit(p.name, not p.positive) in flat for p in flat):
        return absorbing
    flat = {p for p in flat if not (isinstance(p, dual) and not p.parts.isdisjoint(flat))}
    return _collect(flat, kind, not absorbing)


def _collect(flat: set[Term], kind: type[Conj] | type[Disj], unit: bool) -> Term:
    if not flat:
        return unit
    if len(flat) == 1:
        return next(iter(flat))
    return kind(frozenset(flat))


def next_(body: Term) -> Term:
    """The normal form of ``X body`` (``X true`` is ``true`` on infinite words)."""
    return body if isinstance(body, bool) else Next(body)


def eventually(body: Term) -> Term:
    """The normal form of ``F body``."""
    if isinstance(body, bool | Eventually):
        return body
    return Eventually(body)


def until(hold: Term, goal: Term) -> Term:
    """The normal form of ``hold U goal``."""
    if isinstance(goal, bool) or hold is False:
        return goal
    if hold is True:
        return eventually(goal)
    return Until(hold, goal)


def strong_release(trigger: Term, hold: Term) -> Term:
    """The normal form of ``trigger M hold``."""
    if hold is False or trigger is False:
        return False
    if trigger is True:
        return hold
    if hold is True:
        return eventually(trigger)
    return StrongRelease(trigger, hold)


def from_formula(formula: Formula) -> Term:
    """The term of a co-safe formula in negation normal form.

    Raises ``ValueError`` for any other operator: callers check co-safety and push negations
    inward first (:func:`core.ltl.cosafe.check_cosafe`, :func:`core.ltl.cosafe.to_nnf`).
    """
    match formula:
        case Const(value):
            return value
        case Atom(name):
            return Lit(name, True)
        case Unary(UnaryOp.NOT, Atom(name)):
            return Lit(name, False)
        case Unary(UnaryOp.NEXT, body):
            return next_(from_formula(body))
        case Unary(UnaryOp.FINALLY, body):
            return eventually(from_formula(body))
        case Binary(BinaryOp.AND, left, right):
            return conj((from_formula(left), from_formula(right)))
        case Binary(BinaryOp.OR, left, right):
            return disj((from_formula(left), from_formula(right)))
        case Binary(BinaryOp.UNTIL, left, right):
            return until(from_formula(left), from_formula(right))
        case Binary(BinaryOp.STRONG_RELEASE, left, right):
            return strong_release(from_formula(left), from_formula(right))
    raise ValueError(f"not a co-safe formula in negation normal form: {formula!r}")


def to_formula(term: Term) -> Formula:
    """The AST of ``term``, with the operands of ``&`` and ``|`` in a fixed order: literals
    first, then shorter operands (so ``F a & (b U c)`` reads as one would write it)."""
    return _convert(term)[0]


def _convert(term: Term) -> tuple[Formula, str]:
    """The AST of ``term`` and a deterministic text key for ordering it among operands."""
    match term:
        case bool():
            return (TRUE, "1") if term else (FALSE, "0")
        case Lit(name, positive):
            return (
                (Atom(name), f"+{name}")
                if positive
                else (Unary(UnaryOp.NOT, Atom(name)), f"-{name}")
            )
        case Conj(parts) | Disj(parts):
            op = BinaryOp.AND if isinstance(term, Conj) else BinaryOp.OR
            operands = sorted((_convert(p) for p in parts), key=_order)
            formula = reduce(lambda left, right: Binary(op, left, right), (f for f, _ in operands))
            return formula, f"{op.value}({','.join(key for _, key in operands)})"
        case Next(body) | Eventually(body):
            unary = UnaryOp.NEXT if isinstance(term, Next) else UnaryOp.FINALLY
            inner, key = _convert(body)
            return Unary(unary, inner), f"{unary.value}({key})"
        case Until(left, right) | StrongRelease(left, right):
            binary = BinaryOp.UNTIL if isinstance(term, Until) else BinaryOp.STRONG_RELEASE
            (first, first_key), (second, second_key) = _convert(left), _convert(right)
            return Binary(binary, first, second), f"{binary.value}({first_key},{second_key})"


def _order(converted: tuple[Formula, str]) -> tuple[bool, int, str]:
    formula, key = converted
    plain = isinstance(formula, Atom) or (isinstance(formula, Unary) and formula.op is UnaryOp.NOT)
    return (not plain, len(key), key)


def unfold(term: Term) -> Term:
    """The present form of ``term``: literals read now, combined with ``Next`` obligations."""
    match term:
        case bool() | Lit() | Next():
            return term
        case Conj(parts):
            return conj(unfold(p) for p in parts)
        case Disj(parts):
            return disj(unfold(p) for p in parts)
        case Eventually(body):
            return disj((unfold(body), Next(term)))
        case Until(hold, goal):
            return disj((unfold(goal), conj((unfold(hold), Next(term)))))
        case StrongRelease(trigger, hold):
            return conj((unfold(hold), disj((unfold(trigger), Next(term)))))


def present_atoms(present: Term) -> frozenset[str]:
    """The atoms read now by a present form (those outside every ``Next``)."""
    match present:
        case Lit(name):
            return frozenset((name,))
        case Conj(parts) | Disj(parts):
            return frozenset().union(*(present_atoms(p) for p in parts))
        case _:
            return frozenset()


def cofactor(present: Term, atom: str, value: bool) -> Term:
    """The present form ``present`` once ``atom`` is known to be ``value`` now."""
    match present:
        case Lit(name, positive) if name == atom:
            return positive == value
        case Conj(parts):
            return conj(cofactor(p, atom, value) for p in parts)
        case Disj(parts):
            return disj(cofactor(p, atom, value) for p in parts)
        case _:
            return present


def strip(present: Term) -> Term:
    """The canonical residual of a present form with no literal left (``Next`` dropped)."""
    return canonical(_strip(present))


def _strip(present: Term) -> Term:
    match present:
        case bool():
            return present
        case Next(body):
            return body
        case Conj(parts):
            return conj(_strip(p) for p in parts)
        case Disj(parts):
            return disj(_strip(p) for p in parts)
    raise ValueError(f"present form still reads a literal: {present!r}")


Clause = frozenset[Term]
"""A conjunction of elements (no constants, conjunctions or disjunctions)."""


def canonical(term: Term) -> Term:
    """``term`` as a disjunction of conjunctions of elements, without redundant clauses."""
    kept: list[Clause] = []
    for clause in sorted(set(_clauses(term)), key=len):
        if not any(smaller <= clause for smaller in kept):
            kept.append(clause)
    return disj(conj(clause) for clause in kept)


def _clauses(term: Term) -> list[Clause]:
    match term:
        case bool():
            return [frozenset()] if term else []
        case Disj(parts):
            return [clause for part in parts for clause in _clauses(part)]
        case Conj(parts):
            product: list[Clause] = [frozenset()]
            for part in parts:
                product = [
                    both
                    for left in product
                    for right in _clauses(part)
                    if not _contradicts(both := left | right)
                ]
            return product
        case _:
            return [frozenset((term,))]


def _contradicts(clause: Clause) -> bool:
    return any(isinstance(e, Lit) and Lit(e.name, not e.positive) in clause for e in clause)


def progress(term: Term, letter: frozenset[str]) -> Term:
    """``prog(term, letter)``: what the rest of the word must satisfy after ``letter``."""
    present = unfold(term)
    for atom in present_atoms(present):
        present = cofactor(present, atom, atom in letter)
    return strip(present)
