"""Options of heracles run that are parsed before anything runs."""

from __future__ import annotations

import pytest

from core.errors import UserError
from heracles_tui.cli.run import named_predicates


def test_pred_options_are_name_equals_text() -> None:
    assert named_predicates(["a=Open the fridge", " b = x=y "]) == {
        "a": "Open the fridge",
        "b": "x=y",
    }
    for bad in ("a", "=text", "a= "):
        with pytest.raises(UserError, match="write NAME=TEXT"):
            named_predicates([bad])
    with pytest.raises(UserError, match="names a twice"):
        named_predicates(["a=x", "a=y"])
