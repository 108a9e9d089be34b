"""Every screen's keys come from one table: its ``BINDINGS`` are its table's, so a key cannot
be bound without showing in the ``?`` list, or listed without being bound."""

from __future__ import annotations

import importlib
import pkgutil

import pytest
from textual.binding import Binding
from textual.dom import DOMNode
from textual.geometry import Region
from textual.widgets import Static

import heracles_tui
from heracles_tui.app import OperatorApp
from heracles_tui.console_app import ConsoleApp
from heracles_tui.key_table import Key, bindings, key, listed_keys
from heracles_tui.replay_app import replay_app
from heracles_tui.screens.help import HelpScreen
from heracles_tui.screens.keys import KeysScreen
from tests.tui.recorded import FIXTURE


def _ours(cls: type[DOMNode]) -> list[type[DOMNode]]:
    found = [c for c in cls.__subclasses__() if c.__module__.startswith("heracles_tui.")]
    return [*found, *(d for c in cls.__subclasses__() for d in _ours(c))]


def _screens() -> list[type[DOMNode]]:
    """Every app, screen and widget of the console (the CLI modules define none)."""
    for info in pkgutil.walk_packages(heracles_tui.__path__, prefix="heracles_tui."):
        if not info.name.startswith("heracles_tui.cli"):
            importlib.import_module(info.name)
    return sorted(set(_ours(DOMNode)), key=lambda c: c.__qualname__)


def test_the_screens_with_keys_are_found() -> None:
    names = {cls.__name__ for cls in _screens() if "BINDINGS" in cls.__dict__}
    assert {"ConsoleApp", "OperatorApp", "ReplayApp", "HelpScreen", "KeysScreen"} <= names
    assert "QuitScreen" in names


@pytest.mark.parametrize("screen", _screens(), ids=lambda c: c.__qualname__)
def test_a_screen_binds_exactly_the_keys_of_its_table(screen: type[DOMNode]) -> None:
    table = screen.__dict__.get("KEYS", ())
    assert screen.__dict__.get("BINDINGS", []) == bindings(table), (
        f"{screen.__qualname__} binds keys its KEYS table does not list; add them there"
    )


def test_the_console_lists_its_own_keys_then_the_shared_ones() -> None:
    listed = [row.names for row in listed_keys(OperatorApp)]
    assert listed == ["space, s", "a", "p", "n", "?", "c", "q", "v", "l", "Ctrl-Q, Ctrl-C"]
    assert listed_keys(ConsoleApp) == ConsoleApp.KEYS


def test_the_help_keys_listed_are_the_help_screens() -> None:
    assert OperatorApp.HELP_KEYS == HelpScreen.KEYS
    bound = {b.key for row in HelpScreen.KEYS for b in Binding.make_bindings(row.bindings)}
    assert {str(n) for n in range(10)} | {"enter", "backspace", "h", "y", "n", "escape"} <= bound


def test_a_row_names_its_keys_as_bound_unless_told() -> None:
    assert key("n,space", "next_mark", "on").names == "n, space"
    assert key("question_mark", "keys", "this list", names="?").names == "?"


def test_a_row_without_a_binding_is_refused() -> None:
    with pytest.raises(ValueError, match="binds no key"):
        Key((), "nothing", "")


@pytest.mark.anyio
async def test_question_mark_shows_every_key_of_the_replay() -> None:
    app = replay_app(FIXTURE)
    async with app.run_test(size=(100, 40)) as pilot:
        await pilot.press("question_mark")
        await pilot.pause()
        assert isinstance(app.screen, KeysScreen)
        shown = "\n".join(
            strip.text
            for static in app.screen.query(Static)
            for strip in static.render_lines(Region(0, 0, *static.size))
        )
        for row in listed_keys(type(app)):
            assert row.names in shown and row.meaning in shown
        closing = str(app.screen.query_one("#keys-dialog").border_subtitle)
        assert all(row.names in closing for row in KeysScreen.KEYS)
