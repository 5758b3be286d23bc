"""Fig. 14: decompositions of the paper's faces, template lines dotted.

Run:  python examples/09_decompositions.py [OUT_DIR]

The decomposition (the paper's Algorithm 2) of every face of the paper's
set, on one page: splits from concave corners, splits that isolate
singularities, cuts that make every block a disc, and the dotted
midpoint-subdivision lines of the templates that mesh the blocks with 3, 5
or 6 sides. The faces are the built-in exact shapes handed to cadquery
(``cadquery.Face``); blocks come back as cadquery faces too.

Writes ``OUT_DIR/decompositions.png`` and ``.svg`` and prints, per face,
the blocks' side counts and whether every block balances the index theorem
(Σ k of the singularities inside = Σ (2 − n) over its corners − 4).
"""

import math
import pathlib
import sys

import cadquery as cq

import medial_cad
from medial_cad.cad.build import as_occ_face
from medial_cad.core import shapes
from medial_cad.core.isolate import block_index
from medial_cad.viz import plot_decomposition
from medial_cad.viz.figures import save_all


def faces() -> dict:
    return {shape.name: cq.Face(as_occ_face(shape)) for shape in shapes.paper_set()}


def main(out_dir="decompositions") -> dict:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    out = pathlib.Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    chosen = faces()
    cols = 4
    rows = math.ceil(len(chosen) / cols)
    fig, axes = plt.subplots(rows, cols, figsize=(4.2 * cols, 3.2 * rows), dpi=100, squeeze=False)
    found = {}
    for ax, (name, face) in zip(axes.ravel(), chosen.items()):
        result = medial_cad.partition(face)
        dec = result.decomposition
        sing = result.singularities
        balance = [block_index(blk, result.boundary) == int(sing.types[[j for j in blk.singularities
                                                                         if j not in dec.resolved]].sum())
                   for blk in dec.blocks]
        plot_decomposition(dec, ax=ax, title=f"{name}: {sorted(b.sides for b in dec.blocks)}")
        ax.title.set_fontsize(8)
        ax.set_xticks([])
        ax.set_yticks([])
        found[name] = {"partition": result, "balanced": balance}
        print(f"{name:22s} {len(dec.blocks):2d} blocks, sides {sorted(b.sides for b in dec.blocks)}, "
              f"valid {dec.valid}, every block balanced {all(balance)}")
    for ax in axes.ravel()[len(chosen):]:
        ax.set_axis_off()
    fig.suptitle("Fig. 14: decompositions (blocks coloured, splits bold, template lines dotted)")
    fig.tight_layout()
    save_all(fig, [out / "decompositions.png", out / "decompositions.svg"])
    return found


if __name__ == "__main__":
    main(*sys.argv[1:2])
