"""Chains of clusters (medial_chains) against a plain walk."""

import numpy as np
import pytest

from medial_cad.core.medial_chains import walk_chains


def _walk_reference(links, is_vertex):
    """The walk medial_chains replaces: one chain at a time, in Python."""
    links = [tuple(map(int, x)) for x in links]
    n_clusters = len(is_vertex)
    incident = [[] for _ in range(n_clusters)]
    for k, (x, y) in enumerate(links):
        incident[x].append(k)
        incident[y].append(k)
    used = [False] * len(links)

    def walk(start, k0):
        path, cur, k = [], start, k0
        while True:
            used[k] = True
            x, y = links[k]
            nxt = y if x == cur else x
            if is_vertex[nxt] or nxt == start:
                return path, nxt, k
            ks = [kk for kk in incident[nxt] if kk != k and not used[kk]]
            if not ks:
                return path, nxt, k
            path.append((nxt, k, ks[0]))
            cur, k = nxt, ks[0]

    chains = []
    for v in range(n_clusters):
        if is_vertex[v]:
            for k in incident[v]:
                if not used[k]:
                    path, end, last = walk(v, k)
                    chains.append((v, end, path, k, last))
    for k in range(len(links)):
        if not used[k]:
            start = links[k][0]
            path, end, last = walk(start, k)
            chains.append((-1, -1, [(start, last, k)] + path, k, last))
    return chains


def _as_tuples(ch, links):
    out = []
    for i in range(len(ch)):
        a, b = ch.offsets[i], ch.offsets[i + 1]
        path = [(int(c), int(hi >> 1), int(ho >> 1)) for c, hi, ho in
                zip(ch.cluster[a:b], ch.h_in[a:b], ch.h_out[a:b])]
        # each half-link runs from its tail to its head
        for c, hi, ho in zip(ch.cluster[a:b], ch.h_in[a:b], ch.h_out[a:b]):
            assert links[hi >> 1][1 - (hi & 1)] == c and links[ho >> 1][ho & 1] == c
        out.append((int(ch.start[i]), int(ch.end[i]), path, int(ch.first[i] >> 1), int(ch.last[i] >> 1)))
    return out


def _random_graph(rng, n_vertex, n_plain_loops, extra):
    """Vertices joined by chains of plain clusters, plus closed loops."""
    links, is_vertex = [], [True] * n_vertex
    def new():
        is_vertex.append(False)
        return len(is_vertex) - 1
    for _ in range(extra):
        a, b = rng.integers(0, n_vertex, 2)
        prev = int(a)
        for _ in range(int(rng.integers(0, 5))):
            c = new()
            links.append((prev, c) if rng.random() < 0.5 else (c, prev))
            prev = c
        if prev == b and prev < n_vertex and len(links) and links[-1] == (prev, prev):
            continue
        if prev != b:
            links.append((prev, int(b)) if rng.random() < 0.5 else (int(b), prev))
    for _ in range(n_plain_loops):
        first = prev = new()
        for _ in range(int(rng.integers(1, 5))):
            c = new()
            links.append((prev, c) if rng.random() < 0.5 else (c, prev))
            prev = c
        links.append((prev, first))
    # shuffle link numbering and cluster numbering
    perm = rng.permutation(len(is_vertex))
    links = [(int(perm[x]), int(perm[y])) for x, y in links]
    order = rng.permutation(len(links))
    links = [links[i] for i in order]
    vert = np.zeros(len(is_vertex), dtype=bool)
    vert[perm[np.nonzero(is_vertex)[0]]] = True
    return np.array(links, dtype=np.int64).reshape(-1, 2), vert


@pytest.mark.parametrize("seed", range(40))
def test_walk_chains_matches_the_walk(seed):
    rng = np.random.default_rng(seed)
    links, is_vertex = _random_graph(rng, int(rng.integers(1, 6)), int(rng.integers(0, 3)),
                                     int(rng.integers(0, 8)))
    deg = np.bincount(links.ravel(), minlength=len(is_vertex))
    is_vertex = is_vertex | (deg != 2)
    got = _as_tuples(walk_chains(links, is_vertex), links)
    assert got == _walk_reference(links, is_vertex)


def test_walk_chains_empty_and_parallel_links():
    ch = walk_chains(np.zeros((0, 2), np.int64), np.ones(3, bool))
    assert len(ch) == 0 and list(ch.offsets) == [0]
    # two parallel links through one plain cluster 1 between vertices 0 and 2,
    # and a plain two-cluster loop joined by two parallel links
    links = np.array([[0, 1], [1, 2], [3, 4], [4, 3]])
    is_vertex = np.array([True, False, True, False, False])
    assert _as_tuples(walk_chains(links, is_vertex), links) == _walk_reference(links, is_vertex)
