"""Small graph helpers shared by the stages."""

from __future__ import annotations

import numpy as np

__all__ = ["components"]


def components(n: int, pairs) -> np.ndarray:
    """(n,) component label of each of ``n`` items joined by index ``pairs`` (k, 2)."""
    from scipy.sparse import coo_matrix
    from scipy.sparse.csgraph import connected_components

    from . import jit

    pairs = np.asarray(pairs, dtype=np.int64).reshape(-1, 2)
    K = jit.kernels(n)
    if K is not None:
        return K.components(n, np.ascontiguousarray(pairs))
    graph = coo_matrix((np.ones(len(pairs)), (pairs[:, 0], pairs[:, 1])), shape=(n, n))
    return connected_components(graph, directed=False)[1]
