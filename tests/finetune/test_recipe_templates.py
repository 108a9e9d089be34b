"""The recipe trains with the adapted model's templates and the progress part."""

from __future__ import annotations

from core.finetune.recipe import templates
from core.llm import adapter
from core.prompt.builder import PARTS, load_templates


def test_the_recipe_templates_are_the_adapted_ones_with_progress() -> None:
    recipe, shipped = load_templates(templates()), load_templates(adapter.shipped() / "templates")
    assert {p: recipe.texts[p] for p in PARTS} == {p: shipped.texts[p] for p in PARTS}
    assert recipe.texts["progress"].strip() == "$progress"
