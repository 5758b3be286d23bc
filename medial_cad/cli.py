"""The ``medial-cad`` command line.

Exit codes: 0 done, 2 bad input or options (a one-line message on stderr),
1 internal error.
"""

from __future__ import annotations

import argparse
import os
import sys

from .errors import MedialCadError

__all__ = ["main"]


class _UsageError(Exception):
    pass


class _Parser(argparse.ArgumentParser):
    def error(self, message):  # one line, exit 2, no usage dump
        raise _UsageError(message)


def _parser() -> argparse.ArgumentParser:
    p = _Parser(prog="medial-cad", description="Medial-axis block decompositions of planar CAD faces.")
    sub = p.add_subparsers(dest="command", metavar="COMMAND")
    demo = sub.add_parser("demo", help="run the pipeline on a built-in two-element aerofoil in a box",
                          description="Run the pipeline on a built-in two-element aerofoil in a box "
                                      "and write its pictures.")
    demo.add_argument("-o", "--output", default="medial_cad_demo", metavar="DIR",
                      help="folder for the outputs (created if missing; default: ./medial_cad_demo)")
    return p


def _demo(args) -> int:
    from .core import shapes
    from .pipeline import partition
    from .viz.plot import plot_medial_axis, plot_singularities

    out = args.output
    try:
        os.makedirs(out, exist_ok=True)
    except OSError as exc:
        raise MedialCadError(f"cannot create output folder {out}: {exc.strerror or exc}") from exc
    shape = shapes.two_element_aerofoil()
    result = partition(shape.boundary())
    axis, sing = result.medial_axis, result.singularities
    paths = [os.path.join(out, "medial_axis.png"), os.path.join(out, "singularities.png")]
    plot_medial_axis(axis, paths[0], title="two-element aerofoil in a box: medial axis")
    plot_singularities(sing, paths[1], title="two-element aerofoil in a box: singularities")
    print(f"medial axis of the two-element aerofoil: {len(axis.vertices)} vertices, "
          f"{len(axis.edges)} edges, {len(axis.boundary)} boundary samples")
    kinds = ", ".join(f"{k:+d} at ({x:.1f}, {y:.1f})" for k, (x, y) in zip(sing.types, sing.positions))
    print(f"singularities: {kinds or 'none'} (sum {sing.index_sum}; index theorem {sing.expected_index_sum})")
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
        return {"demo": _demo}[args.command](args)
    except _UsageError as exc:
        print(f"medial-cad: error: {exc}", file=sys.stderr)
        return 2
    except MedialCadError as exc:
        print(f"medial-cad: error: {exc}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:  # pragma: no cover
        return 130
    except Exception as exc:  # noqa: BLE001 - the CLI's last line of defence
        print(f"medial-cad: internal error: {type(exc).__name__}: {exc}", file=sys.stderr)
        return 1


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
