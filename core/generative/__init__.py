"""The generative baselines of the paper's appendix: CMAS with one robot and ProgPrompt.

They do not score the decisions of S; the model writes its actions as new tokens
(:meth:`core.llm.backend.ScoringBackend.generate`). Each planner is one function from a
:class:`~core.generative.episode.GenerativeSetup` to a
:class:`~core.generative.episode.GenerativeOutcome` (:func:`core.generative.cmas.plan`,
:func:`core.generative.progprompt.plan`), run without help on the whole mission in English
with H = T_1 + ... + T_K steps, as SayCan is.
"""
