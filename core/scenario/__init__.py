"""Scenario files: the typed model, YAML loading with located errors, and the JSON Schema.

May import ``core.ltl`` (a mission's formula is checked as it loads), ``core.errors``,
``core.terminal_text`` and the shipped ``scenarios``; nothing that is built on scenarios.
"""
