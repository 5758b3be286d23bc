"""The long robustness run of issue 8: thousands of generated faces through
the whole pipeline in strict mode, every invariant checked on each.

    python benchmarks/robustness.py --faces 10000 --workers 2 --json robustness.json
    python benchmarks/robustness.py --replay 1234          # one face, with its coordinates

Face ``i`` is family ``i mod 8`` of ``tests/robustness/strategies.py``
drawn from ``numpy.random.default_rng(i)``, then (from the same generator)
scaled by 1, 1e-3 or 1e4 and handed over as the built-in Shape, a shapely
polygon (faces of lines) or an OCC face in a tilted plane. Each face runs
in a worker process with a time limit; a face over it counts as a hang
(the worker is killed and replaced).

Checked on every face (``tests/robustness/invariants.py``): the pipeline
returns or raises a ``MedialCadError`` subclass, nothing else; the index
theorem; a valid decomposition tiles the face with 3- to 6-sided discs;
the mesh has no inverted quad and is conforming. Also, on every face that
got through stage 3, the same face with its loops started elsewhere and
with its loops reversed gives the same singularities; and on every
``--step-every``-th face the CLI run twice gives byte-identical STEP and
report files.
"""

from __future__ import annotations

import argparse
import collections
import json
import multiprocessing as mp
import os
import sys
import tempfile
import time
import traceback

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
if ROOT not in sys.path:
    sys.path.insert(0, ROOT)

SCALES = (1.0, 1e-3, 1e4)
TOLERANCE = 1e-3  # singularity positions, × the diagonal: sampling-level differences pass


def make_face(index: int):
    """(family, Shape, scale, input kind, Input) of face ``index``."""
    from tests.robustness import strategies as S

    families = sorted(S.FAMILIES)
    family = families[index % len(families)]
    src = S.RandomSource(index)
    shape = S.generate(family, src)
    scale = SCALES[src.integer(0, len(SCALES) - 1)]
    offset = (src.real(-2, 2) * scale, src.real(-2, 2) * scale)
    shape = S.scaled(shape, scale, offset)
    lines = all(type(c).__name__ == "Line" for lp in (shape.outer, *shape.holes) for c in lp)
    kinds = ["shape", "occ"] + (["shapely"] if lines else [])
    kind = kinds[src.integer(0, len(kinds) - 1)]
    frame = S.tilted_frame(src) if kind == "occ" else S.Frame()
    return family, shape, scale, kind, src, frame


def _restart_checks(shape, result, src, frame) -> list:
    """Violations of loop start / orientation independence (stage 1–3):
    ``result`` is the face's Partition, ``frame`` the plane the face was
    built in (an OCC face's singularities are compared in 3-D, which also
    checks the tilted OCC face against the flat built-in one)."""
    from tests.robustness import strategies as S
    from tests.robustness.invariants import STRICT, same_singularities
    from medial_cad import MedialCadError, partition

    n = 1 + len(shape.holes)
    out = []
    if result.boundary.frame != S.Frame() or frame != S.Frame():
        # the tilted OCC face against the flat built-in one, in 3-D; then the
        # loop changes against the flat one
        try:
            flat = partition(shape, options=STRICT)
        except MedialCadError as exc:
            return [f"tilt: the flat face is refused ({type(exc).__name__}) but the OCC face is not"]
        diff = same_singularities(result, flat, result.boundary.frame, frame, tol=TOLERANCE)
        if diff:
            out.append(f"tilt: {diff}")
        result = flat
    variants = {"start": S.restarted(shape, [src.integer(1, 7) for _ in range(n)], [False] * n),
                "orientation": S.restarted(shape, [0] * n, [True] * n, split_closed=False)}
    for what, variant in variants.items():
        try:
            other = partition(variant, options=STRICT)
        except MedialCadError as exc:
            out.append(f"{what}: the changed face is refused ({type(exc).__name__}) but the face is not")
            continue
        diff = same_singularities(result, other, tol=TOLERANCE)
        if diff:
            out.append(f"{what}: {diff}")
    return out


def _cli_twice(face_input, folder) -> str:
    """'' when two CLI runs on the face's STEP give identical bytes."""
    from medial_cad.cad.build import as_occ_face
    from medial_cad.cad.step import write_step
    from medial_cad.cli import main

    from medial_cad import MedialCadError

    src = os.path.join(folder, "in.step")
    try:
        occ_face = as_occ_face(face_input)
    except MedialCadError:
        return ""  # OCC will not make a valid face of these loops: there is no STEP to partition
    write_step(occ_face, src)
    outputs = []
    for run in (1, 2):
        step, report = os.path.join(folder, f"out{run}.step"), os.path.join(folder, f"out{run}.json")
        code = main(["partition", src, "-o", step, "--report", report, "--reproducible"])
        if code != 0:
            return f"CLI exit {code}"
        with open(step, "rb") as fh:
            s = fh.read()
        with open(report, "rb") as fh:
            r = fh.read().replace(f"out{run}".encode(), b"out")
        outputs.append((s, r))
    if outputs[0][0] != outputs[1][0]:
        return "STEP output differs between two runs"
    if outputs[0][1] != outputs[1][1]:
        return "report differs between two runs"
    return ""


