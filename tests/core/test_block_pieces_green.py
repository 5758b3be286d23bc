"""block_pieces._green_of gives Curve.green's value bit for bit."""

import numpy as np

from medial_cad.core import shapes
from medial_cad.core.block_pieces import _green_of
from medial_cad.core.geometry import Nurbs, Reversed


def test_green_of_matches_curve_green_bit_for_bit():
    rng = np.random.default_rng(7)
    faces = [s for s in shapes.paper_set() if s.name in ("two_element_aerofoil", "ellipse", "plate_with_holes")]
    nurbs = 0
    for shape in faces:
        for c in shape.boundary().curves:
            base = c.base if isinstance(c, Reversed) else c
            knots = np.unique(np.asarray(base.knots, float)) if isinstance(base, Nurbs) else np.array([c.t0, c.t1])
            nurbs += isinstance(base, Nurbs)
            ends = [(c.t0, c.t1), (c.t1, c.t0), (c.t0, c.t0)]
            ends += [tuple(rng.uniform(c.t0, c.t1, 2)) for _ in range(60)]
            ends += [tuple(rng.choice(knots, 2)) for _ in range(20)]  # on the knots
            for ta, tb in ends:
                assert _green_of(c, float(ta), float(tb)) == c.green(float(ta), float(tb))
    assert nurbs


def test_face_area_is_boundary_area():
    from medial_cad.core.block_pieces import face_area

    for shape in shapes.paper_set():
        fresh, primed = shape.boundary(), shape.boundary()
        value = face_area(primed)
        assert value == fresh.area == primed.area
        assert face_area(primed) == value
