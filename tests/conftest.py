"""Test-wide settings: no hypothesis deadlines, since these machines are shared and noisy."""

from hypothesis import settings

settings.register_profile("heracles", deadline=None)
settings.load_profile("heracles")
