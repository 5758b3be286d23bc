"""Speed of stage 1 + 2 (boundary + medial axis) against bare triangulations.

Run by hand:  python benchmarks/medial_axis.py [--sizes 1e3 1e4 1e5 1e6]

For each target sample count the plate with two holes is sampled at the
spacing that gives that many samples, then timed (best of a few runs):

* ``boundary``      Boundary.from_loops (sampling, feature-size rule)
* ``medial/scipy``  medial_axis with the default backend (Qhull)
* ``medial/triangle`` medial_axis with the optional Triangle backend
* bare triangulations of the same samples: Triangle's CDT, scipy's Delaunay
  (Qhull, as the default backend calls it: jittered, with far points),
  shapely's constrained_delaunay_triangles

Each size runs in a fresh process so its peak memory (ru_maxrss) is its own;
the compiled kernels (numba, optional) are loaded before timing. ``--first-call``
times a fresh process's first face instead (numba's import and, on a new
installation, its compiling).
"""

from __future__ import annotations

import argparse
import json
import subprocess
import sys
import time


def _best(fn, repeat):
    best = float("inf")
    out = None
    for _ in range(repeat):
        t = time.perf_counter()
        out = fn()
        best = min(best, time.perf_counter() - t)
    return best, out


def _has_triangle() -> bool:
    try:
        import triangle  # noqa: F401
    except ImportError:
        return False
    return True


def first_call() -> dict:
    """Seconds of a fresh process's first boundary + medial axis at 1e4
    samples (Triangle backend where there), and of the second."""
    t0 = time.perf_counter()
    import numpy as np

    from medial_cad import Options, medial_axis
    from medial_cad.core import jit, shapes

    opt = Options(backend="triangle") if _has_triangle() else Options()
    shape = shapes.plate_with_holes()
    spacing = (2 * (200 + 100) + 2 * 2 * np.pi * 20) / 10_000
    t1 = time.perf_counter()
    medial_axis(shape.boundary(spacing=spacing, options=opt), opt)
    t2 = time.perf_counter()
    medial_axis(shape.boundary(spacing=spacing, options=opt), opt)
    t3 = time.perf_counter()
    return {"import_s": t1 - t0, "first_s": t2 - t1, "second_s": t3 - t2, "kernels": jit.enabled()}


def run_one(n: int) -> dict:
    import resource

    import numpy as np

    from medial_cad import Options, medial_axis
    from medial_cad.core import shapes

    shape = shapes.plate_with_holes()
    perimeter = 2 * (200 + 100) + 2 * 2 * np.pi * 20
    # warm up: import numba and load the compiled kernels (medial_cad.core.jit)
    # before timing, as a long-running process would have them; their one-off
    # cost is reported by --first-call
    warm = Options(backend="triangle") if _has_triangle() else Options()
    medial_axis(shape.boundary(spacing=perimeter / 10_000, options=warm), warm)
    # best of several: this machine is shared, single runs are noisy
    repeat = 9 if n <= 10_000 else (5 if n <= 100_000 else 1)
    t_b, b = _best(lambda: shape.boundary(spacing=perimeter / n), repeat)
    row = {"target": n, "samples": len(b), "boundary_s": t_b}
    t, axis = _best(lambda: medial_axis(b), repeat)
    row["medial_scipy_s"] = t
    row["vertices"], row["edges"] = len(axis.vertices), len(axis.edges)
    try:
        import triangle

        fast = Options(backend="triangle")
        b_fast = b.replace(options=fast)
        row["medial_triangle_s"] = _best(lambda: medial_axis(b_fast, fast), repeat)[0]
        seg = np.column_stack([np.arange(len(b)), b.next_sample])
        row["bare_triangle_s"] = _best(
            lambda: triangle.triangulate({"vertices": b.points, "segments": seg}, "pQ"), repeat)[0]
    except ImportError:
        pass
    from medial_cad.core.triangulate import delaunay_simplices

    seg = np.column_stack([np.arange(len(b)), b.next_sample])
    row["bare_scipy_s"] = _best(lambda: delaunay_simplices(b.points, seg, "scipy"), repeat)[0]
    if n <= 100_000:
        import shapely

        row["bare_shapely_s"] = _best(lambda: shapely.constrained_delaunay_triangles(b.polygon), 1)[0]
    row["peak_rss_mb"] = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
    return row


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--sizes", nargs="+", type=float, default=[1e3, 1e4, 1e5, 1e6])
    ap.add_argument("--one", type=float, help=argparse.SUPPRESS)
    ap.add_argument("--first-call", action="store_true",
                    help="time a fresh process's first and second face at 1e4 samples instead")
    args = ap.parse_args(argv)
    if args.one:
        print(json.dumps(run_one(int(args.one))))
        return 0
    if args.first_call:
        print(json.dumps(first_call()))
        return 0
    cols = ["samples", "boundary_s", "medial_scipy_s", "medial_triangle_s", "bare_triangle_s",
            "bare_scipy_s", "bare_shapely_s", "peak_rss_mb"]
    print("| " + " | ".join(cols) + " | stage / bare Triangle (Triangle) | (default) |")
    print("|" + "---|" * (len(cols) + 2))
    for n in args.sizes:
        out = subprocess.run([sys.executable, __file__, "--one", str(n)], capture_output=True, text=True)
        if out.returncode:
            print(out.stderr, file=sys.stderr)
            return 1
        row = json.loads(out.stdout)
        ratio = " | "
        if "medial_triangle_s" in row:
            bare = row["bare_triangle_s"]
            ratio = (f"{(row['boundary_s'] + row['medial_triangle_s']) / bare:.1f}x | "
                     f"{(row['boundary_s'] + row['medial_scipy_s']) / bare:.1f}x")
        cells = []
        for c in cols:
            v = row.get(c, "")
            cells.append(f"{v:.3f}" if isinstance(v, float) else str(v))
        print("| " + " | ".join(cells) + f" | {ratio} |", flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
