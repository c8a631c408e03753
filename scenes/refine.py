"""Split the triangles inside which no axis's interpolated frame angle follows the asset's
frame (a bevel whose normals turn by a right angle across one triangle).

Every edge along which the normal turns by more than ``spread``, or the frame angle (about
its triangle's axis, :func:`scenes.frames.choose_axes`) by more than ``twist``, gets its
midpoint, and every triangle with marked edges is split along them
(one marked edge: two triangles, two: three, three: four), so that the mesh stays conforming
(no vertex in the middle of another triangle's edge). A midpoint carries the linear average
of its edge's attributes (position, normal, UV, tangent, unnormalized where the streams
normalize after interpolating), so every pixel's interpolated attributes, and with them the
classic picture, are those of the unsplit mesh.
"""

from dataclasses import replace

import numpy as np

from .frames import asset_frames

__all__ = ["DEFAULT_SPREAD", "DEFAULT_TWIST", "DEFAULT_ROUNDS", "refine_mesh"]

#: The turn of the normal along an edge (radians) above which the edge is split, and the turn
#: of the frame angle; and the rounds of splitting (measured on the barrel, docs/assets.md).
DEFAULT_SPREAD = float(np.radians(45.0))
DEFAULT_TWIST = float(np.radians(15.0))
DEFAULT_ROUNDS = 4


def _split_once(mesh, spread, twist):
    tri = mesh.triangles
    edges = np.stack([tri[:, [1, 2]], tri[:, [2, 0]], tri[:, [0, 1]]], axis=1)   # opposite
    keys = np.sort(edges, axis=2)
    unit = mesh.normals / np.linalg.norm(mesh.normals, axis=1, keepdims=True)
    turn = np.sum(unit[keys[..., 0]] * unit[keys[..., 1]], axis=-1) < np.cos(spread)
    # The frame angle's turn along each edge about its triangle's axis.
    cs = asset_frames(mesh).corners                              # (f, 3 corners, 2)
    ends = cs[:, [[1, 2], [2, 0], [0, 1]]]                       # (f, 3 edges, 2 ends, 2)
    twisted = np.sum(ends[:, :, 0] * ends[:, :, 1], axis=-1) < np.cos(twist)
    marked = turn | twisted
    marked_keys = np.unique(keys[marked].reshape(-1, 2), axis=0)
    if not len(marked_keys):
        return mesh
    base = len(mesh.positions)
    flat = keys.reshape(-1, 2)
    # The midpoint vertex of each marked edge; -1 where the edge is not marked.
    pos = np.searchsorted(marked_keys[:, 0] * base + marked_keys[:, 1],
                          flat[:, 0] * base + flat[:, 1])
    pos = np.minimum(pos, len(marked_keys) - 1)
    hit = (marked_keys[pos] == flat).all(axis=1)
    mid = np.where(hit, base + pos, -1).reshape(-1, 3)

    def average(attr):
        return np.concatenate([attr, (attr[marked_keys[:, 0]] + attr[marked_keys[:, 1]]) / 2])

    out = []
    for t, (a, b, c) in enumerate(tri):
        ma, mb, mc = mid[t]         # midpoints opposite a, b, c
        count = (ma >= 0) + (mb >= 0) + (mc >= 0)
        if count == 0:
            out.append((a, b, c))
            continue
        if count == 3:
            out += [(a, mc, mb), (mc, b, ma), (mb, ma, c), (ma, mb, mc)]
            continue
        # Rotate so that the triangle reads (p, q, r) with the first marked edge opposite p.
        for p, q, r, m_p, m_q, m_r in ((a, b, c, ma, mb, mc), (b, c, a, mb, mc, ma),
                                        (c, a, b, mc, ma, mb)):
            if m_p >= 0 and (count == 1 or m_q >= 0):
                break
        if count == 1:
            out += [(p, q, m_p), (p, m_p, r)]
        else:       # edges opposite p and q are marked
            out += [(r, m_q, m_p), (m_q, p, m_p), (p, q, m_p)]
    tangents = average(mesh.tangents)
    tangents[base:, 3] = np.where(tangents[base:, 3] < 0, -1.0, 1.0)
    return replace(mesh, positions=average(mesh.positions), normals=average(mesh.normals),
                   uvs=average(mesh.uvs), tangents=tangents,
                   triangles=np.array(out, dtype=np.int64).reshape(-1, 3))


def refine_mesh(mesh, *, spread=DEFAULT_SPREAD, twist=DEFAULT_TWIST, rounds=DEFAULT_ROUNDS):
    """``mesh`` with every edge whose normal turns by more than ``spread`` or whose frame
    angle turns by more than ``twist`` (radians) split, up to ``rounds`` times.

    Returns
    -------
    Mesh
    """
    for _ in range(rounds):
        refined = _split_once(mesh, spread, twist)
        if refined is mesh:
            break
        mesh = refined
    return mesh
