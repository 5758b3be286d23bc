"""cuts' shortcuts give what the calls they replace give, bit for bit."""

import numpy as np

from medial_cad.core import shapes
from medial_cad.core.rays import _side_of


def test_side_of_is_evaluate_dot_normal():
    rng = np.random.default_rng(2)
    kinds = set()
    for shape in shapes.paper_set():
        b = shape.boundary()
        for crv in b.curves:
            kinds.add(type(crv).__name__)
            for _ in range(40):
                origin = rng.normal(size=2) * b.diagonal
                a = rng.uniform(0, 2 * np.pi)
                normal = np.array([-np.sin(a), np.cos(a)])
                side = _side_of(crv, origin, normal)
                for u in np.concatenate([rng.uniform(crv.t0, crv.t1, 3), [crv.t0, crv.t1]]):
                    u = np.float64(u)
                    assert side(u) == float((crv.evaluate(u)[0] - origin) @ normal)
    assert {"Line", "Arc"} <= kinds


def test_step2_theta_is_sample_cut_angle():
    """step 2 reads θ_m off the edge and makes sample_cut's Split only for
    a candidate that uses it: the angle must be sample_cut's own."""
    from medial_cad.core.cuts import sample_cut
    from medial_cad.core.medial import medial_axis

    seen = 0
    for shape in shapes.paper_set():
        for e in medial_axis(shape.boundary()).edges:
            for i in range(len(e.points)):
                theta = float(e.medial_angle[i])
                got = sample_cut(e, i, "singularity")[1]
                assert type(got) is float and np.float64(got).tobytes() == np.float64(theta).tobytes()
                seen += 1
    assert seen > 100
