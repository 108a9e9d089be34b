"""The operator screen's panels: each is given its state and renders it, nothing more."""
