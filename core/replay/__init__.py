"""Session logs played back: recorded scores, verified re-runs, and resumed runs.

- :mod:`core.replay.recording`: a log's header and events as a :class:`Recording`;
- :mod:`core.replay.scorer`: :class:`RecordedScorer`, the recorded scores as a back end;
- :mod:`core.replay.verify`: re-run a recording and compare every event;
- :mod:`core.replay.resume`: continue a killed run from its log.
"""
