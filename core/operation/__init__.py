"""Operating a mission, for every front end: the worlds a run opens, the view folded from its
events, the gate between decisions, what a help request offers, and recorded sessions read
back as a timeline with their map rebuilt. Nothing here draws: the console, the headless
printer and any later front end show what these compute."""
