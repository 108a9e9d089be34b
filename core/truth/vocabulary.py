"""The words generated rooms are made of, and the phrasings of their predicates.

Each list has a training part and a held-out part. Training rooms and missions use only the
training parts; the held-out parts never enter training and are what the held-out scenario
files (``heracles_bench/heldout``) are written with, so the adapted model is judged on objects,
places and phrasings it has never seen. The shipped kitchen and city keep their own words
and the phrasings of :data:`core.truth.predicate_kinds.DEFAULT` (both are trained on, with
fresh draws; their evaluation draws are kept out by :mod:`core.finetune.split`). Every kind
of predicate (:class:`core.truth.predicate_kinds.Kind`) has phrasings of its own.
"""

from __future__ import annotations

from dataclasses import dataclass

from core.truth.predicate_kinds import Phrasings


@dataclass(frozen=True, slots=True)
class Words:
    """One kind of word: the part training may use, and the part kept for evaluation."""

    training: tuple[str, ...]
    held_out: tuple[str, ...]


OBJECTS = Words(
    training=(
        "mug",
        "plate",
        "bowl",
        "spoon",
        "fork",
        "knife",
        "cup",
        "glass",
        "bottle",
        "jar",
        "book",
        "notebook",
        "stapler",
        "marker",
        "ruler",
        "folder",
        "laptop",
        "phone",
        "remote",
        "lamp",
        "pillow",
        "towel",
        "sponge",
        "soap",
        "brush",
        "comb",
        "wallet",
        "key",
        "hammer",
        "wrench",
        "screwdriver",
        "tape",
        "drill",
        "box",
        "crate",
        "bucket",
        "bag",
        "basket",
        "ball",
        "toy car",
        "doll",
        "puzzle",
        "banana",
        "orange",
        "lemon",
        "bread",
        "cheese",
        "milk carton",
        "juice box",
        "cereal box",
        "soda can",
        "tea tin",
        "flashlight",
        "battery",
        "helmet",
        "glove",
        "hat",
        "scarf",
        "umbrella",
        "candle",
        "vase",
        "plant",
        "clock",
        "camera",
        "speaker",
        "cable",
        "charger",
        "medkit",
        "water jug",
        "paint can",
        "traffic cone",
        "fire hydrant",
        "apple",
        "Coke can",
        "pen",
        "tin can",
        "water bottle",
    ),
    held_out=(
        "thermos",
        "kettle",
        "teapot",
        "ladle",
        "whisk",
        "blender",
        "toaster",
        "pliers",
        "saw",
        "chisel",
        "sandbag",
        "radio",
        "tablet",
        "headset",
        "binder",
        "globe",
        "trophy",
        "mitten",
        "boot",
        "backpack",
        "pear",
        "melon",
        "onion",
        "potato",
    ),
)

PLACES = Words(
    training=(
        "the desk",
        "the sink",
        "the sofa",
        "the bed",
        "the workbench",
        "the window",
        "the door",
        "the bookcase",
        "the stove",
        "the pantry",
        "the closet",
        "the bench",
        "the cart",
        "the pallet",
        "the loading dock",
        "the reception",
        "the printer",
        "the bin",
        "the porch",
        "the garage",
        "the hallway",
        "the storeroom",
        "the tool rack",
        "the coat rack",
        "the dresser",
        "the nightstand",
        "the island",
        "the bar",
        "the shower",
        "the laundry",
        "the office",
        "the lobby",
        "the depot",
        "the gate",
    ),
    held_out=(
        "the greenhouse",
        "the attic",
        "the mailroom",
        "the pharmacy",
        "the workshop",
        "the balcony",
        "the cellar",
        "the kiosk",
        "the checkpoint",
        "the archive",
        "the conservatory",
        "the foyer",
        "the boathouse",
        "the chapel",
    ),
)

LETTERED = Words(
    training=tuple(f"location {letter}" for letter in "ABCDEFGH"),
    held_out=tuple(f"{word} {letter}" for word in ("zone", "bay") for letter in "PQRS"),
)
"""Places named by a letter, as the paper's "location A"."""

CONTAINERS = Words(
    training=(
        "the fridge",
        "the drawer",
        "the cabinet",
        "the cupboard",
        "the locker",
        "the safe",
        "the chest",
        "the freezer",
        "the wardrobe",
        "the toolbox",
    ),
    held_out=("the crate lid", "the mailbox", "the oven", "the trunk"),
)

