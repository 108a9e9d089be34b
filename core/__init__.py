"""HERACLEs planning library: LTL-NL missions, the symbolic planner, the world, LLM scoring
and conformal prediction. It has no user interface; front ends live in ``heracles_tui``."""

__version__ = "0.1.0"
