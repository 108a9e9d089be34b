"""Scenario files: the typed model, YAML loading with located errors, the JSON Schema, and
seeded mission distributions."""
