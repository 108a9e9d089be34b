"""Which of the scenario's objects, places and containers a sub-task text names.

Matching is on words, case-folded, at word boundaries. A thing is named by its name without
a leading article ("the apple" by "apple"), an object also by its label ("Coke can" names
every Coke can) and names and labels by their plural ("both Coke cans", "the mittens"). The
longest name wins where names overlap: "Coke can 1" names that can alone, not every Coke can.

A text that refers to something the scenario lacks is refused with a sentence naming the
word: a number or letter after a label or a lettered name that makes no name ("Coke can 3",
"location C"), a noun after an article that is neither a name nor a word of the project's
phrasings ("the mug"), and, when nothing matches at all, every word that is neither.
"""

from __future__ import annotations

import re
from collections.abc import Iterable
from dataclasses import dataclass
from functools import cache

from core.errors import UserError
from core.scenario.model import Scenario
from core.terminal_text import clip
from core.truth import vocabulary
from core.truth.predicate_kinds import DEFAULT

ARTICLES = frozenset({"the", "a", "an"})
DETERMINERS = ARTICLES | frozenset(
    {"both", "each", "every", "this", "that", "these", "those", "my", "your", "our"}
)
FUNCTION_WORDS = DETERMINERS | frozenset(
    {
        "to",
        "and",
        "or",
        "of",
        "at",
        "in",
        "on",
        "it",
        "its",
        "them",
        "they",
        "from",
        "into",
        "onto",
        "with",
        "by",
        "for",
        "then",
        "there",
        "here",
        "all",
        "any",
        "is",
        "are",
        "be",
        "one",
        "two",
        "three",
        "four",
        "other",
        "same",
        "robot",
        "too",
        "also",
        "first",
        "next",
        "please",
    }
)
"""Words a sub-task may hold besides names and the phrasings' own words."""

MAX_TEXT_CHARS = 500
"""The longest sub-task text grounded; the phrasings write at most a long sentence."""

_WORD = re.compile(r"\w+")
_PLACEHOLDER = re.compile(r"\{\w+\}")


@dataclass(frozen=True, slots=True)
class Mentions:
    """The ids a text names, each in the scenario's order."""

    objects: tuple[str, ...]
    places: tuple[str, ...]
    containers: tuple[str, ...]
    by_name: tuple[str, ...] = ()
    """The objects among :attr:`objects` named by their own name, not only by a label that
    others share ("Coke can 1", not "the Coke can")."""


Entity = tuple[str, str]
"""``(kind, id)``, kind one of ``object``, ``place``, ``container``."""


def words(text: str) -> tuple[str, ...]:
    """The words of ``text``, case-folded (each word on its own, so that they stay as many
    as the text's)."""
    return tuple(w.casefold() for w in _WORD.findall(text))


@cache
def phrasing_words() -> frozenset[str]:
    """Every word the project's phrasings of sub-tasks use, training and held-out."""
    lists = (
        vocabulary.DELIVERY_PHRASINGS,
        vocabulary.GROUP_PHRASINGS,
        vocabulary.GROUP_ONE_PLACE_PHRASINGS,
        vocabulary.OPENING_PHRASINGS,
        vocabulary.AT_PHRASINGS,
        vocabulary.HOLDING_PHRASINGS,
    )
    texts = [p for w in lists for p in (*w.training, *w.held_out)]
    texts += [p for part in (DEFAULT.deliver, DEFAULT.group, DEFAULT.open) for p in part]
    return frozenset(w for text in texts for w in words(_PLACEHOLDER.sub(" ", text)))


def _phrase(name: str) -> tuple[str, ...]:
    """A name's words without a leading article."""
    found = words(name)
    return found[1:] if len(found) > 1 and found[0] in ARTICLES else found


def _plural(phrase: tuple[str, ...]) -> tuple[str, ...]:
    last = phrase[-1]
    if last.endswith(("s", "x", "ch", "sh")):
        ending = last + "es"
    elif last.endswith("y") and last[-2:-1] not in tuple("aeiou"):
        ending = last[:-1] + "ies"
    else:
        ending = last + "s"
    return (*phrase[:-1], ending)


def _is_tag(word: str) -> bool:
    """A number or a single letter, as names end in ("location A", "Coke can 1")."""
    return word.isdigit() or (len(word) == 1 and word.isalpha())


def _phrases(scenario: Scenario) -> dict[tuple[str, ...], set[Entity]]:
    """Every phrase that names something, with what it names."""
    named: dict[tuple[str, ...], set[Entity]] = {}

    def add(phrase: tuple[str, ...], entities: Iterable[Entity]) -> None:
        if phrase:
            named.setdefault(phrase, set()).update(entities)
            if not _is_tag(phrase[-1]):
                named.setdefault(_plural(phrase), set()).update(entities)

    for obj in scenario.objects:
        add(_phrase(obj.name), [("object", obj.id)])
        add(
            _phrase(obj.label), [("object", o.id) for o in scenario.objects if o.label == obj.label]
        )
    for location in scenario.locations:
        add(_phrase(location.name), [("place", location.id)])
    for container in scenario.containers:
        add(_phrase(container.name), [("container", container.id)])
    return named


