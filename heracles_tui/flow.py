"""Text that wraps between items, never inside the part of an item that must stay whole.

Rich and Textual both break lines at any whitespace, a no-break space included, so a hint
like ``h halt: ...`` can end a line on ``h`` and start the next on ``halt``. :class:`Flow`
lays out items, each a sequence of pieces: a line breaks only between pieces (one space
apart) or between items (``gap`` spaces apart). A key and its first word form one piece,
as does each entry of the map's legend. A piece wider than the whole line is folded.
"""

from __future__ import annotations

from collections.abc import Iterator, Sequence

from rich.console import Console, ConsoleOptions, RenderResult
from rich.measure import Measurement
from rich.text import Text

Item = Sequence[Text]
"""One item: its pieces, in order; a line may break between two of them."""


def words(text: str, style: str = "") -> tuple[Text, ...]:
    """``text`` as pieces one word each (a line may break between any two)."""
    return tuple(Text(word, style=style) for word in text.split())


def flow_lines(items: Sequence[Item], width: int, gap: int = 3) -> list[Text]:
    """The items laid out in lines of at most ``width`` cells (a piece wider than that
    keeps a line of its own, to be folded)."""
    width = max(1, width)
    lines: list[Text] = []
    line = Text()
    for item in items:
        for position, piece in enumerate(item):
            if not line.cell_len:
                line.append_text(piece)
                continue
            space = " " if position else " " * gap
            if line.cell_len + len(space) + piece.cell_len <= width:
                line.append(space)
                line.append_text(piece)
            else:
                lines.append(line)
                line = piece.copy()
    if line.cell_len or not lines:
        lines.append(line)
    return lines


class Flow:
    """A Rich renderable of items wrapped by :func:`flow_lines` to the width it is given."""

    def __init__(self, items: Sequence[Item], gap: int = 3) -> None:
        self.items = tuple(tuple(item) for item in items if item)
        self.gap = gap

    @property
    def plain(self) -> str:
        """The text on one line: pieces one space apart, items ``gap`` spaces apart."""
        return (" " * self.gap).join(" ".join(p.plain for p in item) for item in self.items)

    def lines(self, width: int) -> list[Text]:
        """The lines at ``width`` cells."""
        return flow_lines(self.items, width, self.gap)

    def __rich_console__(self, console: Console, options: ConsoleOptions) -> RenderResult:
        yield from self._folded(options.max_width)

    def _folded(self, width: int) -> Iterator[Text]:
        for line in self.lines(width):
            line.overflow = "fold"
            yield line

    def __rich_measure__(self, console: Console, options: ConsoleOptions) -> Measurement:
        pieces = [piece.cell_len for item in self.items for piece in item] or [1]
        whole = max(line.cell_len for line in self.lines(10**6))
        return Measurement(min(max(pieces), options.max_width), min(whole, options.max_width))
