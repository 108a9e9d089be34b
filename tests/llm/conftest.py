"""The embedded model, loaded once per test session (its first load also fills the cache)."""

import pytest

from core.llm.transformers_backend import TransformersBackend


@pytest.fixture(scope="session")
def embedded_backend() -> TransformersBackend:
    backend = TransformersBackend()
    backend.load()
    return backend
