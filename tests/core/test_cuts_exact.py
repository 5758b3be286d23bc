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


def _crosses_any_every_split(splits, points) -> bool:
    """crosses_any as it was: the overlay of every split with the polyline."""
    import shapely

    line = shapely.LineString(points)
    ends = shapely.MultiPoint([points[0], points[-1]]).buffer(1e-9 * max(line.length, 1e-300))
    return any(not shapely.LineString(sp.points).intersection(line).difference(ends).is_empty for sp in splits)


def test_crosses_any_is_the_overlay_of_every_split():
    """crosses_any overlays only the splits the exact predicate says the
    polyline meets: the same answer as overlaying all of them, on crossings,
    near misses, T ends on a split, shared ends and overlaps."""
    from medial_cad.core.blocks import Split
    from medial_cad.core.cuts import crosses_any

    rng = np.random.default_rng(5)
    answers = []
    for trial in range(300):
        splits = []
        for _ in range(rng.integers(1, 6)):
            pts = np.cumsum(rng.normal(size=(rng.integers(2, 5), 2)), axis=0)
            splits.append(Split(pts, None, None, "singularity"))
        host = splits[rng.integers(len(splits))].points
        k = rng.integers(len(host) - 1)
        on_host = host[k] + rng.uniform() * (host[k + 1] - host[k])
        starts = {0: rng.normal(size=2) * 3, 1: host[0], 2: on_host}  # free, a shared end, a T end
        start = starts[trial % 3]
        end = start + rng.normal(size=2) * (1e-6 if trial % 7 == 0 else 2.0)  # (some very short)
        points = np.array([start, 0.5 * (start + end) + rng.normal(size=2) * 0.1, end])
        if trial % 11 == 0:  # along a split segment: an overlap
            points = np.array([host[k], 0.5 * (host[k] + host[k + 1]), host[k + 1]])
        want = _crosses_any_every_split(splits, points)
        assert crosses_any(splits, points) is want
        answers.append(want)
    assert crosses_any([], np.array([[0.0, 0.0], [1.0, 1.0]])) is False
    assert 50 < sum(answers) < 250  # both answers, often
