"""A face in a tilted plane partitions and meshes as it does in the XY plane
(found by the examples: a cut between two holes was refined to a sample
at its window's end, off the straight pair, and the mesh's interval
assignment became infeasible)."""

import numpy as np
import pytest

bd = pytest.importorskip("build123d")

import medial_cad  # noqa: E402


def _bracket(rotation):
    plane = bd.Plane.XY.rotated(rotation).offset(12)
    with bd.BuildSketch(plane) as sketch:
        bd.Rectangle(160, 80)
        with bd.Locations((-40, 0), (40, 0)):
            bd.Circle(15, mode=bd.Mode.SUBTRACT)
    return sketch.sketch.face()


def test_tilted_bracket_matches_the_flat_one():
    flat, tilted = (medial_cad.partition(_bracket(r)) for r in ((0, 0, 0), (20, -10, 35)))
    for result in (flat, tilted):
        assert result.decomposition.valid, result.decomposition.problems
    assert sorted(b.sides for b in tilted.blocks) == sorted(b.sides for b in flat.blocks) == [5] * 8
    # the cut between the holes is the straight pair of medial radii (θ_m = π)
    for result in (flat, tilted):
        between = [sp for sp in result.decomposition.splits
                   if len(sp.points) >= 3 and np.all(np.abs(sp.points[[0, -1], 0]) < 26)]
        assert between
        d = between[0].points[-1] - between[0].points[0]
        assert abs(d[1]) < 1e-6 * np.linalg.norm(d)
    a, b = flat.mesh(size=5.0), tilted.mesh(size=5.0)
    assert len(a.quads) == len(b.quads)
    qa, qb = (medial_cad.quality(m, r.boundary) for m, r in ((a, flat), (b, tilted)))
    assert qb.inverted == 0 and qb.min_scaled_jacobian == pytest.approx(qa.min_scaled_jacobian, abs=0.05)
