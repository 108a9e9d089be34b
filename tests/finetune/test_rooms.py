"""Generated rooms: valid scenarios, reproducible, and written in the right vocabulary."""

from __future__ import annotations

from hypothesis import given, settings
from hypothesis import strategies as st

from core.finetune import rooms
from core.seeds import TRAINING
from core.truth.reachability import unreachable_locations
from core.truth.vocabulary import (
    CONTAINERS,
    DELIVERY_PHRASINGS,
    LETTERED,
    OBJECTS,
    PLACES,
)
from core.world.decisions import decisions


def _words(room_seed: int, held_out: bool) -> tuple[set[str], set[str], set[str]]:
    scenario = rooms.room(room_seed, held_out=held_out)
    containers = {c.name for c in scenario.containers}
    places = {loc.name for loc in scenario.locations} - containers
    return {o.label for o in scenario.objects}, places, containers


@settings(max_examples=25, deadline=None)
@given(st.integers(TRAINING.start, TRAINING.stop - 1), st.booleans())
def test_every_seed_gives_a_valid_room_in_its_own_vocabulary(seed: int, held_out: bool) -> None:
    labels, places, containers = _words(seed, held_out)
    part = "held_out" if held_out else "training"
    assert labels <= set(getattr(OBJECTS, part))
    assert places <= set(getattr(PLACES, part)) | set(getattr(LETTERED, part))
    assert containers <= set(getattr(CONTAINERS, part))
    scenario = rooms.room(seed, held_out=held_out)
    texts = [d.text for d in decisions(scenario)]
    assert len(texts) == len(set(texts)), "decision texts must differ"
    assert len(scenario.objects) >= 4 and len(scenario.locations) >= 3


def test_a_room_is_reproducible_from_its_seed() -> None:
    assert rooms.room(TRAINING.default) == rooms.room(TRAINING.default)
    assert rooms.room(TRAINING.default) != rooms.room(TRAINING.default + 1)


def test_some_rooms_box_a_place_in_with_unknown_obstacles() -> None:
    blocked = [s for s in range(TRAINING.default, TRAINING.default + 40) if rooms.room(s).obstacles]
    assert blocked, "about 30% of rooms should have a blockade"
    assert any(unreachable_locations(rooms.room(s)) for s in blocked)
    assert all(not o.known for s in blocked for o in rooms.room(s).obstacles)


def test_the_held_out_words_never_occur_among_the_training_words() -> None:
    for words in (OBJECTS, PLACES, LETTERED, CONTAINERS, DELIVERY_PHRASINGS):
        assert not set(words.training) & set(words.held_out)


def test_a_floor_too_small_for_three_places_grows_until_they_fit() -> None:
    """Seeds whose floor first fits only two places (found by the property test above) get
    a larger floor; the rooms that fit at once are unchanged, so training data stays."""
    for seed in (100040, 100581, 103209):
        scenario = rooms.room(seed, held_out=True)
        assert len(scenario.locations) >= 3
        assert len(scenario.objects) >= 4


def test_some_containers_stand_at_a_place_with_a_name_of_its_own() -> None:
    pairs = [
        (c.name, generated.location(c.location).name)
        for generated in (rooms.room(seed) for seed in range(100_000, 100_060))
        for c in generated.containers
    ]
    apart = [p for p in pairs if p[0] != p[1]]
    assert 0.2 < len(apart) / len(pairs) < 0.6
