"""A mission written in the console: its formula, a text for each atom, each text's goal.

The operator types a formula (Enter checks it: a syntax error shows with its caret, as
``heracles ltl`` prints it; a good formula shows its DFA as ``heracles ltl dfa`` draws it and
asks a text for each of its atoms). A text of the scenario's own takes its goal; any other is
grounded (Enter in it) exactly as ``heracles run --pred`` grounds one
(:mod:`core.goal_grounding.confirm`): the prediction set of goals shows with each goal's
score, the operator takes one (Enter on it) or writes the text anew, and a text the scenario
cannot satisfy shows the sentence naming the word. The model and the grounding calibration
load in a worker as soon as the screen opens. Ctrl-R (or the button) starts the mission once
every atom has its goal; the screen is dismissed with the :class:`WrittenMission`, or with
None on Escape.
"""

from __future__ import annotations

import threading
from dataclasses import dataclass
from typing import ClassVar

from rich.console import RenderableType
from rich.text import Text
from textual import on, work
from textual.app import ComposeResult
from textual.binding import BindingType
from textual.containers import Vertical, VerticalScroll
from textual.message import Message
from textual.screen import ModalScreen
from textual.widgets import Button, Footer, Input, OptionList, Static
from textual.widgets.option_list import Option
from textual.worker import get_current_worker

from core.errors import UserError
from core.goal_grounding.candidates import candidates_of, canonical_sentence
from core.goal_grounding.confirm import (
    Grounder,
    Taken,
    WrittenMission,
    offered_goals,
    prepare_grounder,
    set_heading,
    take,
    written_mission,
)
from core.goal_grounding.grounder import GoalGrounding
from core.llm.backend import ScoringBackend
from core.ltl.dfa import Dfa, build_dfa
from core.ltl.parser import parse
from core.ltl.printer import to_string
from core.scenario.model import Scenario
from core.session import predicate_by_text, scenario_predicates
from core.terminal_text import printable
from heracles_tui.cli.ltl_render import dfa_table
from heracles_tui.key_table import KeyTable, bindings, key

START_KEY = key("ctrl+r", "start", "start the mission once every atom has its goal", "start")

FORMULA_HINT = (
    "Formula: co-safe LTL over atom names, e.g. F a & (!a U b) (docs/ltl-syntax.md). "
    "Enter checks it."
)


class _ScreenClosedError(Exception):
    """The screen closed while its grounding was being calibrated."""


@dataclass
class GroundingStage(Message):
    """The grounder's preparation moved on (loading the model, calibrating grounding)."""

    text: str
    failed: bool = False


@dataclass
class TextGrounded(Message):
    """A text was grounded: its prediction set, or the sentence saying why it cannot be."""

    atom: str
    text: str
    result: GoalGrounding | str


def shown_message(message: str) -> Text:
    """A user error's message as ``heracles`` prints it, line by line (the caret under a
    formula's problem stays under it), with nothing in it acting on the terminal."""
    return Text("\n".join(printable(line) for line in message.split("\n")), style="red")


def ready_text(grounder: Grounder) -> str:
    """What the grounding is made with, once it is ready."""
    calibration = grounder.calibration
    return (
        f"Grounding with {printable(grounder.scorer.model)} at {1 - calibration.alpha:.0%}: "
        f"q_bar = {calibration.q_bar:.4f}."
    )


def offer_line(number: int, sentence: str, score: float, in_set: bool) -> Text:
    """One goal the operator may take: its number, score and canonical sentence."""
    line = Text.assemble((f"{number}. ", "bold"), (f"{score:.3f}  ", "cyan"), printable(sentence))
    if not in_set:
        line.append("  (outside the set)", style="dim")
    return line


class AtomRow(Vertical):
    """One atom of the formula: its text, and the goal found for it."""

    def __init__(self, atom: str, text: str, index: int) -> None:
        super().__init__(classes="atom-row")
        self.atom = atom
        self.text = text
        self.index = index

    def compose(self) -> ComposeResult:
        yield Static(Text.assemble((printable(self.atom), "bold"), " = the sub-task's text:"))
        yield Input(self.text, classes="atom-text")
        yield Static("", classes="atom-about")
        yield OptionList(classes="atom-goals")

    @property
    def typed(self) -> str:
        """The text as typed, without surrounding spaces."""
        return self.query_one(Input).value.strip()

    def about(self, content: RenderableType) -> None:
        """Say what became of the text."""
        self.query_one(".atom-about", Static).update(content)

    def offer(self, grounding: GoalGrounding | None) -> None:
        """List the goals to take from (none: hide the list)."""
        goals = self.query_one(OptionList)
        goals.clear_options()
        if grounding is None:
            goals.display = False
            return
        goals.add_options(
            Option(offer_line(g.number, g.sentence, g.score, g.in_set))
            for g in offered_goals(grounding)
        )
        goals.highlighted = 0
        goals.display = True


