"""The paper's faces meshed once per session, and the external tools the
export tests run (skipped when missing, failing instead when ``CI`` is set)."""

import functools
import os
import shutil

import pytest

import medial_cad
from medial_cad.core import shapes
from medial_cad.export import block_structure

FACES = {shape.name: shape for shape in shapes.paper_set()}
NAMES = sorted(FACES)


@functools.lru_cache(maxsize=None)
def meshed(name):
    """(partition, mesh, block structure) of a paper face at the default
    size. Default options: the aerofoil's mesh (2 folded quads, see
    tests/meshing) is still exported, so the writers are tested on it."""
    result = medial_cad.partition(FACES[name])
    mesh = medial_cad.mesh(result)
    return result, mesh, block_structure(mesh, result)


def need(program: str) -> str:
    """Path of an external program; skip without it, or fail under CI
    (where .ci/run installs it)."""
    path = shutil.which(program)
    if path is None:
        if os.environ.get("CI"):
            pytest.fail(f"{program} is not installed (CI installs it in .ci/run)")
        pytest.skip(f"{program} is not installed")
    return path
