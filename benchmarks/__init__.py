"""Benchmarks: commands that print figures (medians, side-by-side ratios), never pass/fail."""
