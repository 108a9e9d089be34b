"""Goal grounding: a sub-task in the operator's own words, turned into a goal of the scenario.

The world judges a sub-task done by its goal (``deliver``, ``open``, ``at``, ``holding``,
``all``), so a free text needs one before it can be planned for. Grounding goes in three
steps, one module each:

1. :mod:`~core.goal_grounding.mentions`: which of the scenario's objects, places and
   containers the text names (a word that looks like a reference and matches nothing is a
   sentence naming it);
2. :mod:`~core.goal_grounding.candidates`: every goal over the mentioned things, each
   written as one canonical sentence;
3. :mod:`~core.goal_grounding.grounder`: the model scores which canonical sentence the text
   means, and a conformal threshold calibrated on (text, goal) pairs
   (:mod:`~core.goal_grounding.calibration`) turns the scores into a prediction set of goals
   that holds the meant goal with probability at least 1 - alpha (docs/grounding.md).
"""
