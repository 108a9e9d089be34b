"""The embedded model, loaded once per test session (its first load also fills the cache).

One torch thread: on the shared 2-core test machines two OpenMP threads were 3-5x slower
than one whenever other jobs ran, and these tests only compare numbers, never time them.
"""

import pytest

from core.llm.transformers_backend import TransformersBackend


@pytest.fixture(scope="session")
def embedded_backend() -> TransformersBackend:
    backend = TransformersBackend(threads=1)
    backend.load()
    return backend
