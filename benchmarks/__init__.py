"""Benchmarks: commands that measure and print figures (medians), never timed assertions."""
