"""Co-safe LTL over natural-language atoms (LTL-NL): syntax, automata and the symbolic planner."""
