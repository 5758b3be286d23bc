"""The feature-size rule's fast path agrees with its definition."""

import numpy as np
import pytest

from medial_cad.core import sampling, shapes


@pytest.mark.parametrize("shape", [shapes.plate_with_holes(), shapes.two_element_aerofoil(),
                                   shapes.rounded_rectangle(fillet=0.5), shapes.l_shape(),
                                   shapes.indents()], ids=lambda s: s.name)
def test_thickness_within_matches_feature_targets(shape):
    b = shape.boundary()
    full = sampling.feature_targets(b) / (b.options.feature_fraction * 0.5)
    rng = np.random.default_rng(1)
    for reach in (np.full(len(b), 4 * b.spacing), rng.uniform(0.01, 8, len(b)) * b.spacing,
                  np.full(len(b), 1e3 * b.spacing)):
        got = sampling.thickness_within(b, reach)
        want = np.where(full < reach, full, np.inf)
        np.testing.assert_array_equal(got, want)


def test_thickness_within_crowded_samples_fall_back():
    # a tiny fillet: dozens of samples within reach of each other, more
    # than the nearest-neighbour rule looks at
    b = shapes.rounded_rectangle(fillet=0.05).boundary(spacing=5.0)
    full = sampling.feature_targets(b) / (b.options.feature_fraction * 0.5)
    reach = np.full(len(b), 20.0)
    assert (np.bincount(np.nonzero(np.linalg.norm(b.points[:, None] - b.points[None], axis=2) < 20)[0])
            > sampling.NEIGHBOURS).any()
    np.testing.assert_array_equal(sampling.thickness_within(b, reach), np.where(full < reach, full, np.inf))
    assert np.all(sampling.thickness_within(b, np.zeros(len(b))) == np.inf)
