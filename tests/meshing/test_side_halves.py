"""templates.side_halves by plain float arithmetic: the halves numpy's
row norms and argmin gave (the code it replaced), on every paper face's
midpoint templates and on sides whose spoke end ties two vertices, is nan,
or is not a vertex."""

import numpy as np
import pytest

from medial_cad.core.fastnum import row_norms
from medial_cad.meshing import templates
from medial_cad.meshing.errors import MeshingError
from medial_cad.meshing.sides import BlockSides, EdgeGraph, _edge
from medial_cad.meshing.templates import TemplateKind, side_halves, template_layout

from .conftest import FACES, decomposed


def _reference(graph, sides, template) -> list:
    out = []
    for side, end in zip(sides.sides, template.spoke_ends):
        starts = [graph.edges[e].start if fw else graph.edges[e].end for e, fw in side]
        d = row_norms(graph.vertices[starts] - end)
        k = int(np.argmin(d))
        if k == 0 or d[k] > 1e-6 * max(graph.edges[side[0][0]].length, 1e-300):
            raise MeshingError(f"block {sides.block}: a spoke end is not a vertex inside its side")
        out.append((side[:k], side[k:]))
    return out


def _outcome(fn, *args):
    try:
        return fn(*args)
    except MeshingError as err:
        return str(err)


@pytest.mark.parametrize("name", sorted(FACES))
def test_side_halves_on_the_paper_faces(name):
    _, dec = decomposed(name)
    if not dec.valid:
        pytest.skip(f"{name}: decomposition not valid")
    layout = template_layout(dec)
    for sides, tpl in zip(layout.graph.blocks, layout.templates):
        if tpl.kind is TemplateKind.MIDPOINT:
            assert side_halves(layout.graph, sides, tpl) == _reference(layout.graph, sides, tpl)


def test_side_halves_on_made_up_sides():
    rng = np.random.default_rng(4)
    for trial in range(300):
        k = int(rng.integers(1, 6))
        vertices = rng.normal(size=(k + 1, 2)) * 10.0 ** rng.integers(-3, 4)
        if trial % 5 == 0:  # two starts at the same point: the first wins
            vertices[-1] = vertices[1]
        edges = tuple(_edge(i, i + 1, -1, float("nan"), float("nan"), vertices[i:i + 2], 0, 1.0) for i in range(k))
        side = tuple((i, True) for i in range(k))
        pick = int(rng.integers(0, k + 1))
        end = vertices[min(pick, k - 1)].copy()
        if trial % 7 == 1:
            end += 1e-3 * rng.normal(size=2)  # not a vertex
        if trial % 11 == 2:
            end[0] = np.nan
        if trial % 13 == 3:
            vertices[min(pick, k - 1), 1] = np.nan
        graph = EdgeGraph(vertices, edges, ())
        sides = BlockSides(0, np.zeros(1, dtype=np.int64), (side,))
        tpl = templates.Template(0, TemplateKind.MIDPOINT, 3, np.zeros(2), (), end[None, :])
        assert _outcome(side_halves, graph, sides, tpl) == _outcome(_reference, graph, sides, tpl)


def test_argmin_is_numpys():
    rng = np.random.default_rng(9)
    for _ in range(500):
        x = rng.integers(0, 4, size=int(rng.integers(1, 8))).astype(float)
        x[rng.random(len(x)) < 0.15] = np.nan
        assert templates._argmin(x.tolist()) == int(np.argmin(x))
