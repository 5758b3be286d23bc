import pytest

from medial_cad import Options

STRICT = Options(strict=True)


@pytest.fixture
def strict():
    """Options with every stage's self-checks on."""
    return STRICT
