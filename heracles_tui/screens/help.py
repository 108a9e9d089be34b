"""The help request: the robot's question and its prediction set, and the operator's answer.

Dismissed with a decision index, or None for a halt. Only decisions in C can be picked when
C holds several (a recorded answer must fit the set it was given for); when C is empty,
every decision is offered, best first. The box takes the place of the prediction-set pane
(``over``), so the sub-task, Sigma_unsafe and Sigma_unc stay in sight, and it shows the set
once, each decision's text wrapping under its own text, never under the numbers. Numbers
beyond 9 are typed digit by digit, Enter ending a number that could go on. Two answers are
confirmed first: a halt that leaves the planner no other sub-task (it ends the mission), and
a pick marked ⚠ (its precondition fails, or it completes a Sigma_unsafe predicate).
Meanwhile ``?`` lists the keys, ``c`` shows the calibration, ``v`` shows the mission, DFA,
map or events on a small terminal, and the mouse wheel scrolls the panes around the box.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import ClassVar

from rich.table import Table
from rich.text import Text
from textual import events
from textual.app import ComposeResult
from textual.binding import Binding, BindingType
from textual.containers import Vertical
from textual.errors import NoWidget
from textual.geometry import Region
from textual.reactive import reactive
from textual.screen import ModalScreen
from textual.widget import Widget
from textual.widgets import OptionList, Static
from textual.widgets.option_list import Option

from core.help import HelpRequest
from core.operation.digits import agreeing_decimals
from core.operation.offer import Row, halt_text, offered, question, rows, typed_pick
from heracles_tui.event_text import on_screen
from heracles_tui.flow import Flow, Item, words
from heracles_tui.key_table import Key, KeyTable, bindings, key
from heracles_tui.widgets.decisions import score_bar

BAR = 6
BARS_FROM = 50
"""A box at least this wide draws a bar beside each score; a narrower one gives the text
that room."""


def hint(keys: str, meaning: str) -> Item:
    """A hint whose key stays with the first word of its meaning on a line (with all of a
    meaning of three words or fewer)."""
    first, *rest = meaning.split()
    if len(rest) < 3:
        return (Text.assemble((keys, "bold"), " ", meaning),)
    return (Text.assemble((keys, "bold"), " ", first), *words(" ".join(rest)))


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
            "confirm a halt that ends the mission, or a pick marked ⚠",
            "confirm",
        ),
        key(
            "n,escape",
            "confirm(False)",
            "do not confirm it: back to the set",
            "back to the set",
            names="n, Esc",
        ),
        key("question_mark", "app.keys", "list the keys (the request waits)", "keys", names="?"),
        key(
            "c",
            "app.calibration",
            "the calibration behind the threshold (the request waits)",
            "calibration",
            show=False,
        ),
        key(
            "v",
            "app.next_side",
            "on a small terminal: show the mission, DFA, map or events",
            "mission/DFA/map/events",
        ),
        key("q", "app.quit_console", "quit (asks first)", "quit"),
    )
    BINDINGS: ClassVar[list[BindingType]] = bindings(KEYS)

    APP_ACTIONS: ClassVar[frozenset[str]] = frozenset(
        {"quit_console", "keys", "calibration", "next_side"}
    )
    """The app's actions this screen's keys still reach: q asks whether to quit, ? lists the
    keys, c shows the calibration, v changes the side pane."""

    typed: reactive[str] = reactive("")
    """The digits of a number being typed."""
    confirming: reactive[bool] = reactive(False, bindings=True)
    """Whether the operator must confirm: a halt that ends the mission, or ``pending``."""

    def __init__(
        self,
        request: HelpRequest,
        offer: tuple[Row, ...] | None = None,
        over: Callable[[], Region] | None = None,
        threshold: float | None = None,
        *,
        mission_step: int | None = None,
        whole_mission: bool = False,
    ) -> None:
        super().__init__()
        self.request = request
        self.threshold = threshold
        """1 - q_bar, drawn as a line between C and the rest; None: not known here."""
        self.choices = offered(request)
        self.offer = rows(request) if offer is None else offer
        self.over = over
        """Where on the screen the box goes (the prediction-set pane); None: centred."""
        self.mission_step = mission_step
        """The mission's step being decided (the plan's numbering); None: not known here."""
        self.whole_mission = whole_mission
        """Whether the planner plans the whole mission at once (KnowNo): no sub-task."""
        self.pending: int | None = None
        """The decision picked but marked ⚠, waiting for y; None while confirming a halt."""
        self.bars = True
        """Whether the rows draw score bars (the box is wide enough)."""

    def compose(self) -> ComposeResult:
        region = self.over() if self.over is not None else None
        self.bars = not region or region.width >= BARS_FROM
        with Vertical(id="help-dialog") as dialog:
            dialog.border_title = self._title(region.width if region else None)
            yield Static(question(self.request), id="help-why")
            yield Static(self._hints(), id="help-keys")
            yield OptionList(*self._options(), id="help-options")

    def _title(self, width: int | None) -> str:
        """``Help needed: pi1 step 2 (mission step 5)``, the sub-task's step and the
        mission's; shorter in a narrow box."""
        request = self.request
        mission = "" if self.mission_step is None else f"mission step {self.mission_step}"
        if self.whole_mission or not request.subtask:
            return f"Help needed: {mission or f'the mission, step {request.k + 1}'}"
        where = f"{request.subtask} step {request.k + 1}"
        title = f"Help needed: {where} ({mission})" if mission else f"Help needed: {where}"
        if width is not None and len(title) + 6 > width and mission:
            title = f"Help: {where}, {mission}"
        return title

    def on_mount(self) -> None:
        self.place()

    def on_resize(self) -> None:
        self.call_after_refresh(self.place)

    def place(self) -> None:
        """Lay the box over the region it replaces, when it has one."""
        if self.over is None or not self.is_mounted:
            return
        region = self.over()
        if not region:
            return
        self.styles.align = ("left", "top")
        dialog = self.query_one("#help-dialog")
        dialog.border_title = self._title(region.width)
        bars = region.width >= BARS_FROM
        if bars != self.bars:
            self.bars = bars
            options = self.query_one(OptionList)
            highlighted = options.highlighted
            options.clear_options()
            options.add_options(self._options())
            options.highlighted = highlighted
        dialog.add_class("anchored")
        dialog.styles.offset = (region.x, region.y)
        dialog.styles.width = region.width
        dialog.styles.height = region.height

    @property
    def hint_text(self) -> str:
        """The hints above the set, on one line."""
        return self._hints().plain

    def _hints(self) -> Flow:
        if self.confirming and self.pending is not None:
            doubt = next((r.caution for r in self.offer if r.index == self.pending), None)
            text = self.request.options[self.pending]
            return Flow(
                [
                    (Text("⚠", "bold red"), *words(on_screen(doubt or ""), "bold red")),
                    (*words(f"Pick {text!r} anyway?"),),
                    hint("y:", "pick it"),
                    hint("n / Esc:", "back to the set"),
                ]
            )
        if self.confirming:
            return Flow(
                [
                    (
                        Text("Halting ends the mission:", "bold red"),
                        *words("no other sub-task is left to try."),
                    ),
                    hint("y:", "halt and end it"),
                    hint("n / Esc:", "back to the set"),
                ]
            )
        count = len(self.choices)
        numbers = "1-9 or ↑↓ Enter:" if count <= 9 else f"1-{count} or ↑↓ Enter:"
        items = [hint(numbers, "pick")]
        if count > 9:
            items.append((*words("(Enter ends a typed number)", "dim"),))
        items.append(hint("h", halt_text(self.request, self.whole_mission)))
        items.append(hint("?", "keys"))
        if getattr(self.app, "compact", False):
            items.append(hint("v", "next pane"))
        if self.typed:
            items.append(
                (*words(f"Typed {self.typed}: Enter picks {self.typed}, or type another digit."),)
            )
        return Flow(items)

    def _options(self) -> list[Option]:
        members = self.request.members
        scores = self.request.probabilities
        threshold = self.threshold
        places = agreeing_decimals(threshold, scores, members)
        width = len(str(len(self.choices)))
        options = []
        for row in self.offer:
            if threshold is not None and members and not row.member and row.number is None:
                cells = (
                    Text(""),
                    Text(f"{threshold:.{places}f}", "yellow"),
                    Text("─" * BAR, "yellow"),
                    Text("threshold 1-q̄" if self.bars else "── threshold 1-q̄ ──", "yellow"),
                )
                line = _grid(width, places, cells, bars=self.bars)
                options.append(Option(line, id="threshold", disabled=True))
                threshold = None
            text = Text(row.text)
            if not row.member and self.threshold is None and members:
                text.append("  (outside C)", style="yellow")
            if row.caution is not None and row.number is not None:
                text.append(f"\n⚠ {on_screen(row.caution)}", style="bold red")
            cells = (
                Text("" if row.number is None else str(row.number), "bold"),
                Text(f"{row.score:.{places}f}", "bold" if row.number else "dim"),
                Text(score_bar(row.score, BAR), "green" if row.member else "dim"),
                text,
            )
            label = _grid(width, places, cells, bars=self.bars)
            key = str(row.index) if row.number is not None else f"out-{row.index}"
            options.append(Option(label, id=key, disabled=row.number is None))
        return options

    def watch_typed(self) -> None:
        self._show_hints()

    def watch_confirming(self) -> None:
        self._show_hints()

    def _show_hints(self) -> None:
        if self.is_mounted:
            self.query_one("#help-keys", Static).update(self._hints())

    def check_action(self, action: str, parameters: tuple[object, ...]) -> bool | None:
        """y and n answer a confirmation only; nothing else is picked meanwhile."""
        if action == "confirm":
            return self.confirming
        if action in ("digit", "enter", "erase", "halt"):
            return not self.confirming
        return True

    def on_option_list_option_selected(self, message: OptionList.OptionSelected) -> None:
        message.stop()
        if message.option.id is not None and message.option.id.isdigit():
            self._choose(int(message.option.id))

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
            self._choose(self.choices[number - 1])

    def _choose(self, index: int) -> None:
        """Answer with decision ``index``, or, when it is marked ⚠, ask first."""
        self.typed = ""
        if any(r.index == index and r.caution is not None for r in self.offer):
            self.pending = index
            self.confirming = True
            return
        self.dismiss(index)

    def action_halt(self) -> None:
        """Halt: no decision offered is right; asks first when the halt ends the mission."""
        if self.request.halt_ends_mission and not self.confirming:
            self.typed = ""
            self.pending = None
            self.confirming = True
            return
        self.dismiss(None)

    def action_confirm(self, yes: bool) -> None:
        """The answer to "halting ends the mission" or "pick it anyway?"."""
        self.confirming = False
        pending, self.pending = self.pending, None
        if yes:
            self.dismiss(pending)
        else:
            self._show_hints()

    def on_mouse_scroll_down(self, event: events.MouseScrollDown) -> None:
        self._scroll_under(event, down=True)

    def on_mouse_scroll_up(self, event: events.MouseScrollUp) -> None:
        self._scroll_under(event, down=False)

    def _scroll_under(self, event: events.MouseEvent, *, down: bool) -> None:
        """The wheel outside the box scrolls the pane under the pointer (the plan, the
        event log, the left column)."""
        if self.query_one("#help-dialog").region.contains(event.screen_x, event.screen_y):
            return
        stack = self.app.screen_stack
        below = stack.index(self) - 1 if self in stack else -1
        if below < 0:
            return
        try:
            found: Widget | None = stack[below].get_widget_at(event.screen_x, event.screen_y)[0]
        except NoWidget:
            return
        while found is not None and not found.allow_vertical_scroll:
            parent = found.parent
            found = parent if isinstance(parent, Widget) else None
        if found is not None:
            event.stop()
            if down:
                found.scroll_down()
            else:
                found.scroll_up()


def _grid(
    number_width: int, places: int, cells: tuple[Text, Text, Text, Text], *, bars: bool
) -> Table:
    """One row of the box: number, score and bar (when ``bars``) in fixed columns, the text
    wrapping in its own (a number at the start of a line is always a decision's)."""
    table = Table.grid(padding=(0, 1), expand=True)
    table.add_column(justify="right", no_wrap=True, width=number_width)
    table.add_column(justify="right", no_wrap=True, width=places + 2)
    if bars:
        table.add_column(no_wrap=True, width=BAR)
    table.add_column(ratio=1)
    number, score, bar, text = cells
    table.add_row(number, score, bar, text) if bars else table.add_row(number, score, text)
    return table
