"""step2's remembered pieces of the candidate search give what the code
they replace gave, bit for bit: the balance of a path point and the path
points clear of the splits (cuts.clear_mask), the length a spoke keeps."""

import numpy as np

from medial_cad.core import shapes
from medial_cad.core.cuts import clear_mask, split_lines
from medial_cad.core.decompose import decompose
from medial_cad.core.medial import medial_axis
from medial_cad.core.singularities import locate_singularities
from medial_cad.core.step2 import _balance, _clear_points, _length, _path_grid


def _reference_balance(q, pa, pb):
    """The closure _step2_candidates had: numpy scalars."""
    pax, pay, pbx, pby = (float(v) for v in (*pa, *pb))
    qx, qy = float(q[0]), float(q[1])
    da = np.float64(_length(qx - pax, qy - pay))
    db = np.float64(_length(qx - pbx, qy - pby))
    return abs(da - db) / max(da + db, 1e-300)


def test_balance_is_the_numpy_scalars_one():
    rng = np.random.default_rng(71)
    for r in range(20000):
        pa, pb = rng.standard_normal(2) * 10.0 ** rng.uniform(-3, 3), rng.standard_normal(2)
        q = rng.standard_normal(2) * 10.0 ** rng.uniform(-3, 3)
        if r % 50 == 0:
            q, pb = pa.copy(), pa.copy()  # both lengths 0: the 1e-300 floor
        got, want = _balance(q, (*pa.tolist(), *pb.tolist())), _reference_balance(q, pa, pb)
        assert type(got) is type(want) is np.float64 and got.tobytes() == want.tobytes()


def test_path_points_clear_of_splits_are_clear_masks():
    checked = 0
    for shape in shapes.paper_set():
        sing = locate_singularities(medial_axis(shape.boundary()))
        axis = sing.medial_axis
        splits = list(decompose(sing, strict=False).splits)
        lasting = {}
        for upto in sorted({0, 1, len(splits) // 2, len(splits)}):
            lines = split_lines(splits[:upto])
            for ei, e in enumerate(axis.edges):
                n = len(e.points)
                for lo, hi in ((1, n - 2), (0, n - 1), (1, min(3, n - 1)), (n // 2, n // 2)):
                    if hi < lo:
                        continue
                    for margin in (0.1, 0.05):
                        idx, clear = _clear_points(lines, e, ei, lo, hi, margin, lasting)
                        want = np.unique(np.round(np.linspace(lo, hi, min(hi - lo + 1, 24))).astype(int))
                        assert np.array_equal(idx, want)
                        assert np.array_equal(clear, clear_mask(lines, e, idx, margin=margin))
                        checked += 1
    assert checked > 500


def test_spoke_length_is_the_rays_past():
    """A spoke keeps |q − p| from q − p as an array; the ray measured it
    from the coordinates one by one: the same subtractions."""
    rng = np.random.default_rng(73)
    for _ in range(20000):
        q, p = (rng.standard_normal(2) * 10.0 ** rng.uniform(-4, 4) for _ in range(2))
        d = q - p
        assert _length(d[0], d[1]) == _length(q[0] - p[0], q[1] - p[1])



def test_path_grid_is_numpys_unique():
    for lo in range(0, 40):
        for hi in range(lo, 120):
            want = np.unique(np.round(np.linspace(lo, hi, min(hi - lo + 1, 24))).astype(int))
            got = _path_grid(lo, hi)
            assert got.dtype == want.dtype and np.array_equal(got, want)
