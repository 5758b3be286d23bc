"""Chains of clusters between medial vertices, found with array operations
(used by :mod:`.medial_graph`).

Clusters of triangles are joined by gap *links*; a cluster with exactly two
links that is not a vertex is a point of a medial edge. Each medial edge is
a chain of links through such plain clusters, from a vertex to a vertex, or
a closed loop of plain clusters.

A link ``k`` is travelled as a *half-link* ``h = 2k + d``: ``d = 0`` from
``links[k, 0]`` to ``links[k, 1]``, ``d = 1`` back. At a plain cluster
every half-link has one successor (the cluster's other link, leaving it),
so one depth-first pass over the successor graph orders every chain.

The chains, their direction and their order are those of walking, for
every vertex cluster in increasing order and every link at it in
increasing order not used yet, through plain clusters to the next vertex;
then, for every link still unused in increasing order, round its loop
starting from its first cluster.
"""

from __future__ import annotations

import dataclasses

import numpy as np

from . import jit

__all__ = ["Chains", "walk_chains"]


@dataclasses.dataclass(frozen=True)
class Chains:
    """Chains as flat arrays.

    Attributes
    ----------
    start, end : (c,) int64
        First and last cluster of each chain (-1 for a closed loop).
    first, last : (c,) int64
        Its first and last half-link.
    offsets : (c + 1,) int64
        Path entries of chain ``i`` are ``offsets[i]:offsets[i + 1]``.
    cluster, h_in, h_out : (p,) int64
        Each path entry: a plain cluster, the half-link arriving at it and
        the half-link leaving it.
    """

    start: np.ndarray
    end: np.ndarray
    first: np.ndarray
    last: np.ndarray
    offsets: np.ndarray
    cluster: np.ndarray
    h_in: np.ndarray
    h_out: np.ndarray

    def __len__(self) -> int:
        return len(self.start)


