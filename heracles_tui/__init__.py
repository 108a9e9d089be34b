"""The HERACLEs operator console: a Textual front end and a command line over ``core``."""
