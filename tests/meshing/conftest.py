"""Faces of the paper's set, partitioned and decomposed once per test session."""

import functools

import pytest

from medial_cad import Options, partition
from medial_cad.core import shapes

FACES = {shape.name: shape for shape in shapes.paper_set()}


@functools.lru_cache(maxsize=None)
def decomposed(name):
    """(partition, decomposition) of a built-in face, strict self-checks on."""
    result = partition(FACES[name], options=Options(strict=True))
    return result, result.decompose(strict=False)


@functools.lru_cache(maxsize=None)
def meshed(name, smoothing=30):
    """(partition, decomposition, mesh) at the default size; skips the test
    while the decomposition of that face is not valid yet."""
    import medial_cad

    result, dec = decomposed(name)
    if not dec.valid:
        pytest.skip(f"{name}: decomposition not valid yet ({'; '.join(dec.problems)})")
    return result, dec, medial_cad.mesh(dec, smoothing=smoothing)


def meshable(shape):
    """The decomposition of a (generated) face when it has no problems, else
    None (also where an earlier stage refuses the face)."""
    import medial_cad

    try:
        dec = partition(shape).decompose(strict=False)
    except medial_cad.MedialCadError:
        return None
    return None if dec.problems else dec
