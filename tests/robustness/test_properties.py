"""Issue 8, CI-sized: every family of generated faces keeps the invariants
(``invariants.run_face``) in strict mode, as built-in faces, as shapely
polygons, and as OCC faces at 1e-3 and 1e4 scale in tilted planes.

Deterministic (``derandomize``); ``MEDIAL_CAD_EXAMPLES`` raises the number
of examples per test (``benchmarks/robustness.py`` is the long run).
"""

import os

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from medial_cad import MedialCadError
from tests.robustness import strategies as S
from tests.robustness.invariants import run_face

EXAMPLES = int(os.environ.get("MEDIAL_CAD_EXAMPLES", "12"))
CI = settings(max_examples=EXAMPLES, deadline=None, derandomize=True, database=None,
              suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large,
                                     HealthCheck.filter_too_much])


@pytest.mark.parametrize("family", sorted(S.FAMILIES))
def test_family_keeps_the_invariants(family):
    @CI
    @given(S.faces(family))
    def check(shape):
        run_face(shape)  # raises on anything but a result or a MedialCadError

    check()


@CI
@given(S.faces("simple_polygon") | S.faces("spiky_star") | S.faces("short_edges"))
def test_shapely_input_keeps_the_invariants(shape):
    run_face(S.as_input(shape, "shapely").face)


@pytest.mark.cad
@CI
@given(st.sampled_from(sorted(S.FAMILIES)).flatmap(S.faces), st.sampled_from([1e-3, 1e4]),
       st.integers(0, 2**32 - 1))
def test_tilted_occ_faces_at_small_and_large_scale(shape, scale, seed):
    pytest.importorskip("OCP")
    src = S.RandomSource(seed)
    face = S.scaled(shape, scale, (src.real(-3, 3) * scale, src.real(-3, 3) * scale))
    try:
        occ = S.as_input(face, "occ", S.tilted_frame(src)).face
    except MedialCadError:  # OCC's builder refuses edges below its precision (1e-7)
        return
    run_face(occ, mesh=False)
