"""Scenario files held out from training, to judge an adapted model on rooms it never saw."""
