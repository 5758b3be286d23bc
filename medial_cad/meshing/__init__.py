"""Stages 5–6: templates, interval assignment and the block-structured quad mesh.

>>> import medial_cad
>>> from medial_cad.core import shapes
>>> mesh = medial_cad.mesh(shapes.rectangle(100, 25), size=5.0)
>>> mesh.quads.shape, [b.shape for b in mesh.sub_blocks]
((100, 4), [(20, 5)])
"""

from .errors import IntervalAssignmentError, MeshingError
from .api import mesh
from .intervals import IntervalAssignment, assign_intervals
from .quad_mesh import DEFAULT_SAGITTA, DEFAULT_RELATIVE_SIZE, QuadMesh, SubBlock, mesh_decomposition
from .sides import BlockSides, Edge, EdgeGraph, edge_graph
from .mesh_quality import MeshQuality, quality
from .templates import Template, TemplateKind, choose_templates

__all__ = [
    "mesh", "quality", "MeshQuality",
    "QuadMesh", "SubBlock", "mesh_decomposition", "DEFAULT_RELATIVE_SIZE", "DEFAULT_SAGITTA",
    "IntervalAssignment", "assign_intervals",
    "Edge", "BlockSides", "EdgeGraph", "edge_graph",
    "Template", "TemplateKind", "choose_templates",
    "MeshingError", "IntervalAssignmentError",
]
