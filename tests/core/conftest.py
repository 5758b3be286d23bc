"""Fixtures shared by the core tests."""

import pytest

from medial_cad.core import jit


@pytest.fixture
def kernels():
    """The numba kernels switched on for one test (their namespace), then
    back as they were."""
    before = jit.enabled()
    jit.enabled(True)
    yield jit.kernels()
    jit.enabled(before)
