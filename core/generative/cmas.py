"""CMAS (Chen et al., 2023) with N = 1 robot: the model writes each next action as text.

The prompt is the shared one of the whole-mission baselines (parts A, B, E, the mission in
English as part C, and D), the same SayCan scores from, ending at ``Step 1:``. At every step
the model writes greedily up to the end of the line; the line must name a decision of S
(:func:`core.generative.episode.decision_named`), which is then carried out, and the prompt
grows by the decision and its perception feedback exactly as SayCan's does. A line that
names no decision is a hallucinated action and the plan fails there.
"""

from __future__ import annotations

from core.generative.episode import Episode, GenerativeOutcome, GenerativeSetup, decision_named

MAX_TOKENS = 16
"""Tokens one action may take: the longest decision text is under ten, and ``heracles
serve`` writes at most 16."""
STOP = ("\n",)
"""An action is one line."""


def plan(setup: GenerativeSetup) -> GenerativeOutcome:
    """Run CMAS on ``setup``'s mission, one written action a step, until it ends."""
    episode = Episode(setup)
    builder, mission = setup.builder, setup.mission
    prompt = builder.mission_prompt(setup.executor.state, mission.english)
    k = 0
    while episode.outcome is None:
        written = episode.generate(prompt, MAX_TOKENS, STOP).text
        decision = decision_named(written, setup.decisions)
        if decision is None:
            return episode.hallucinated(written)
        acted = episode.act(decision, written)
        if acted is not None:
            before, done = acted
            prompt += builder.step_text(k, decision, done.perception, before, done.state, goal=None)
            k += 1
    return episode.outcome
