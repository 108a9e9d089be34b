"""The help request: the robot's prediction set, and the operator's pick or halt.

Dismissed with a decision index, or None for a halt. Only decisions in C can be picked when
C holds several (a recorded answer must fit the set it was given for); when C is empty,
every decision is offered, best first.
"""

from __future__ import annotations

from typing import ClassVar

from rich.text import Text
from textual.app import ComposeResult
from textual.binding import Binding, BindingType
from textual.containers import Vertical
from textual.screen import ModalScreen
from textual.widgets import OptionList, Static
from textual.widgets.option_list import Option

from core.events import HelpReason
from core.help import HelpRequest
from core.terminal_text import printable
from heracles_tui.widgets.decisions import score_bar


def offered(request: HelpRequest) -> tuple[int, ...]:
    """The decisions the operator may pick, in the order they are numbered."""
    if request.members:
        return request.members
    return tuple(sorted(range(len(request.options)), key=lambda i: (-request.probabilities[i], i)))


def why_help(request: HelpRequest) -> str:
    """Why the robot asks, and, once the sub-task is accomplished, what is left to do: a
    sub-task runs for its whole horizon, so the right decision after that is to idle."""
    if request.reason is HelpReason.EMPTY:
        why = "No decision is confident enough to enter the prediction set: choose any."
    else:
        why = f"The prediction set holds {len(request.members)} decisions: the LLM is unsure."
    if request.completed:
        left = request.remaining_steps
        why += (
            f" {request.subtask} is accomplished already; for this sub-task's last {left} "
            f"step{'' if left == 1 else 's'}, remain idle."
        )
    return why


class HelpScreen(ModalScreen[int | None]):
    """Asks the operator to pick a decision for the robot, or to halt the sub-task."""

    BINDINGS: ClassVar[list[BindingType]] = [
        *(Binding(str(n), f"pick({n})", f"pick {n}", show=False) for n in range(1, 10)),
        Binding("h", "halt", "halt"),
        Binding("q", "app.quit_console", "quit"),
    ]

    def __init__(self, request: HelpRequest) -> None:
        super().__init__()
        self.request = request
        self.choices = offered(request)

    def compose(self) -> ComposeResult:
        request = self.request
        with Vertical(id="help-dialog") as dialog:
            dialog.border_title = "Help needed"
            yield Static(
                Text.assemble(
                    ("Sub-task ", "dim"),
                    (printable(request.subtask), "bold green"),
                    f" {printable(request.subtask_text)}",
                    ("  step ", "dim"),
                    str(request.k + 1),
                ),
                id="help-task",
            )
            yield Static(Text(printable(why_help(request))), id="help-why")
            yield Static(
                "1-9 or ↑↓ Enter: pick   h: halt (the sub-task goes to Σ_unc and the planner "
                "proposes another)",
                id="help-keys",
            )
            yield OptionList(*self._options(), id="help-options")

    def _options(self) -> list[Option]:
        request = self.request
        options = []
        for number, index in enumerate(self.choices, start=1):
            score = request.probabilities[index]
            label = Text.assemble(
                (f"{number if number < 10 else ' '} ", "bold"),
                (f"{score:.3f} ", "bold"),
                (score_bar(score), "green" if index in request.members else "dim"),
                f" {printable(request.options[index])}",
            )
            if index not in request.members:
                label.append("  (outside C)", style="yellow")
            options.append(Option(label, id=str(index)))
        if request.members:
            outside = sorted(
                (i for i in range(len(request.options)) if i not in request.members),
                key=lambda i: (-request.probabilities[i], i),
            )
            for index in outside:
                score = request.probabilities[index]
                text = printable(request.options[index])
                label = Text(f"  {score:.3f} {score_bar(score)} {text}  (outside C)")
                options.append(Option(label, id=f"out-{index}", disabled=True))
        return options

    def on_option_list_option_selected(self, message: OptionList.OptionSelected) -> None:
        message.stop()
        if message.option.id is not None and message.option.id.isdigit():
            self.dismiss(int(message.option.id))

    def action_pick(self, number: int) -> None:
        """Pick the decision numbered ``number`` on the screen."""
        if 1 <= number <= len(self.choices):
            self.dismiss(self.choices[number - 1])

    def action_halt(self) -> None:
        """Halt: no decision offered is right."""
        self.dismiss(None)