def _heads(scenario: Scenario) -> set[tuple[str, ...]]:
    """Phrases a number or letter may follow to make a name: labels, and names such as
    "location A" or "traffic cone 1" without their last word."""
    names = [
        *(o.name for o in scenario.objects),
        *(loc.name for loc in scenario.locations),
        *(c.name for c in scenario.containers),
    ]
    heads = {_phrase(obj.label) for obj in scenario.objects}
    heads |= {_phrase(n)[:-1] for n in names if len(_phrase(n)) > 1 and _is_tag(_phrase(n)[-1])}
    return {h for h in heads if h}


def mentions(scenario: Scenario, text: str) -> Mentions:
    """What ``text`` names of ``scenario``; a :class:`UserError` naming the word when it
    refers to something the scenario does not have, or names nothing of it."""
    if not text.strip():
        raise UserError(
            "The sub-task text is empty; write what the robot should do, e.g. 'Deliver the "
            "apple to location A'."
        )
    if len(text) > MAX_TEXT_CHARS:
        raise UserError(
            f"The sub-task text has {len(text)} characters, more than the {MAX_TEXT_CHARS} a "
            "sub-task may have; say one errand in a sentence, and split longer ones into "
            "several sub-tasks of the formula."
        )
    said = words(text)
    named = _phrases(scenario)
    longest = max(len(p) for p in named)
    found: list[tuple[int, int, set[Entity]]] = []
    covered = [False] * len(said)
    for size in range(min(longest, len(said)), 0, -1):
        for start in range(len(said) - size + 1):
            span = said[start : start + size]
            if span in named and not any(covered[start : start + size]):
                found.append((start, start + size, named[span]))
                covered[start : start + size] = [True] * size
    original = _WORD.findall(text)
    unknown = [
        " ".join(original[start:stop])
        for start, stop in _unknown_references(scenario, said, covered)
    ]
    if unknown:
        raise UserError(_unknown_sentence(scenario, text, unknown))
    entities = {e for _, _, matched in found for e in matched}
    if not entities:
        loose = [o for o, w, c in zip(original, said, covered, strict=True) if not c and _loose(w)]
        raise UserError(_unknown_sentence(scenario, text, loose))

    def ids(kind: str, items: Iterable[str]) -> tuple[str, ...]:
        return tuple(i for i in items if (kind, i) in entities)

    alone = {e for _, _, matched in found if len(matched) == 1 for e in matched}
    return Mentions(
        objects=ids("object", (o.id for o in scenario.objects)),
        places=ids("place", (loc.id for loc in scenario.locations)),
        containers=ids("container", (c.id for c in scenario.containers)),
        by_name=tuple(o.id for o in scenario.objects if ("object", o.id) in alone),
    )


def _loose(word: str) -> bool:
    """Whether a word that matched no name is one the phrasings do not explain either."""
    return word not in FUNCTION_WORDS and word not in phrasing_words() and not word.isdigit()


def _unknown_references(
    scenario: Scenario, said: tuple[str, ...], covered: list[bool]
) -> list[tuple[int, int]]:
    """The spans of ``said`` that refer to something the scenario lacks, in text order."""
    spans: list[tuple[int, int]] = []
    for head in _heads(scenario):
        size = len(head)
        for start in range(len(said) - size):
            after = start + size
            if said[start:after] == head and _is_tag(said[after]) and not covered[after]:
                spans.append((start, after + 1))
    for index, word in enumerate(said[:-1]):
        if word not in DETERMINERS or covered[index]:
            continue
        stop = index + 1
        while stop < min(index + 4, len(said)) and not covered[stop] and _loose(said[stop]):
            stop += 1
        ends_in_name = stop < len(said) and covered[stop]
        inside = any(a <= index + 1 < b for a, b in spans)
        if stop > index + 1 and not ends_in_name and not inside:
            spans.append((index + 1, stop))
    return sorted(set(spans))


def _unknown_sentence(scenario: Scenario, text: str, unknown: list[str]) -> str:
    """Why ``text`` cannot be grounded: the words that match nothing, and what there is."""
    objects = ", ".join(o.name for o in scenario.objects) or "none"
    places = ", ".join(loc.name for loc in scenario.locations)
    containers = ", ".join(c.name for c in scenario.containers) or "none"
    has = f"its objects are {objects}; its places {places}; its containers {containers}"
    if unknown:
        shown = list(dict.fromkeys(unknown))
        verb = "matches" if len(shown) == 1 else "match"
        listed = ", ".join(repr(w) for w in shown)
        what = f"names {listed}, which {verb} nothing in scenario {scenario.name!r}"
    else:
        what = f"names none of the objects, places or containers of scenario {scenario.name!r}"
    return (
        f"The sub-task {clip(text)!r} {what}: {has}. Name those, or add what is missing to "
        "the scenario file."
    )
