"""What training data to make: the recipe of :mod:`core.finetune.data`, without its machinery.

Kept apart from the data and from torch so that ``heracles finetune`` shows these defaults
without importing either.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass
from importlib import resources
from pathlib import Path

from core.errors import UserError
from core.seeds import TRAINING
from core.truth.predicate_kinds import Kind, Mix
from core.truth.vocabulary import phrasings

DIFFICULTY_MIX = (("easy", 0.25), ("medium", 0.3), ("hard", 0.45))
KIND_MIX: Mix = (
    (Kind.DELIVER, 0.45),
    (Kind.GROUP, 0.25),
    (Kind.OPEN, 0.1),
    (Kind.AT, 0.1),
    (Kind.HOLDING, 0.1),
)
"""The kinds of the drawn missions' predicates: every goal of the scenario language, groups
of two to four deliveries (to one place or several) most after single deliveries, since a
group's walk is where a sub-task must plan past its first delivery."""


def templates() -> Path:
    """The prompt templates the recipe trains with (``heracles finetune``'s default): the
    adapted model's (no worked examples, every object's place, marked where the robot
    stands) and, since session 12, the progress part (:mod:`core.prompt.progress`). The
    shipped adapter keeps the templates it was trained with in its own folder."""
    return Path(str(resources.files("core.finetune") / "templates"))


SLIP_SHARE = 0.1
"""Share of sub-task walks that also enter with a slip (a refused decision) before a step."""
GRAB_SHARE = 0.5
"""Share of sub-task walks that open a container and also enter with the slip of picking up
what lies in it."""
GROUNDINGS = 400
"""Training groundings (:mod:`core.finetune.groundings`) learnt beside the walks: each is a
short text (about a third of a walk's tokens), so 400 cost about an eighth of 1,250 walks'
training time."""
STANDING_WEIGHT = 3.0
"""How much likelier a mission's sub-task is to become its walk when its first decision acts
where the robot already stands (opens the fridge it is at, picks up the can there) rather than
going somewhere: the step adapter 7a2f got wrong on kitchen hard missions (docs/finetune.md)."""


@dataclass(frozen=True, slots=True)
class Recipe:
    """What training data to make: how many walks, from how many rooms, in which styles.

    ``mission_share`` is the share of walks in the whole-mission style; the sub-task walks
    are split evenly between padded and cut at the goal. ``shipped_share`` is the share of
    missions drawn over the kitchen and the city rather than generated rooms.
    """

    walks: int = 1250
    rooms: int = 150
    seed: int = TRAINING.default
    mission_share: float = 0.25
    shipped_share: float = 0.3
    kinds: Mix = KIND_MIX
    slip_share: float = SLIP_SHARE
    grab_share: float = GRAB_SHARE
    standing_weight: float = STANDING_WEIGHT
    groundings: int = GROUNDINGS
    """Training groundings; 0 trains planning only, as every adapter before session 14."""

    def __post_init__(self) -> None:
        if self.seed not in TRAINING:
            raise UserError(
                f"The training seed {self.seed} lies outside the training range "
                f"[{TRAINING.start}, {TRAINING.stop}) (core/seeds.py); pick one inside it."
            )
        if self.walks < 1 or self.rooms < 1:
            raise UserError("Training needs at least one walk and one room.")
        if self.groundings < 0:
            raise UserError("The number of training groundings cannot be negative.")

    def as_json(self) -> dict[str, object]:
        """The recipe as recorded in the adapter's manifest."""
        return {
            "walks": self.walks,
            "rooms": self.rooms,
            "seed": self.seed,
            "mission_share": self.mission_share,
            "shipped_share": self.shipped_share,
            "kinds": {kind.value: weight for kind, weight in self.kinds},
            "slip_share": self.slip_share,
            "grab_share": self.grab_share,
            "standing_weight": self.standing_weight,
            "groundings": self.groundings,
            "difficulty_mix": dict(DIFFICULTY_MIX),
            "phrasings": {
                kind: len(texts) for kind, texts in asdict(phrasings(held_out=False)).items()
            },
        }
