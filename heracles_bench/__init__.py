"""Benchmarks: commands that print figures (medians, ratios), never timed assertions."""