def half_link_ends(links: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(2L,) tail and head cluster of every half-link."""
    tail = links.ravel()
    head = links[:, ::-1].ravel()
    return tail, head


def _dfs(succ: np.ndarray, starts: np.ndarray) -> np.ndarray:
    """Half-links in the order of following ``succ`` from each of ``starts``
    in turn (each start's run contiguous, runs in some order; a run stops
    at a half-link without successor or already visited)."""
    from scipy.sparse import csr_matrix
    from scipy.sparse.csgraph import depth_first_order

    n = len(succ)
    has = succ >= 0
    # a root (node n) joined to every start; every other node has at most
    # one successor, so the graph's rows are built directly
    indptr = np.concatenate([[0], np.cumsum(has), [int(has.sum()) + len(starts)]])
    indices = np.concatenate([succ[has], starts])
    graph = csr_matrix((np.ones(len(indices)), indices, indptr), shape=(n + 1, n + 1))
    return depth_first_order(graph, n, directed=True, return_predecessors=False)[1:].astype(np.int64)


def _runs(visit: np.ndarray, is_start: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Split a visit order at its starts: (first, last position) of every run."""
    cut = np.nonzero(is_start[visit])[0]
    return cut, np.append(cut[1:], len(visit))[:len(cut)] - 1


def walk_chains(links: np.ndarray, is_vertex: np.ndarray) -> Chains:
    """The chains of ``links`` (L, 2) between clusters with ``is_vertex``
    (see the module docstring)."""
    links = np.asarray(links, dtype=np.int64).reshape(-1, 2)
    n_links = len(links)
    empty = np.zeros(0, dtype=np.int64)
    if n_links == 0:
        return Chains(empty, empty, empty, empty, np.zeros(1, np.int64), empty, empty, empty)
    tail, head = half_link_ends(links)
    # end e = 2k + j is cluster links[k, j]; a plain cluster has two ends
    ends = links.ravel()
    K = jit.kernels(2 * n_links)
    if K is not None:
        lo, hi = K.plain_ends(ends, np.ascontiguousarray(is_vertex, dtype=bool), 2 * n_links)
    else:
        pe = np.nonzero(~is_vertex[ends])[0]
        lo = np.full(is_vertex.size, 2 * n_links, dtype=np.int64)
        hi = np.full(is_vertex.size, -1, dtype=np.int64)
        np.minimum.at(lo, ends[pe], pe)
        np.maximum.at(hi, ends[pe], pe)
    plain = np.nonzero(hi >= 0)[0]
    ea, eb = lo[plain], hi[plain]
    # successor of a half-link arriving at a plain cluster: the other link
    # leaving it. Arriving at end e = 2k + j means half-link 2k + (1 - j);
    # leaving from end e' = 2k' + j' is half-link 2k' + j'
    succ = np.full(2 * n_links, -1, dtype=np.int64)
    succ[ea ^ 1] = eb
    succ[eb ^ 1] = ea
    # every open chain is run from both ends; it starts at the end whose
    # (vertex, link) comes first
    cand = np.nonzero(is_vertex[tail])[0]
    key = np.full(2 * n_links, np.iinfo(np.int64).max)
    key[cand] = tail[cand] * n_links + (cand >> 1)
    is_start = np.zeros(2 * n_links, dtype=bool)
    is_start[cand] = True
    visit = K.follow(succ, cand) if K is not None else _dfs(succ, cand)
    a, z = _runs(visit, is_start)
    keep = np.nonzero(key[visit[a]] < key[visit[z] ^ 1])[0]
    keep = keep[np.argsort(key[visit[a[keep]]], kind="stable")]
    runs = [(a[keep], z[keep], visit)]
    # closed loops of plain clusters: each from its lowest link, from that
    # link's first cluster, in order of that link
    seen = np.zeros(2 * n_links, dtype=bool)
    seen[visit] = True
    rest = np.nonzero(~seen[0::2])[0]  # links on no open chain
    if len(rest):
        if K is not None:
            lowest = K.lowest_links(rest, succ, n_links)
            loop_visit = K.follow(succ, 2 * lowest)
        else:
            lowest = _lowest_links(rest, succ)
            loop_visit = _dfs(succ, 2 * lowest)
        is_start_loop = np.zeros(2 * n_links, dtype=bool)
        is_start_loop[2 * lowest] = True
        a, z = _runs(loop_visit, is_start_loop)
        o = np.argsort(loop_visit[a], kind="stable")
        runs.append((a[o], z[o], loop_visit))
    n_open = len(runs[0][0])
    seqs, lengths = [], []
    for a, z, vis in runs:
        # the runs in chain order, each a slice of its visit order
        ln = z - a + 1
        idx = np.repeat(a - np.concatenate([[0], np.cumsum(ln)[:-1]]), ln) + np.arange(int(ln.sum()))
        seqs.append(vis[idx])
        lengths.append(ln)
    seq = np.concatenate(seqs)
    seg_len = np.concatenate(lengths)
    n_chains = len(seg_len)
    closed = np.arange(n_chains) >= n_open
    seg_off = np.concatenate([[0], np.cumsum(seg_len)])
    first_h, last_h = seq[seg_off[:-1]], seq[seg_off[1:] - 1]
    # path entries: the cluster after each half-link but the last of its
    # chain; a loop also starts with its first cluster
    chain_of = np.repeat(np.arange(n_chains), seg_len)
    inner = np.ones(len(seq), dtype=bool)
    inner[seg_off[1:] - 1] = False
    pos = np.nonzero(inner)[0]
    e_cluster = head[seq[pos]]
    e_in = seq[pos]
    e_out = seq[pos + 1]
    e_chain = chain_of[pos]
    loops = np.nonzero(closed)[0]
    if len(loops):
        e_cluster = np.concatenate([tail[first_h[loops]], e_cluster])
        e_in = np.concatenate([last_h[loops], e_in])
        e_out = np.concatenate([first_h[loops], e_out])
        # each loop's extra entry goes first in its chain
        e_chain = np.concatenate([loops, e_chain])
        e_rank = np.concatenate([np.full(len(loops), -1), pos])
        o = np.lexsort((e_rank, e_chain))
        e_cluster, e_in, e_out, e_chain = e_cluster[o], e_in[o], e_out[o], e_chain[o]
    offsets = np.searchsorted(e_chain, np.arange(n_chains + 1))
    start = np.where(closed, -1, tail[first_h])
    end = np.where(closed, -1, head[last_h])
    return Chains(start.astype(np.int64), end.astype(np.int64), first_h, last_h,
                  offsets.astype(np.int64), e_cluster, e_in, e_out)


def _lowest_links(links_left: np.ndarray, succ: np.ndarray) -> np.ndarray:
    """The lowest link of every closed loop among ``links_left`` (sorted)."""
    from scipy.sparse import coo_matrix
    from scipy.sparse.csgraph import connected_components

    k = links_left
    # the links on either side of each (round the loop both ways)
    rows = np.concatenate([k, k])
    cols = np.concatenate([succ[2 * k], succ[2 * k + 1]]) >> 1
    n = int(max(k.max(), cols.max())) + 1
    graph = coo_matrix((np.ones(len(rows)), (rows, cols)), shape=(n, n))
    label = connected_components(graph, directed=False)[1][k]
    _, first = np.unique(label, return_index=True)
    return np.sort(k[first])
