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


def walk_chains(links: np.ndarray, is_vertex: np.ndarray) -> Chains:
    """The chains of ``links`` (L, 2) between clusters with ``is_vertex``
    (see the module docstring)."""
    from scipy.sparse import csr_matrix
    from scipy.sparse.csgraph import connected_components, depth_first_order

    links = np.asarray(links, dtype=np.int64).reshape(-1, 2)
    n_links = len(links)
    empty = np.zeros(0, dtype=np.int64)
    if n_links == 0:
        return Chains(empty, empty, empty, empty, np.zeros(1, np.int64), empty, empty, empty)
    tail, head = half_link_ends(links)
    half = np.arange(2 * n_links)
    # the two links at each plain cluster, in increasing order
    ends = links.ravel()  # end 2k + j is cluster links[k, j]
    order = np.lexsort((half >> 1, ends))
    by_cluster = ends[order]
    plain_end = ~is_vertex[by_cluster]
    # plain clusters have exactly two ends: consecutive in this order
    first_of_pair = np.nonzero(plain_end[:-1] & (by_cluster[1:] == by_cluster[:-1]))[0]
    ea, eb = order[first_of_pair], order[first_of_pair + 1]  # ends (2k + j) at one plain cluster
    # successor of a half-link arriving at a plain cluster: the other link
    # leaving it. Arriving at end e = 2k + j means half-link 2k + (1 - j);
    # leaving from end e' = 2k' + j' is half-link 2k' + j'
    succ = np.full(2 * n_links, -1, dtype=np.int64)
    succ[ea ^ 1] = eb
    succ[eb ^ 1] = ea
    # chains: components of links joined at plain clusters
    if len(ea):
        graph = csr_matrix((np.ones(len(ea)), (ea >> 1, eb >> 1)), shape=(n_links, n_links))
        label = connected_components(graph, directed=False)[1]
    else:
        label = np.arange(n_links)
    n_chains = int(label.max()) + 1
    # an open chain starts at its end whose (vertex, link) comes first
    cand = np.nonzero(is_vertex[tail])[0]
    key = tail[cand] * n_links + (cand >> 1)
    best = np.full(n_chains, np.iinfo(np.int64).max)
    np.minimum.at(best, label[cand >> 1], key)
    is_open = best < np.iinfo(np.int64).max
    start_half = np.full(n_chains, -1, dtype=np.int64)
    chosen = cand[key == best[label[cand >> 1]]]
    start_half[label[chosen >> 1]] = chosen
    # a closed loop starts on its lowest link, from that link's first cluster
    lowest = np.full(n_chains, n_links, dtype=np.int64)
    np.minimum.at(lowest, label, np.arange(n_links))
    start_half[~is_open] = 2 * lowest[~is_open]
    # chain order: open chains by their start key, then loops by lowest link
    rank_key = np.where(is_open, best, n_links * (np.int64(is_vertex.size) + 1) + lowest)
    chain_order = np.argsort(rank_key, kind="stable")
    starts = start_half[chain_order]
    # one depth-first pass from a root joined to every start
    root = 2 * n_links
    has = succ >= 0
    rows = np.concatenate([np.full(len(starts), root), half[has]])
    cols = np.concatenate([starts, succ[has]])
    graph = csr_matrix((np.ones(len(rows)), (rows, cols)), shape=(root + 1, root + 1))
    visit = depth_first_order(graph, root, directed=True, return_predecessors=False)[1:]
    # split into chains at the starts and put them in chain order
    is_start = np.zeros(2 * n_links, dtype=bool)
    is_start[starts] = True
    cut = np.nonzero(is_start[visit])[0]
    rank_of_start = np.empty(2 * n_links, dtype=np.int64)
    rank_of_start[starts] = np.arange(len(starts))
    seg_rank = rank_of_start[visit[cut]]
    seg_of = np.cumsum(is_start[visit]) - 1
    seq = visit[np.argsort(seg_rank[seg_of], kind="stable")]
    seg_len = np.diff(np.append(cut, len(visit)))[np.argsort(seg_rank)]
    seg_off = np.concatenate([[0], np.cumsum(seg_len)])
    closed = ~is_open[chain_order]
    first_h = seq[seg_off[:-1]]
    last_h = seq[seg_off[1:] - 1]
    # path entries: the cluster after each half-link but the last of its
    # chain; a loop also starts with its first cluster
    chain_of = np.repeat(np.arange(len(seg_len)), seg_len)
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
    offsets = np.searchsorted(e_chain, np.arange(len(seg_len) + 1))
    start = np.where(closed, -1, tail[first_h])
    end = np.where(closed, -1, head[last_h])
    return Chains(start.astype(np.int64), end.astype(np.int64), first_h, last_h,
                  offsets.astype(np.int64), e_cluster, e_in, e_out)