def run_one(index: int, step_every: int, restart_every: int = 1) -> dict:
    """Everything about face ``index``; never raises. The loop start /
    orientation / tilt checks run on the faces among every ``restart_every``-th
    eight (all of them by default), the CLI twice on those among every
    ``step_every``-th eight (0: none)."""
    import contextlib
    import io

    from medial_cad import MedialCadError
    from tests.robustness import strategies as S
    from tests.robustness.invariants import InvariantViolation, Outcome, message_kind, run_face

    t = time.perf_counter()
    record = {"index": index}
    try:
        family, shape, scale, kind, src, frame = make_face(index)
        record.update(family=family, scale=scale, input=kind)
        try:
            face = S.as_input(shape, kind, frame).face
        except MedialCadError as exc:  # OCC's face builder refused the loops
            outcome = Outcome(type(exc).__name__, "OCC face builder: " + message_kind(exc))
        else:
            outcome = run_face(face)
        record.update(category="valid" if outcome.kind == "valid" else "refused", label=outcome.label)
        problems = []
        if outcome.result is not None and (index // 8) % restart_every == 0:
            problems += _restart_checks(shape, outcome.result, src, frame)
            record["restart_checked"] = True
        if step_every and (index // 8) % step_every == 0 and outcome.kind == "valid":
            with tempfile.TemporaryDirectory() as folder, contextlib.redirect_stdout(io.StringIO()):
                diff = _cli_twice(shape, folder)
            record["step_checked"] = True
            if diff:
                problems.append(f"determinism: {diff}")
        if problems:
            record.update(invariance=problems)
    except InvariantViolation as exc:
        record.update(category="violation", label=f"invariant: {' '.join(str(exc).split())}")
    except Exception as exc:  # noqa: BLE001 - what the run is looking for
        tb = traceback.extract_tb(exc.__traceback__)[-1]
        record.update(category="exception",
                      label=f"{type(exc).__name__}: {' '.join(str(exc).split())[:200]} "
                            f"({os.path.relpath(tb.filename, ROOT)}:{tb.lineno})")
    record["seconds"] = time.perf_counter() - t
    return record


def _worker(conn, step_every, restart_every):
    while True:
        index = conn.recv()
        if index is None:
            return
        conn.send(run_one(index, step_every, restart_every))


class _Pool:
    """Worker processes fed one face at a time; one that overruns the limit is killed."""

    def __init__(self, workers: int, limit: float, step_every: int, restart_every: int = 1):
        self.limit, self.step_every, self.restart_every = limit, step_every, restart_every
        self.ctx = mp.get_context("fork")
        self.slots = [self._start() for _ in range(workers)]

    def _start(self):
        parent, child = self.ctx.Pipe()
        proc = self.ctx.Process(target=_worker, args=(child, self.step_every, self.restart_every), daemon=True)
        proc.start()
        return {"proc": proc, "conn": parent, "task": None, "since": 0.0}

    def run(self, indices, report):
        todo = collections.deque(indices)
        busy = 0
        while todo or busy:
            for slot in self.slots:
                if slot["task"] is None and todo:
                    slot["task"], slot["since"] = todo.popleft(), time.perf_counter()
                    slot["conn"].send(slot["task"])
                    busy += 1
            mp.connection.wait([s["conn"] for s in self.slots if s["task"] is not None], timeout=1.0)
            for k, slot in enumerate(self.slots):
                if slot["task"] is None:
                    continue
                if slot["conn"].poll():
                    try:
                        report(slot["conn"].recv())
                    except EOFError:  # the worker died (a crash in C code)
                        report({"index": slot["task"], "category": "exception",
                                "label": f"worker died (exit code {slot['proc'].exitcode})", "seconds": 0.0})
                        self.slots[k] = self._start()
                    else:
                        slot["task"] = None
                    busy -= 1
                elif time.perf_counter() - slot["since"] > self.limit or not slot["proc"].is_alive():
                    hung = not slot["proc"].is_alive()
                    index = slot["task"]
                    slot["proc"].kill()  # only the worker this pool started
                    slot["proc"].join()
                    report({"index": index, "category": "exception" if hung else "timeout",
                            "label": "worker died" if hung else f"over the {self.limit:.0f} s time limit",
                            "seconds": time.perf_counter() - slot["since"]})
                    self.slots[k] = self._start()
                    busy -= 1

    def close(self):
        for slot in self.slots:
            slot["conn"].send(None)
            slot["proc"].join(timeout=10)


def summarise(records, seconds: float) -> dict:
    by_category = collections.Counter(r["category"] for r in records)
    labels = collections.Counter((r["category"], r["label"]) for r in records if r["category"] != "valid")
    invariance = collections.Counter(p.split(":")[0] for r in records for p in r.get("invariance", ()))
    times = sorted(r["seconds"] for r in records)
    return {
        "faces": len(records),
        "wall_seconds": seconds,
        "by_category": dict(by_category),
        "by_kind": [{"category": c, "label": lab, "count": n} for (c, lab), n in labels.most_common()],
        "invariance_violations": dict(invariance),
        "invariance_examples": [{"index": r["index"], "family": r.get("family"), "problems": r["invariance"]}
                                for r in records if r.get("invariance")][:50],
        "step_checked": sum(1 for r in records if r.get("step_checked")),
        "restart_checked": sum(1 for r in records if r.get("restart_checked")),
        "by_family": {f: dict(collections.Counter(r["category"] for r in records if r.get("family") == f))
                      for f in sorted({r.get("family") for r in records if r.get("family")})},
        "seconds_per_face": {"mean": sum(times) / max(len(times), 1),
                             "median": times[len(times) // 2] if times else 0.0,
                             "p99": times[int(0.99 * (len(times) - 1))] if times else 0.0,
                             "max": times[-1] if times else 0.0},
        "failures": [r for r in records if r["category"] in ("exception", "violation", "timeout")][:200],
    }


def _print_summary(s: dict) -> None:
    print(f"faces tried: {s['faces']}  (wall {s['wall_seconds']:.0f} s)")
    for cat in ("valid", "refused", "exception", "violation", "timeout"):
        print(f"  {cat:10s} {s['by_category'].get(cat, 0)}")
    print("outcomes by kind:")
    for row in s["by_kind"]:
        print(f"  {row['count']:6d}  {row['category']}: {row['label']}")
    print(f"loop start / orientation / determinism violations: {s['invariance_violations'] or 'none'}"
          f" (loops restarted on {s.get('restart_checked', 0)} faces, STEP + report checked twice on "
          f"{s['step_checked']} faces)")
    t = s["seconds_per_face"]
    print(f"seconds per face: mean {t['mean']:.3f}, median {t['median']:.3f}, p99 {t['p99']:.2f}, max {t['max']:.2f}")


def _replay(index: int) -> None:
    family, shape, scale, kind, _, frame = make_face(index)
    print(f"face {index}: {family} ({shape.name}), scale {scale:g}, input {kind}, frame {frame}")
    for name, loop in [("outer", shape.outer)] + [(f"hole {i}", h) for i, h in enumerate(shape.holes)]:
        print(name + ":")
        for c in loop:
            if type(c).__name__ == "Line":
                print(f"  Line({c.p0.tolist()!r}, {c.p1.tolist()!r})")
            else:
                print(f"  Arc({c.centre.tolist()!r}, {c.radius!r}, {c.start_angle!r}, {c.sweep!r})")
    print(run_one(index, step_every=1))


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--faces", type=int, default=10000)
    p.add_argument("--start", type=int, default=0, help="first face index")
    p.add_argument("--workers", type=int, default=2, help="at most 2 on a shared 2-core machine")
    p.add_argument("--time-limit", type=float, default=120.0, help="seconds per face before it counts as a hang")
    p.add_argument("--step-every", type=int, default=50, help="run the CLI twice on the valid faces among every N-th eight")
    p.add_argument("--restart-every", type=int, default=1,
                   help="loop start / orientation / tilt checks on the faces among every N-th eight")
    p.add_argument("--json", help="write the summary (and every failure) here")
    p.add_argument("--replay", type=int, help="print one face's coordinates and outcome")
    args = p.parse_args(argv)
    if args.replay is not None:
        _replay(args.replay)
        return 0
    os.environ.setdefault("OMP_NUM_THREADS", "1")
    records = []
    t0 = time.perf_counter()

    def report(record):
        records.append(record)
        if record["category"] in ("exception", "violation", "timeout") or record.get("invariance"):
            print(f"face {record['index']}: {record['category']}: {record.get('label')} "
                  f"{record.get('invariance', '')}", flush=True)
        if len(records) % 500 == 0:
            print(f"... {len(records)} faces, {time.perf_counter() - t0:.0f} s", flush=True)

    pool = _Pool(min(args.workers, 2), args.time_limit, args.step_every, args.restart_every)
    try:
        pool.run(range(args.start, args.start + args.faces), report)
    finally:
        pool.close()
    records.sort(key=lambda r: r["index"])
    summary = summarise(records, time.perf_counter() - t0)
    _print_summary(summary)
    if args.json:
        with open(args.json, "w", encoding="utf-8") as fh:
            json.dump(summary, fh, indent=1)
    bad = summary["by_category"].get("exception", 0) + summary["by_category"].get("violation", 0)
    return 1 if bad or summary["by_category"].get("timeout", 0) else 0


if __name__ == "__main__":
    sys.exit(main())
