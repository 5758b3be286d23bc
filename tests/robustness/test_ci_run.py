"""Issue 8, the CI-sized run: 1 600 generated faces, 200 of each family,
through the long run's own machinery (``benchmarks/robustness.py``: two
worker processes, a time limit per face, every invariant of
``invariants.run_face`` in strict mode, built-in, shapely and tilted OCC
inputs at 1, 1e-3 and 1e4 scale).

Faces 100 000 to 101 599: deterministic (face ``i`` is drawn from
``numpy.random.default_rng(i)``) and disjoint from the long run's 0 to
9 999, so the two see different faces. The loop start / orientation / tilt
checks (three more partitions of a face) run on every third eight of faces,
534 of the 1 600 (a third of every family), to keep the run within about
four minutes on two cores; the long run checks every face. Any failing face
is replayed with ``python benchmarks/robustness.py --replay INDEX``.

``MEDIAL_CAD_CI_FACES`` changes the number of faces (0 skips the run).
"""

import os
import time

import pytest

from benchmarks import robustness as R

START = 100_000
FACES = int(os.environ.get("MEDIAL_CAD_CI_FACES", "1600"))
RESTART_EVERY = 3
TIME_LIMIT = 60.0  # seconds per face; the slowest faces take about 10


@pytest.mark.skipif(FACES <= 0, reason="MEDIAL_CAD_CI_FACES=0")
def test_ci_sized_run_keeps_every_invariant():
    records = []
    t = time.perf_counter()
    pool = R._Pool(2, TIME_LIMIT, step_every=0, restart_every=RESTART_EVERY)
    try:
        pool.run(range(START, START + FACES), records.append)
    finally:
        pool.close()
    summary = R.summarise(sorted(records, key=lambda r: r["index"]), time.perf_counter() - t)
    assert summary["faces"] == FACES
    bad = [f"face {r['index']} ({r.get('family')}): {r['category']}: {r.get('label')}"
           for r in summary["failures"]]
    bad += [f"face {r['index']} ({r['family']}): {'; '.join(r['problems'])}"
            for r in summary["invariance_examples"]]
    assert not bad, "\n".join(bad)
    counts = summary["by_family"]
    assert all(sum(counts[f].values()) == FACES // 8 for f in counts) and len(counts) == 8
    assert summary["restart_checked"] > 0
