"""A scripted scoring back end for runner tests: it favours the options a script names.

For each task (the prompt's ``Task:`` or ``Mission:`` line) the script lists, decision by
decision across all the sessions on that task, the texts to favour: one name makes the LLM
confident, several make it torn between them, none makes it unsure of everything. Past the
end of its script a task favours idling. Test-only, like the deterministic scorer.
"""

from __future__ import annotations

import re
from collections.abc import Mapping, Sequence

from core.llm.backend import ScoringBackend, ScoringSession

Script = Mapping[str, Sequence[Sequence[str]]]


class ScriptedBackend(ScoringBackend):
    """Favoured options get log-likelihood 0, the others -6; unscripted steps favour idling."""

    def __init__(self, script: Script) -> None:
        self.script = script
        self.sessions: list[ScriptedSession] = []
        self.calls: dict[str, int] = {}
        self.scored_prompts: list[str] = []
        """The prompt of every scoring call, in order."""

    @property
    def model(self) -> str:
        return "scripted-test-scorer"

    @property
    def load_seconds(self) -> float | None:
        return 0.0

    def load(self) -> None:
        return None

    def open_session(self, prompt: str, *, cached: bool = True) -> ScoringSession:
        session = ScriptedSession(prompt, self)
        self.sessions.append(session)
        return session


class ScriptedSession(ScoringSession):
    def __init__(self, prompt: str, backend: ScriptedBackend) -> None:
        super().__init__("scripted-test-scorer", prompt)
        found = re.findall(r"^(?:Task|Mission): (.*)$", prompt, flags=re.M)
        self.task = found[-1].rstrip(".")
        self._backend = backend

    def continuation_logprobs(
        self, continuations: Sequence[str], *, suffix: str = ""
    ) -> tuple[tuple[float, ...], ...]:
        self._backend.scored_prompts.append(self._text + suffix)
        step = self._backend.calls.get(self.task, 0)
        self._backend.calls[self.task] = step + 1
        steps = self._backend.script.get(self.task, ())
        favoured = steps[step] if step < len(steps) else ("remain idle",)
        return tuple((0.0 if option.strip() in favoured else -6.0,) for option in continuations)
