"""Prompt construction for the LLM planner (paper parts A-E), from template files."""
