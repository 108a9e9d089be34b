"""LLM confidence scores g(s | l): scoring modes, model back ends and their prompt sessions.

Start with :mod:`core.llm.backend` (the interface) and :mod:`core.llm.scoring_mode` (how
log-probabilities become confidences), then a back end:
:mod:`core.llm.transformers_backend` (local models, the embedded default) or
:mod:`core.llm.openai_backend` (an OpenAI-compatible completions server).
Prompts l(t) are built by :mod:`core.prompt.builder`.
"""
