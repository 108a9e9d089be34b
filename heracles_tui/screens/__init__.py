"""Questions to the operator: modal screens dismissed with the answer."""
