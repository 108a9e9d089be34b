"""A screen's keys in one table: each row is a line of the ``?`` list and the Textual
bindings that do what the line says.

A screen sets ``KEYS`` to its table and ``BINDINGS = bindings(KEYS)``, so that no key is
bound without being listed, or listed without being bound (``tests/tui/test_key_tables.py``
checks every screen). Textual merges ``BINDINGS`` along the class hierarchy; the ``?`` list
does the same with ``KEYS`` (:func:`listed_keys`).
"""

from __future__ import annotations

from dataclasses import dataclass

from textual.binding import Binding, BindingType
from textual.dom import DOMNode


@dataclass(frozen=True, slots=True)
class Key:
    """One line of the ``?`` list and the bindings behind it (at least one)."""

    bindings: tuple[Binding, ...]
    meaning: str
    """What the keys do, in the ``?`` list."""
    names: str
    """How the ``?`` list names the keys."""

    def __post_init__(self) -> None:
        if not self.bindings:
            raise ValueError(f"the key table row {self.meaning!r} binds no key")


KeyTable = tuple[Key, ...]
"""A screen's keys, in the order of its ``BINDINGS`` (which the footer follows)."""


def key(
    keys: str,
    action: str,
    meaning: str,
    description: str = "",
    *,
    names: str | None = None,
    show: bool = True,
    key_display: str | None = None,
    priority: bool = False,
    group: Binding.Group | None = None,
) -> Key:
    """A row of one :class:`Binding` (its arguments as Textual's); ``names`` defaults to
    ``keys`` with ", " between them."""
    binding = Binding(keys, action, description, show, key_display, priority, group=group)
    return Key((binding,), meaning, ", ".join(keys.split(",")) if names is None else names)


def bindings(table: KeyTable) -> list[BindingType]:
    """The table as Textual's ``BINDINGS``."""
    return [binding for row in table for binding in row.bindings]


def listed_keys(screen: type[DOMNode]) -> tuple[Key, ...]:
    """The ``?`` list of ``screen``: its own table first, then those it inherits."""
    return tuple(row for cls in screen.__mro__ for row in cls.__dict__.get("KEYS", ()))
