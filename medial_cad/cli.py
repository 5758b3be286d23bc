"""The ``medial-cad`` command line.

Exit codes: 0 done, 2 bad input or options (a one-line message on stderr,
no output file left behind), 1 internal error.
"""

from __future__ import annotations

import argparse
import math
import os
import sys

from .errors import MedialCadError, WriteError

__all__ = ["main"]


class _UsageError(Exception):
    pass


class _Parser(argparse.ArgumentParser):
    def error(self, message):  # one line, exit 2, no usage dump
        raise _UsageError(message)


def _size(text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a length, got {text!r}") from None
    if not (math.isfinite(value) and value > 0):
        raise argparse.ArgumentTypeError(f"expected a positive length, got {text!r}")
    return value


def _parser() -> argparse.ArgumentParser:
    p = _Parser(prog="medial-cad", description="Medial-axis block decompositions of planar CAD faces.")
    sub = p.add_subparsers(dest="command", metavar="COMMAND")
    part = sub.add_parser(
        "partition", help="partition the planar faces of a STEP file into blocks",
        description="Read a STEP file, cut its planar faces into blocks along the medial axis "
                    "(faces of a solid are cut in place: it stays one solid) and write a STEP file "
                    "whose block faces are named face<i>_block<j>.")
    part.add_argument("input", metavar="IN.step", help="the STEP file to read")
    part.add_argument("-o", "--output", required=True, metavar="OUT.step",
                      help="the STEP file to write (.step or .stp)")
    part.add_argument("--face", type=int, nargs="+", action="extend", metavar="N",
                      help="face numbers to partition, from 1 as 'medial-cad info' lists them "
                           "(default: every planar face)")
    part.add_argument("--size", type=_size, metavar="H",
                      help="target quad size in model units, for --mesh and for the interval counts "
                           "--four-sided reports (default: 1/40 of each face's bounding-box diagonal)")
    part.add_argument("--spacing", type=_size, metavar="S",
                      help="largest boundary sample spacing for the medial axis, in model units "
                           "(default: 1%% of each face's diagonal; narrow gaps are sampled finer anyway)")
    part.add_argument("--four-sided", action="store_true",
                      help="also cut 3-, 5- and 6-sided blocks along their meshing templates (centre to "
                           "spoke ends), so every face is four-sided for mapped / transfinite meshing; "
                           "--report then lists each face's four corners and each curve's interval count")
    part.add_argument("--mesh", metavar="OUT.vtu|OUT.msh|OUT.inp",
                      help="also write the block-structured quad mesh of the faces, in model coordinates "
                           "(one file; quads tagged by face and block)")
    part.add_argument("--blocks", metavar="OUT.cgns|OUT.xyz|blockMeshDict|OUT.geo",
                      help="also write the mesh's structured blocks for CFD: CGNS zones with 1-to-1 interfaces "
                           "and a family per CAD edge, a Plot3D multiblock grid (Fortran unformatted, one cell "
                           "thick), an OpenFOAM blockMeshDict (2-D, one cell thick) or a gmsh .geo of "
                           "transfinite surfaces; coordinates in the face's plane (the report's frame); "
                           "one face (choose it with --face)")
    part.add_argument("--plot", metavar="OUT.png|OUT.svg", help="draw the decompositions")
    part.add_argument("--report", metavar="OUT.json",
                      help="write per-face corners, singularities, blocks, mesh quality and timings as JSON")
    part.add_argument("--reproducible", action="store_true",
                      help="byte-identical outputs for the same input: the STEP header's time stamp is "
                           "SOURCE_DATE_EPOCH (default 1970-01-01T00:00:00) and the report leaves timings out")
    info = sub.add_parser("info", help="list the faces of a STEP file",
                          description="One line per face: number, planar or not, area, holes, and "
                                      "the corners with their angles and corner patterns n_c.")
    info.add_argument("input", metavar="IN.step", help="the STEP file to read")
    demo = sub.add_parser("demo", help="run the pipeline on a built-in two-element aerofoil in a box",
                          description="Run the pipeline on a built-in two-element aerofoil in a box: "
                                      "write the partitioned STEP, pictures, the quad mesh (.vtu) and the "
                                      "report.")
    demo.add_argument("-o", "--output", default="medial_cad_demo", metavar="DIR",
                      help="folder for the outputs (created if missing; default: ./medial_cad_demo)")
    demo.add_argument("--size", type=_size, metavar="H",
                      help="target quad size (default: 1/40 of the face's bounding-box diagonal)")
    return p


class _Staged:
    """Outputs written to temporary files beside their targets, renamed into
    place together at the end; all removed if anything fails."""

    def __init__(self, paths):
        self.paths = [os.fspath(p) for p in paths]
        self.tmp = {}
        for p in self.paths:
            folder, name = os.path.split(os.path.abspath(p))
            base, ext = os.path.splitext(name)
            self.tmp[p] = os.path.join(folder, f".{base}.medial_cad-{os.getpid()}{ext}")

    def __getitem__(self, path):
        return self.tmp[os.fspath(path)]

    def __enter__(self):
        return self

    def __exit__(self, kind, exc, tb):
        try:
            if kind is None:
                for p in self.paths:
                    try:
                        os.replace(self.tmp[p], p)
                    except OSError as err:
                        raise WriteError(f"cannot write {p}: {err.strerror or err}") from None
        finally:
            for t in self.tmp.values():
                if os.path.exists(t):
                    os.remove(t)


def _check_output(path: str, extensions, what: str, source: str | None = None) -> str:
    ext = os.path.splitext(path)[1].lower()
    if ext not in extensions:
        raise _UsageError(f"{what} {path} must end in {' or '.join(extensions)}")
    folder = os.path.dirname(os.path.abspath(path))
    if not os.path.isdir(folder):
        raise WriteError(f"cannot write {path}: the folder {folder} does not exist")
    if not os.access(folder, os.W_OK) or (os.path.exists(path) and not os.access(path, os.W_OK)):
        raise WriteError(f"cannot write {path}: permission denied")
    if os.path.isdir(path):
        raise WriteError(f"cannot write {path}: it is a folder")
    if source is not None and os.path.abspath(path) == os.path.abspath(source):
        raise _UsageError(f"the output {path} would overwrite the input")
    return path


def _plot(shape_partition, path, title=None) -> None:
    from .viz.plot import _figure, plot_decomposition, save

    items = sorted(shape_partition.partitions.items())
    cols = min(3, len(items))
    rows = (len(items) + cols - 1) // cols
    import matplotlib.pyplot as plt

    _figure(None)  # selects the headless backend
    fig, axes = plt.subplots(rows, cols, figsize=(6 * cols, 4.5 * rows), dpi=110, squeeze=False)
    for ax, (i, result) in zip(axes.flat, items):
        d = result.decomposition
        state = "valid" if d.valid else f"{len(d.problems)} problem(s)"
        plot_decomposition(d, ax=ax, title=title or f"face {i}: {len(d.blocks)} blocks ({state})")
    for ax in list(axes.flat)[len(items):]:
        ax.set_axis_off()
    save(fig, path)


def _face_size(result, size):
    from .meshing.quad_mesh import DEFAULT_RELATIVE_SIZE

    return float(size) if size is not None else DEFAULT_RELATIVE_SIZE * result.boundary.diagonal


def _meshes(shape_partition, size) -> dict:
    """Face number -> its QuadMesh at ``size`` (or each face's default)."""
    out = {}
    for i, result in sorted(shape_partition.partitions.items()):
        try:
            out[i] = result.mesh(size=_face_size(result, size))
        except MedialCadError as exc:
            raise type(exc)(f"face {i} cannot be meshed: {exc}") from exc
    return out


def _write_mesh(shape_partition, meshes, path, target) -> None:
    from .meshing.export import FORMATS, write_meshes

    parts = [(meshes[i], shape_partition.partitions[i].boundary.frame, i) for i in sorted(meshes)]
    write_meshes(parts, path, FORMATS[os.path.splitext(target)[1].lower()])


def _check_blocks(path: str, source: str) -> str:
    from .export import block_format

    try:
        block_format(path)
    except WriteError as exc:
        raise _UsageError(str(exc)) from None
    return _check_output(path, (os.path.splitext(path)[1].lower(),), "the blocks file", source)


def _write_blocks(shape_partition, meshes, path, target) -> list:
    """Write the one face's block structure; its summary line."""
    from .export import block_format, write_blocks

    (i,) = shape_partition.partitions
    blocks = write_blocks(meshes[i], shape_partition.partitions[i], path, block_format(target))
    return [f"face {i} blocks: {len(blocks.zones)} zones, {len(blocks.interfaces) // 2} interfaces, "
            f"{len(blocks.patches)} boundary patches on {len(blocks.families)} CAD edges"]


def _report(shape_partition, source, output, meshes=None, size=None, timings=True) -> dict:
    from .report import face_report, four_sided_report, mesh_summary

    faces = []
    for i, result in sorted(shape_partition.partitions.items()):
        quality = mesh_summary(meshes[i], result.boundary) if meshes else None
        four = None
        if i in shape_partition.layouts:
            four = four_sided_report(i, result, shape_partition.sub_blocks[i], shape_partition.layouts[i],
                                     _face_size(result, size))
        faces.append(face_report(i, result, [b for b, _ in shape_partition.block_faces[i]], quality, four,
                                 timings=timings))
    return {"input": source, "output": output, "faces": faces, "problems": list(shape_partition.problems)}


def _summary(shape_partition, meshes=None) -> list:
    from .meshing.mesh_quality import quality

    lines = []
    for i, result in sorted(shape_partition.partitions.items()):
        d, sing = result.decomposition, result.singularities
        kinds = ", ".join(f"{k:+d}" for k in sing.types) or "none"
        state = "valid" if d.valid else "not all template-ready: " + "; ".join(d.problems)
        lines.append(f"face {i}: {len(d.blocks)} blocks, {len(shape_partition.block_faces[i])} faces, "
                     f"singularities {kinds} (sum {sing.index_sum}; index theorem {sing.expected_index_sum}); "
                     f"{state}")
        if meshes:
            q = quality(meshes[i], result.boundary)
            lines.append(f"face {i} mesh: {q.quads} quads, {len(q.irregular)} irregular interior vertices, "
                         f"scaled Jacobian min {q.min_scaled_jacobian:.3f} mean {q.mean_scaled_jacobian:.3f}, "
                         f"{q.inverted} inverted, {'conforming' if q.conforming else 'NOT conforming'}")
    return lines


def _partition(args) -> int:
    from .cad.step import partition_shape, read_step, write_step
    from .report import write_report

    outputs = [_check_output(args.output, (".step", ".stp"), "the output", args.input)]
    if args.plot:
        outputs.append(_check_output(args.plot, (".png", ".svg"), "the plot", args.input))
    if args.report:
        outputs.append(_check_output(args.report, (".json",), "the report", args.input))
    if args.mesh:
        outputs.append(_check_output(args.mesh, (".vtu", ".msh", ".inp"), "the mesh", args.input))
    if args.blocks:
        outputs.append(_check_blocks(args.blocks, args.input))
    if len({os.path.abspath(p) for p in outputs}) < len(outputs):
        raise _UsageError("two outputs have the same name")
    shape = read_step(args.input)
    result = partition_shape(shape, faces=args.face, spacing=args.spacing, four_sided=args.four_sided)
    if args.blocks and len(result.partitions) != 1:
        raise _UsageError(f"--blocks writes the blocks of one face; this file has {len(result.partitions)} "
                          "planar faces: choose one with --face N")
    meshes = _meshes(result, args.size) if args.mesh or args.blocks else None
    with _Staged(outputs) as staged:
        write_step(result.shape, staged[args.output], result.names,
                   timestamp=_source_date() if args.reproducible else None)
        if args.mesh:
            _write_mesh(result, meshes, staged[args.mesh], args.mesh)
        blocks = _write_blocks(result, meshes, staged[args.blocks], args.blocks) if args.blocks else []
        if args.plot:
            _plot(result, staged[args.plot])
        if args.report:
            write_report(_report(result, args.input, args.output, meshes, args.size,
                                 timings=not args.reproducible), staged[args.report])
    for line in _summary(result, meshes) + blocks + list(result.problems):
        print(line)
    for p in outputs:
        print(f"wrote {p}")
    return 0


def _source_date() -> str:
    """SOURCE_DATE_EPOCH (the reproducible-builds convention) as ISO 8601, UTC."""
    import datetime

    text = os.environ.get("SOURCE_DATE_EPOCH", "0")
    try:
        seconds = int(text)
    except ValueError:
        raise _UsageError(f"SOURCE_DATE_EPOCH must be whole seconds since 1970, got {text!r}") from None
    return datetime.datetime.fromtimestamp(seconds, datetime.timezone.utc).strftime("%Y-%m-%dT%H:%M:%S")


def _info(args) -> int:
    from .cad.step import is_planar, read_step, shape_faces
    from .core.boundary import Boundary

    shape = read_step(args.input)
    for i, face in enumerate(shape_faces(shape), 1):
        if not is_planar(face):
            from OCP.BRepGProp import BRepGProp
            from OCP.GProp import GProp_GProps

            props = GProp_GProps()
            BRepGProp.SurfaceProperties_s(face, props, 1e-9)
            print(f"face {i}: not planar, area {props.Mass():.6g}")
            continue
        b = Boundary.from_face(face)
        c = b.corners
        corners = ", ".join(f"({x:.4g}, {y:.4g}, {z:.4g}) {math.degrees(a):.1f}° n_c={n}"
                            for (x, y, z), a, n in zip(b.frame.to_3d(c.position), c.angle, c.n_c))
        print(f"face {i}: planar, area {b.area:.6g}, {b.n_holes} holes, {len(c)} corners"
              + (f": {corners}" if corners else ""))
    return 0


def _demo(args) -> int:
    from .cad.build import as_occ_face
    from .cad.step import partition_shape, write_step
    from .core import shapes
    from .report import write_report
    from .viz.plot import plot_medial_axis, plot_singularities

    out = args.output
    try:
        os.makedirs(out, exist_ok=True)
    except OSError as exc:
        raise MedialCadError(f"cannot create output folder {out}: {exc.strerror or exc}") from exc
    shape = shapes.two_element_aerofoil()
    face = as_occ_face(shape)
    result = partition_shape(face)
    part = result.partitions[1]
    axis, sing = part.medial_axis, part.singularities
    meshes = _meshes(result, args.size)
    names = ["medial_axis.png", "singularities.png", "decomposition.png", "two_element_aerofoil.step",
             "two_element_aerofoil_blocks.step", "two_element_aerofoil.vtu", "report.json"]
    paths = [os.path.join(out, n) for n in names]
    with _Staged(paths) as staged:
        plot_medial_axis(axis, staged[paths[0]], title="two-element aerofoil in a box: medial axis")
        plot_singularities(sing, staged[paths[1]], title="two-element aerofoil in a box: singularities")
        _plot(result, staged[paths[2]])
        write_step(face, staged[paths[3]])
        write_step(result.shape, staged[paths[4]], result.names)
        _write_mesh(result, meshes, staged[paths[5]], paths[5])
        write_report(_report(result, paths[3], paths[4], meshes, args.size), staged[paths[6]])
    print(f"medial axis of the two-element aerofoil: {len(axis.vertices)} vertices, "
          f"{len(axis.edges)} edges, {len(axis.boundary)} boundary samples")
    kinds = ", ".join(f"{k:+d} at ({x:.1f}, {y:.1f})" for k, (x, y) in zip(sing.types, sing.positions))
    print(f"singularities: {kinds or 'none'} (sum {sing.index_sum}; index theorem {sing.expected_index_sum})")
    for line in _summary(result, meshes):
        print(line)
    for p in paths:
        print(f"wrote {p}")
    return 0


def main(argv=None) -> int:
    parser = _parser()
    try:
        args = parser.parse_args(argv)
        if args.command is None:
            parser.print_help()
            return 2
        return {"partition": _partition, "info": _info, "demo": _demo}[args.command](args)
    except _UsageError as exc:
        print(f"medial-cad: error: {exc}", file=sys.stderr)
        return 2
    except MedialCadError as exc:
        print(f"medial-cad: error: {' '.join(str(exc).split())}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:  # pragma: no cover
        return 130
    except Exception as exc:  # noqa: BLE001 - the CLI's last line of defence
        print(f"medial-cad: internal error: {type(exc).__name__}: {' '.join(str(exc).split())}", file=sys.stderr)
        return 1


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
