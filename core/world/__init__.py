"""The symbolic world: decisions, state, skill effects, goals, ground truth, and the 2D grid
shared with the physical world."""
