"""What a command asks of a session's Foxglove view, known before anything loads; kept apart
from the view itself (:mod:`core.foxglove.view`), whose import brings in the SDK and the
world's builders, so that a command without a view never imports them."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path


@dataclass(frozen=True, slots=True)
class ViewRequest:
    """The sinks a command asks for, checked before anything loads."""

    live: tuple[str, int] | None = None
    """The live server's host and port (0: a free one); None: no live view."""
    mcap: Path | None = None
    """The MCAP file to record to; None: no recording."""

    def __bool__(self) -> bool:
        return self.live is not None or self.mcap is not None
