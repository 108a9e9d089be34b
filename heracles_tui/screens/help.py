"""The help request: the robot's question and its prediction set, and the operator's answer.

Dismissed with a decision index, or None for a halt. Only decisions in C can be picked when
C holds several (a recorded answer must fit the set it was given for); when C is empty,
every decision is offered, best first. The box takes the place of the prediction-set pane
(``over``), so the sub-task, Sigma_unsafe and Sigma_unc stay in sight, and it shows the set
once. Numbers beyond 9 are typed digit by digit, Enter ending a number that could go on. A
halt that leaves the planner no other sub-task ends the mission, so it is confirmed first.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import ClassVar

from rich.text import Text
from textual.app import ComposeResult
from textual.binding import Binding, BindingType
from textual.containers import Vertical
from textual.geometry import Region
from textual.reactive import reactive
from textual.screen import ModalScreen
from textual.widgets import OptionList, Static
from textual.widgets.option_list import Option

from core.help import HelpRequest
from heracles_tui.digits import agreeing_decimals
from heracles_tui.event_text import on_screen
from heracles_tui.key_table import Key, KeyTable, bindings, key
from heracles_tui.offer import Row, halt_text, offered, question, rows, typed_pick
from heracles_tui.widgets.decisions import score_bar


class HelpScreen(ModalScreen[int | None]):
    """Asks the operator to pick a decision for the robot, or to halt the sub-task."""

    KEYS: ClassVar[KeyTable] = (
        Key(
            tuple(Binding(str(n), f"digit({n})", show=False) for n in range(10)),
            "pick the decision with that number; from 10 on, type its digits",
            "1-9",
        ),
        key(
            "enter",
            "enter",
            "pick the highlighted decision (↑ ↓ move), or end a typed number",
            "pick",
            names="Enter",
            priority=True,
            show=False,
        ),
        key("backspace", "erase", "forget the number being typed", names="Backspace", show=False),
        key("h", "halt", "halt: the sub-task goes to Σ_unc, the planner proposes another", "halt"),
        key(
            "y",
            "confirm(True)",
            "confirm a halt that ends the mission: no other sub-task is left",
            "halt and end the mission",
        ),
        key(
            "n,escape",
            "confirm(False)",
            "do not confirm it: back to the set",
            "back to the set",
            names="n, Esc",
        ),
        key("q", "app.quit_console", "quit (asks first)", "quit"),
    )
    BINDINGS: ClassVar[list[BindingType]] = bindings(KEYS)

    APP_ACTIONS: ClassVar[frozenset[str]] = frozenset({"quit_console"})
    """The app's actions this screen's keys still reach (q asks whether to quit)."""

    typed: reactive[str] = reactive("")
    """The digits of a number being typed."""
    confirming: reactive[bool] = reactive(False, bindings=True)
    """Whether the operator pressed h and must confirm that halting ends the mission."""

    def __init__(
        self,
        request: HelpRequest,
        offer: tuple[Row, ...] | None = None,
        over: Callable[[], Region] | None = None,
        threshold: float | None = None,
    ) -> None:
        super().__init__()
        self.request = request
        self.threshold = threshold
        """1 - q_bar, drawn as a line between C and the rest; None: not known here."""
        self.choices = offered(request)
        self.offer = rows(request) if offer is None else offer
        self.over = over
        """Where on the screen the box goes (the prediction-set pane); None: centred."""

    def compose(self) -> ComposeResult:
        request = self.request
        with Vertical(id="help-dialog") as dialog:
            dialog.border_title = (
                f"Help needed: {request.subtask or 'the mission'}, step {request.k + 1}"
            )
            yield Static(question(request), id="help-why")
            yield Static(self._keys(), id="help-keys")
            yield OptionList(*self._options(), id="help-options")

    def on_mount(self) -> None:
        self._place()

    def on_resize(self) -> None:
        self.call_after_refresh(self._place)

    def _place(self) -> None:
        """Lay the box over the region it replaces, when it has one."""
        if self.over is None:
            return
        region = self.over()
        if not region:
            return
        self.styles.align = ("left", "top")
        dialog = self.query_one("#help-dialog")
        dialog.add_class("anchored")
        dialog.styles.offset = (region.x, region.y)
        dialog.styles.width = region.width
        dialog.styles.height = region.height

    def _keys(self) -> Text:
        if self.confirming:
            return Text.assemble(
                ("Halting ends the mission: ", "bold red"),
                "no other sub-task is left to try. ",
                ("y", "bold"),
                ": halt and end it   ",
                ("n", "bold"),
                " / Esc: back to the set",
            )
        count = len(self.choices)
        numbers = "1-9" if count <= 9 else f"1-{count} (Enter ends a number)"
        keys = Text.assemble((numbers, "bold"), " or ", ("↑↓ Enter", "bold"), ": pick   ")
        keys.append("h", "bold")
        keys.append(f" {halt_text(self.request)}")
        if self.typed:
            keys.append(f"\nTyped {self.typed}: Enter picks {self.typed}, or type another digit.")
        return keys

    def _options(self) -> list[Option]:
        members = self.request.members
        scores = self.request.probabilities
        threshold = self.threshold
        places = agreeing_decimals(threshold, scores, members)
        width = len(str(len(self.choices)))
        options = []
        for row in self.offer:
            if threshold is not None and members and not row.member and row.number is None:
                line = Text.assemble(
                    (f"{'':>{width}} {threshold:.{places}f} {'─' * 6} threshold 1-q̄", "yellow")
                )
                options.append(Option(line, id="threshold", disabled=True))
                threshold = None
            number = "" if row.number is None else str(row.number)
            label = Text.assemble(
                (f"{number:>{width}} ", "bold"),
                (f"{row.score:.{places}f} ", "bold" if row.number else "dim"),
                (score_bar(row.score, 6), "green" if row.member else "dim"),
                f" {row.text}",
            )
            if not row.member and self.threshold is None and members:
                label.append("  (outside C)", style="yellow")
            if row.caution is not None and row.number is not None:
                label.append(f"  ⚠ {on_screen(row.caution)}", style="bold red")
            key = str(row.index) if row.number is not None else f"out-{row.index}"
            options.append(Option(label, id=key, disabled=row.number is None))
        return options

    def watch_typed(self) -> None:
        self._show_keys()

    def watch_confirming(self) -> None:
        self._show_keys()

    def _show_keys(self) -> None:
        if self.is_mounted:
            self.query_one("#help-keys", Static).update(self._keys())

    def check_action(self, action: str, parameters: tuple[object, ...]) -> bool | None:
        """y and n answer the confirmation only; nothing else is picked meanwhile."""
        if action == "confirm":
            return self.confirming
        if action in ("digit", "enter", "erase", "halt"):
            return not self.confirming
        return True

    def on_option_list_option_selected(self, message: OptionList.OptionSelected) -> None:
        message.stop()
        if message.option.id is not None and message.option.id.isdigit():
            self.dismiss(int(message.option.id))

    def action_digit(self, digit: int) -> None:
        """Another digit of the number to pick; the pick happens once it is unambiguous."""
        typed = f"{self.typed}{digit}"
        try:
            number = typed_pick(typed, len(self.choices))
        except ValueError:
            self.typed = ""
            self.notify(f"No decision is numbered {typed}.", severity="warning")
            return
        if number is None:
            self.typed = typed
        else:
            self.action_pick(number)

    def action_enter(self) -> None:
        """Pick the number typed so far, or else the highlighted decision."""
        if self.typed:
            self.action_pick(int(self.typed))
        else:
            self.query_one(OptionList).action_select()

    def action_erase(self) -> None:
        """Forget the number being typed."""
        self.typed = ""

    def action_pick(self, number: int) -> None:
        """Pick the decision numbered ``number`` on the screen."""
        if 1 <= number <= len(self.choices):
            self.dismiss(self.choices[number - 1])

    def action_halt(self) -> None:
        """Halt: no decision offered is right; asks first when the halt ends the mission."""
        if self.request.halt_ends_mission and not self.confirming:
            self.typed = ""
            self.confirming = True
            return
        self.dismiss(None)

    def action_confirm(self, halt: bool) -> None:
        """The answer to "halting ends the mission": halt, or go back to the set."""
        self.confirming = False
        if halt:
            self.dismiss(None)
