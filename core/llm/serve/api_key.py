"""Where both ends of ``heracles serve`` read its API key from."""

API_KEY_VARIABLE = "HERACLES_API_KEY"
"""The environment variable ``heracles serve`` and the OpenAI back end read the key from."""