DELIVERY_PHRASINGS = Words(
    training=(
        "Deliver {object} to {place}",
        "Move {object} to {place}",
        "Bring {object} to {place}",
        "Take {object} to {place}",
        "Carry {object} to {place}",
        "Put {object} at {place}",
        "Place {object} at {place}",
        "Get {object} over to {place}",
        "Transport {object} to {place}",
        "Relocate {object} to {place}",
        "Drop {object} off at {place}",
        "Haul {object} to {place}",
        "Shift {object} to {place}",
        "Leave {object} at {place}",
        "Deliver {object} over to {place}",
        "Make sure {object} ends up at {place}",
        "To {place}, bring {object}",
        "{object} goes to {place}",
        "Have {object} brought to {place}",
        "Fetch {object} and leave it at {place}",
        "Bring {object} from {source} to {place}",
        "Take {object} from {source} over to {place}",
        "Move {object} out of {source} to {place}",
        "Please carry {object} to {place}",
    ),
    held_out=(
        "Convey {object} to {place}",
        "Ferry {object} across to {place}",
        "Set {object} down at {place}",
        "Get {object} to {place}",
        "{place} needs {object}; bring it there",
        "Could you move {object} from {source} to {place}",
        "Pick {object} up and drop it at {place}",
        "Return with {object} to {place}",
    ),
)
"""Ways of asking for a delivery; ``{source}`` is where the object starts."""

OPENING_PHRASINGS = Words(
    training=(
        "Open {container}",
        "Open up {container}",
        "Get {container} open",
        "Make sure {container} is open",
        "Swing {container} open",
        "Leave {container} open",
        "Have {container} opened",
        "Please open {container}",
    ),
    held_out=("Unlatch {container}", "Pull {container} open", "Unseal {container}"),
)
"""Ways of asking for a container to be opened (the held-out workshop's "Unlatch the oven")."""

GROUP_PHRASINGS = Words(
    training=(
        "Deliver {deliveries}, in any order",
        "Deliver {deliveries}",
        "Move {deliveries}",
        "Bring {deliveries}, in whichever order",
        "Take {deliveries}",
        "Carry {deliveries}, any order is fine",
        "Get {deliveries}",
        "Both deliveries: {deliveries}",
        "Relocate {deliveries}, in any order",
        "Make sure {deliveries} all end up there",
    ),
    held_out=(
        "Ferry {deliveries}, in either order",
        "Convey {deliveries}",
        "Sort these out: {deliveries}",
    ),
)
"""Ways of asking for several deliveries at once; ``{deliveries}`` lists "X to A and Y to B"."""

GROUP_ONE_PLACE_PHRASINGS = Words(
    training=(
        "Deliver {objects} to {place}",
        "Move {objects} to {place}",
        "Bring {objects} to {place}",
        "Take {objects} over to {place}",
        "Carry {objects} to {place}",
        "Put {objects} at {place}",
        "{objects} all go to {place}",
        "Collect {objects} at {place}",
        "Gather {objects} at {place}",
        "Get {objects} to {place}, in any order",
    ),
    held_out=(
        "Both {objects} go to {place}",
        "Round up {objects} at {place}",
        "Convey {objects} to {place}",
    ),
)
"""Ways of asking for several objects to go to one place; ``{objects}`` lists "X and Y"."""

AT_PHRASINGS = Words(
    training=(
        "Go to {place} and stay there",
        "Go to {place}",
        "Wait at {place}",
        "Be at {place}",
        "Park at {place}",
        "Move to {place} and wait",
        "Head to {place}",
        "Station yourself at {place}",
        "Drive to {place}",
        "Stand by at {place}",
    ),
    held_out=(
        "Report to {place}",
        "Stay put at {place}",
        "Make your way to {place}",
    ),
)
"""Ways of asking the robot to be somewhere (the ``at`` goal)."""

HOLDING_PHRASINGS = Words(
    training=(
        "Pick up {object} and keep holding it",
        "Pick up {object}",
        "Grab {object}",
        "Take {object} and hold on to it",
        "Hold {object}",
        "Get {object} in hand",
        "Fetch {object} and keep it",
        "Lift {object} and keep it",
        "Take hold of {object}",
        "Have {object} in the gripper",
    ),
    held_out=(
        "Keep hold of {object}",
        "Carry {object} around",
        "Take {object} and keep it",
    ),
)
"""Ways of asking the robot to hold an object (the ``holding`` goal)."""


def phrasings(*, held_out: bool) -> Phrasings:
    """Every kind's phrasings of one part: the training part, or the held-out one."""

    def part(words: Words) -> tuple[str, ...]:
        return words.held_out if held_out else words.training

    return Phrasings(
        deliver=part(DELIVERY_PHRASINGS),
        group=part(GROUP_PHRASINGS),
        group_one_place=part(GROUP_ONE_PLACE_PHRASINGS),
        open=part(OPENING_PHRASINGS),
        at=part(AT_PHRASINGS),
        holding=part(HOLDING_PHRASINGS),
    )
