"""The mission's state as JSON messages: the sub-task with Sigma_unsafe, the DFA's state,
Sigma_unc, the prediction set with every decision's score and the threshold, help requests
and their answers, the end, and every event as the session log writes it.

Each builder is pure; :data:`SCHEMAS` holds the JSON Schema of each kind of message, which
the channels carry so that a recording describes itself.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

from core.events import (
    DfaTransition,
    HelpAnswered,
    HelpRequested,
    MissionEnded,
    PredictionSetFormed,
    Scored,
    SubtaskAssigned,
    UncChanged,
    UncReason,
    mission_step,
)

Json = dict[str, Any]

_TEXTS: Json = {"type": "array", "items": {"type": "string"}}
_STEP: Json = {"type": "integer", "description": "The mission step (1 for the first decision)."}


def _object(description: str, **properties: Json) -> Json:
    return {
        "type": "object",
        "description": description,
        "properties": properties,
        "required": sorted(properties),
    }


_DECISION: Json = _object(
    "One decision of the step",
    index={"type": "integer"},
    text={"type": "string"},
    score={"type": "number", "description": "g(s | l(t)), the LLM's probability."},
    in_set={"type": "boolean"},
)

SCHEMAS: dict[str, Json] = {
    "subtask": _object(
        "The symbolic planner's pi_next and Sigma_unsafe for the DFA's current state",
        step=_STEP,
        pi_next={"type": "string"},
        text={"type": "string"},
        sigma_unsafe=_TEXTS,
        candidates=_TEXTS,
        dfa_state={"type": "string"},
        distance={"type": "integer", "description": "Steps from the DFA state to acceptance."},
    ),
    "dfa": _object(
        "The DFA's state after reading an executed step's letter",
        step=_STEP,
        state={"type": "string"},
        source={"type": "string"},
        letter=_TEXTS,
    ),
    "unc": _object(
        "Sigma_unc, the sub-tasks set aside, after one entered or left it",
        step=_STEP,
        sigma_unc={
            "type": "array",
            "items": _object(
                "A sub-task set aside", atom={"type": "string"}, reason={"type": "string"}
            ),
        },
        changed={"type": "string"},
        added={"type": "boolean"},
    ),
    "prediction_set": _object(
        "The prediction set C(l(t)) of one step, with every decision's score",
        step=_STEP,
        k={"type": "integer", "description": "The step within the sub-task."},
        threshold={"type": "number", "description": "1 - q_bar: a decision enters at or above."},
        members=_TEXTS,
        decisions={"type": "array", "items": _DECISION},
        model={"type": "string"},
    ),
    "help": _object(
        "A help request, or its answer",
        step=_STEP,
        kind={"type": "string", "enum": ["request", "answer"]},
        reason={"type": "string", "description": "Why help was asked (ambiguous or empty)."},
        members=_TEXTS,
        decision={"type": ["string", "null"], "description": "The answer; null for a halt."},
        who={"type": "string"},
    ),
    "end": _object(
        "The mission's end",
        step=_STEP,
        success={"type": "boolean"},
        steps={"type": "integer"},
        help_requests={"type": "integer"},
        reason={"type": "string"},
    ),
    "event": {
        "type": "object",
        "description": "An event as the session log writes it",
        "properties": {"type": {"type": "string"}, "t": {"type": "integer"}},
        "required": ["type", "t"],
    },
}
"""The JSON Schema of each kind of mission message, by kind."""


def subtask_message(event: SubtaskAssigned) -> Json:
    """pi_next with its text, Sigma_unsafe, the other candidates and the DFA's state."""
    return {
        "step": mission_step(event),
        "pi_next": event.next,
        "text": event.text,
        "sigma_unsafe": sorted(event.unsafe),
        "candidates": list(event.candidates),
        "dfa_state": event.dfa_state,
        "distance": event.distance,
    }


def dfa_message(event: DfaTransition) -> Json:
    """The DFA's state after a step, and the move that led there."""
    return {
        "step": mission_step(event),
        "state": event.target,
        "source": event.source,
        "letter": sorted(event.letter),
    }


def unc_message(unc: Sequence[tuple[str, UncReason]], event: UncChanged) -> Json:
    """Sigma_unc as it is after ``event`` (``unc``, in the order its sub-tasks entered)."""
    return {
        "step": mission_step(event),
        "sigma_unc": [{"atom": atom, "reason": str(reason)} for atom, reason in unc],
        "changed": event.atom,
        "added": event.added,
    }


def prediction_set_message(scored: Scored, formed: PredictionSetFormed) -> Json:
    """The step's prediction set, best first, and every decision with its score."""
    members = set(formed.members)
    return {
        "step": mission_step(formed),
        "k": formed.k,
        "threshold": formed.threshold,
        "members": [scored.options[i] for i in formed.members],
        "decisions": [
            {"index": i, "text": text, "score": score, "in_set": i in members}
            for i, (text, score) in enumerate(
                zip(scored.options, scored.probabilities, strict=True)
            )
        ],
        "model": scored.model,
    }


def help_message(options: Sequence[str], event: HelpRequested | HelpAnswered) -> Json:
    """A help request with the decisions it offers, or its answer (a decision or a halt)."""
    if isinstance(event, HelpRequested):
        return {
            "step": mission_step(event),
            "kind": "request",
            "reason": str(event.reason),
            "members": [options[i] for i in event.members],
            "decision": None,
            "who": "",
        }
    return {
        "step": mission_step(event),
        "kind": "answer",
        "reason": "",
        "members": [],
        "decision": None if event.decision is None else options[event.decision],
        "who": event.who,
    }


def end_message(event: MissionEnded) -> Json:
    """Whether the mission succeeded, after how many steps and help requests, and why."""
    return {
        "step": mission_step(event),
        "success": event.success,
        "steps": event.steps,
        "help_requests": event.help_requests,
        "reason": event.reason,
    }
