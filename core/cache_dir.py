"""Where HERACLEs keeps what it can rebuild: ``$XDG_CACHE_HOME/heracles`` or
``~/.cache/heracles`` (dequantised weights, scores, the LTL parser's tables)."""

from __future__ import annotations

import os
from pathlib import Path


def cache_root() -> Path:
    """The HERACLEs cache directory (not created here)."""
    base = os.environ.get("XDG_CACHE_HOME") or str(Path.home() / ".cache")
    return Path(base) / "heracles"