class NewMissionScreen(ModalScreen[WrittenMission | None]):
    """Write a mission over the scenario: formula, texts, goals; then start it."""

    DEFAULT_CSS = """
    NewMissionScreen {
        align: center middle;
    }
    #new-mission-dialog {
        width: 100%;
        max-width: 110;
        height: 1fr;
        border: thick $primary;
        border-title-align: center;
        border-title-style: bold;
        background: $surface;
        padding: 0 1;
    }
    #formula-check, #atoms, .atom-row, #grounder-state, #start-note {
        height: auto;
    }
    .atom-row {
        margin: 1 0 0 0;
    }
    .atom-goals {
        height: auto;
        max-height: 10;
    }
    #start {
        margin: 1 0 0 0;
    }
    """

    KEYS: ClassVar[KeyTable] = (
        START_KEY,
        key("escape", "cancel", "back, without a new mission", "back", names="Esc"),
    )
    BINDINGS: ClassVar[list[BindingType]] = bindings(KEYS)

    def __init__(
        self,
        scenario: Scenario,
        scorer: ScoringBackend,
        alpha: float,
        *,
        note: str = "",
        grounder: Grounder | None = None,
    ) -> None:
        """``alpha``: the grounding's level is 1 - alpha; ``note``: said above the start
        button (what starting does to a mission under way); ``grounder``: one already
        prepared (else the screen prepares one with ``scorer``)."""
        super().__init__()
        self.scenario = scenario
        self.scorer = scorer
        self.alpha = alpha
        self.note = note
        self.grounder = grounder
        self.formula: str | None = None
        """The formula last checked good; None while there is none."""
        self.dfa: Dfa | None = None
        self.groundings: dict[str, GoalGrounding] = {}
        """Each atom's last grounding, for the text it was made for."""
        self.taken: dict[str, Taken] = {}
        """The goals taken, by atom, each for the text its note names."""
        self._pending: dict[str, str] = {}
        """The text each atom is being grounded for, until its grounding comes."""
        self._scoring = threading.Lock()
        """One scoring at a time: the grounding workers share the scorer."""
        known, clashing = scenario_predicates(scenario)
        self._known_texts = {n: p.text for n, p in known.items() if n not in clashing}

    def compose(self) -> ComposeResult:
        with VerticalScroll(id="new-mission-dialog") as dialog:
            dialog.border_title = f"New mission in {printable(self.scenario.name)}"
            yield Static(FORMULA_HINT, classes="new-mission-hint")
            yield Input(placeholder="F a & (!a U b)", id="formula")
            yield Static("", id="formula-check")
            yield Vertical(id="atoms")
            yield Static("", id="grounder-state")
            yield Static(self.note, id="start-note")
            yield Button("Start the mission (Ctrl-R)", id="start", disabled=True)
        yield Footer()

    def on_mount(self) -> None:
        self.query_one("#formula", Input).focus()
        state = self.query_one("#grounder-state", Static)
        if self.grounder is None:
            state.update(Text(f"Loading {printable(self.scorer.model)} ...", style="dim"))
            self._prepare()
        else:
            state.update(Text(ready_text(self.grounder), style="dim"))

    # The formula

    @on(Input.Submitted, "#formula")
    async def check_formula(self, event: Input.Submitted) -> None:
        """Parse the formula and build its DFA; a syntax error shows with its caret."""
        check = self.query_one("#formula-check", Static)
        try:
            parsed = parse(event.value)
            dfa = build_dfa(parsed)
        except UserError as error:
            self.formula = self.dfa = None
            check.update(shown_message(error.message))
            await self._rows([])
            return
        self.formula, self.dfa = event.value, dfa
        check.update(dfa_table(dfa, title=f"DFA of {to_string(parsed)}"))
        await self._rows(list(dfa.aps))

    async def _rows(self, atoms: list[str]) -> None:
        """A row for each atom, keeping what was typed for an atom the formula still has."""
        place = self.query_one("#atoms", Vertical)
        typed = {row.atom: row.typed for row in place.query(AtomRow)}
        await place.remove_children()
        self.taken = {a: t for a, t in self.taken.items() if a in atoms}
        self.groundings = {a: g for a, g in self.groundings.items() if a in atoms}
        self._pending = {a: t for a, t in self._pending.items() if a in atoms}
        rows = [
            AtomRow(atom, typed.get(atom) or self._known_texts.get(atom, ""), index)
            for index, atom in enumerate(atoms)
        ]
        await place.mount_all(rows)
        for row in rows:
            grounding = self.groundings.get(row.atom)
            row.offer(grounding if grounding is not None and row.atom not in self.taken else None)
            self._describe(row)
        if rows:
            rows[0].query_one(Input).focus()
        self._update_start()

    # The texts

    def _row(self, atom: str) -> AtomRow | None:
        return next((r for r in self.query(AtomRow) if r.atom == atom), None)

    @on(Input.Changed, ".atom-text")
    def text_changed(self, event: Input.Changed) -> None:
        """What was found for another text no longer counts: a goal taken, the goals
        offered, a grounding under way."""
        row = next(a for a in event.input.ancestors if isinstance(a, AtomRow))
        text = row.typed
        taken = self.taken.get(row.atom)
        grounding = self.groundings.get(row.atom)
        stale = (
            (taken is not None and taken.note.text != text)
            or (grounding is not None and grounding.scores.text != text)
            or self._pending.get(row.atom, text) != text
        )
        if stale:
            self.taken.pop(row.atom, None)
            self.groundings.pop(row.atom, None)
            self._pending.pop(row.atom, None)
            row.offer(None)
            row.about(Text("Changed: Enter grounds the new text.", style="yellow"))
            self._update_start()

    @on(Input.Submitted, ".atom-text")
    def text_submitted(self, event: Input.Submitted) -> None:
        """The scenario's own text takes its goal; any other is grounded."""
        row = next(a for a in event.input.ancestors if isinstance(a, AtomRow))
        text = row.typed
        if not text:
            row.about(Text("Write what the robot should do for this atom.", style="red"))
            return
        own = predicate_by_text(self.scenario, text).goal
        if own is not None:
            self.taken.pop(row.atom, None)
            row.offer(None)
            self._describe(row)
            self._focus_after(row)
            return
        row.offer(None)
        try:
            candidates_of(self.scenario, text)  # a word the scenario lacks is said at once
        except UserError as error:
            self.groundings.pop(row.atom, None)
            row.about(shown_message(error.message))
            return
        self._pending[row.atom] = text
        self._ground(row.atom, text)
        if self.grounder is not None:
            row.about(Text("Grounding ...", style="yellow"))
            return
        row.about(Text("Grounding once the grounding is ready (below) ...", style="yellow"))
        self._focus_after(row)  # the next text can be written meanwhile

    def _describe(self, row: AtomRow) -> None:
        """Say where the row's goal comes from, if it has one."""
        text = row.typed
        if not text:
            row.about(Text("Type what the robot should do, then Enter.", style="dim"))
            return
        own = predicate_by_text(self.scenario, text).goal
        if own is not None:
            sentence = canonical_sentence(self.scenario, own)
            row.about(Text(f"✓ the scenario's own sub-task: {printable(sentence)}", style="green"))
        elif row.atom in self.taken and self.taken[row.atom].note.text == text:
            sentence = canonical_sentence(self.scenario, self.taken[row.atom].goal)
            row.about(Text(f"✓ goal taken: {printable(sentence)}", style="green"))
        elif self._pending.get(row.atom) == text:
            row.about(Text("Grounding ...", style="yellow"))
        else:
            row.about(Text("Enter grounds this text to a goal of the scenario.", style="dim"))

    def on_text_grounded(self, message: TextGrounded) -> None:
        row = self._row(message.atom)
        if row is None or row.typed != message.text:
            return  # the text changed meanwhile; Enter grounds the new one
        self._pending.pop(message.atom, None)
        # The goals take focus if the operator waits at this row, not where they type on.
        here = self.focused is None or row in self.focused.ancestors_with_self
        if isinstance(message.result, str):
            self.groundings.pop(message.atom, None)
            row.about(shown_message(message.result))
            if here:
                row.query_one(Input).focus()
            return
        grounding = message.result
        self.groundings[message.atom] = grounding
        choose = (
            "Enter takes it, or write the text anew"
            if grounding.proposed is not None
            else "choose one (↑ ↓, Enter), or write the text anew"
        )
        row.about(Text(f"The {set_heading(grounding)}: {choose}."))
        row.offer(grounding)
        if here:
            row.query_one(OptionList).focus()

    @on(OptionList.OptionSelected, ".atom-goals")
    def goal_chosen(self, event: OptionList.OptionSelected) -> None:
        """The operator took one of the goals offered."""
        row = next(a for a in event.option_list.ancestors if isinstance(a, AtomRow))
        grounding = self.groundings[row.atom]
        self.taken[row.atom] = take(row.atom, grounding, event.option_index + 1)
        row.offer(None)
        self._describe(row)
        self._focus_after(row)
        self._update_start()

    def _focus_after(self, row: AtomRow) -> None:
        """On to the next atom that waits for the operator (its text, or the goals offered
        for it), or to the start button when every atom has a goal; while the others are
        being grounded, focus stays."""
        rows = list(self.query(AtomRow))
        waiting = [r for r in rows if not self._has_goal(r) and r.atom not in self._pending]
        following = [r for r in waiting if r.index > row.index] or waiting
        if following:
            goals = following[0].query_one(OptionList)
            (goals if goals.display else following[0].query_one(Input)).focus()
        elif all(map(self._has_goal, rows)):
            self._update_start()
            self.query_one("#start", Button).focus()

    def _has_goal(self, row: AtomRow) -> bool:
        text = row.typed
        if not text:
            return False
        taken = self.taken.get(row.atom)
        return (taken is not None and taken.note.text == text) or (
            predicate_by_text(self.scenario, text).goal is not None
        )

    def _update_start(self) -> None:
        rows = list(self.query(AtomRow))
        ready = self.formula is not None and bool(rows) and all(map(self._has_goal, rows))
        self.query_one("#start", Button).disabled = not ready

    # The grounder, in workers

    @work(thread=True, exclusive=True, group="prepare", exit_on_error=False)
    def _prepare(self) -> None:
        """Load the model and the grounding calibration while the operator types."""
        self._grounder_ready()

    def _grounder_ready(self) -> Grounder | None:
        """The grounder, prepared now if it is not yet (in a worker thread); None, with the
        reason posted, when it cannot be."""
        worker = get_current_worker()
        with self._scoring:
            if self.grounder is not None or worker.is_cancelled:
                return self.grounder

            def progress(done: int, total: int) -> None:
                if worker.is_cancelled:  # the screen closed: the console must not wait
                    raise _ScreenClosedError
                self.post_message(GroundingStage(f"Calibrating goal grounding {done}/{total} ..."))

            try:
                self.grounder = prepare_grounder(self.scenario, self.scorer, self.alpha, progress)
            except _ScreenClosedError:
                return None
            except UserError as error:
                self.post_message(GroundingStage(error.message, failed=True))
                return None
        self.post_message(GroundingStage(ready_text(self.grounder)))
        return self.grounder

    @work(thread=True, group="ground", exit_on_error=False)
    def _ground(self, atom: str, text: str) -> None:
        """Ground one text (one scoring at a time) and post what came of it."""
        grounder = self._grounder_ready()
        if grounder is None:
            return
        with self._scoring:
            try:
                result: GoalGrounding | str = grounder.ground(text)
            except UserError as error:
                result = error.message
        self.post_message(TextGrounded(atom, text, result))

    def on_grounding_stage(self, message: GroundingStage) -> None:
        state = self.query_one("#grounder-state", Static)
        state.update(Text(message.text, style="red" if message.failed else "dim"))

    # Starting

    @on(Button.Pressed, "#start")
    def start_pressed(self) -> None:
        self.action_start()

    def action_start(self) -> None:
        """Dismiss with the mission, when every atom has its goal; else say what is missing."""
        note = self.query_one("#start-note", Static)
        if self.formula is None:
            note.update(Text("Write the formula first, and check it with Enter.", style="red"))
            self.query_one("#formula", Input).focus()
            return
        texts = {row.atom: row.typed for row in self.query(AtomRow)}
        try:
            written = written_mission(self.scenario, self.formula, texts, self.taken)
        except UserError as error:
            note.update(shown_message(error.message))
            return
        self.dismiss(written)

    def action_cancel(self) -> None:
        """Back without a new mission."""
        self.dismiss(None)
