"""MikkTSpace tangents (Morten S. Mikkelsen's algorithm, as Blender's mikktspace.hh runs it),
ported to NumPy: the frame normal maps are baked in, for a mesh that comes without tangents.

pymikktspace does not build here (its Cython source fails to compile), hence this port. Its
steps, as the reference implementation has them:

1. weld corners with identical position, normal and texture coordinate;
2. per triangle, the texture-space derivative dP/ds (eq. 18 of Mikkelsen's thesis), signed by
   the orientation of the triangle in texture space; a triangle with zero texture area or a
   zero derivative contributes nothing; one with coincident positions is degenerate;
3. group the corners at each welded vertex that are connected through shared edges (the
   neighbour across an edge with its two welded ends reversed) and have the same orientation;
4. per group, the sum of each corner's face tangent projected into the plane of its normal,
   normalized and weighted by the corner's angle (measured between the edges projected into
   that plane), then normalized.

The texture coordinate is taken as Blender has it, t = (u, 1 - v) (glTF's v runs down the
image), so the handedness comes out as the glTF exporter writes it. Not ported: the quad
splitting (glTF holds triangles only) and the order-dependent orientation that a zero-area
triangle takes from its first group (here it copies the tangent of another corner at its
welded vertex, as degenerate triangles do).
"""

import numpy as np

__all__ = ["mikktspace_tangents"]

#: The reference's ``not_zero``: anything above the smallest normal float32.
_TINY = float(np.finfo(np.float32).tiny)


def _project(n, v):
    """``normalize(v - n (n . v))`` along the last axis (zero stays zero)."""
    p = v - n * np.sum(n * v, axis=-1, keepdims=True)
    length = np.linalg.norm(p, axis=-1, keepdims=True)
    return np.divide(p, length, out=np.zeros_like(p), where=length > 0)


def _weld(positions, normals, tex, triangles):
    """Welded vertex id of each corner, (f, 3)."""
    key = np.concatenate([positions, normals, tex], axis=1)
    _, inverse = np.unique(key, axis=0, return_inverse=True)
    return inverse.reshape(-1)[triangles]


def _neighbours(welded, good):
    """``nb[t, i]``: the good triangle across edge i (welded ``v[i] -> v[i+1]``) whose same
    edge runs the other way, or -1."""
    f = len(welded)
    a = welded
    b = np.roll(welded, -1, axis=1)
    span = int(welded.max()) + 1 if f else 1
    forward = (a * span + b).reshape(-1)
    backward = (b * span + a).reshape(-1)
    valid = np.repeat(good, 3)
    keys = np.where(valid, forward, -1)
    order = np.argsort(keys, kind="stable")
    sorted_keys = keys[order]
    pos = np.searchsorted(sorted_keys, backward)
    pos = np.minimum(pos, len(sorted_keys) - 1)
    hit = (sorted_keys[pos] == backward) & valid
    nb = np.where(hit, order[pos] // 3, -1)
    return nb.reshape(f, 3)


def _components(count, pairs):
    """Connected-component labels of ``count`` nodes joined by ``pairs`` (m, 2)."""
    label = np.arange(count)
    if len(pairs) == 0:
        return label
    a, b = pairs[:, 0], pairs[:, 1]
    while True:
        low = np.minimum(label[a], label[b])
        new = label.copy()
        np.minimum.at(new, a, low)
        np.minimum.at(new, b, low)
        new = new[new]                  # pointer jumping
        if np.array_equal(new, label):
            return label
        label = new


def mikktspace_tangents(positions, normals, uvs, triangles):
    """Per-vertex MikkTSpace tangents with handedness.

    Parameters
    ----------
    positions, normals : (v, 3) float64
    uvs : (v, 2) float64, glTF's (v down the image)
    triangles : (f, 3) int64

    Returns
    -------
    tangents : (v, 4) float64, xyz unit (or (1, 0, 0) for a vertex no triangle gives one),
        w = +1 or -1: B = w (N x T) points up the image (towards smaller v)
    """
    positions = np.asarray(positions, dtype=np.float64)
    normals = np.asarray(normals, dtype=np.float64)
    tex = np.stack([uvs[:, 0], 1.0 - uvs[:, 1]], axis=1)
    triangles = np.asarray(triangles, dtype=np.int64)
    f = len(triangles)
    out = np.zeros((len(positions), 4))
    out[:, 0] = 1.0
    out[:, 3] = -1.0
    if f == 0:
        return out
    welded = _weld(positions, normals, tex, triangles)
    p = positions[triangles]                                    # (f, 3, 3)
    n = normals[triangles]
    t = tex[triangles]
    degenerate = ((p[:, 0] == p[:, 1]).all(1) | (p[:, 0] == p[:, 2]).all(1)
                  | (p[:, 1] == p[:, 2]).all(1))
    t21, t31 = t[:, 1] - t[:, 0], t[:, 2] - t[:, 0]
    d1, d2 = p[:, 1] - p[:, 0], p[:, 2] - p[:, 0]
    area2 = t21[:, 0] * t31[:, 1] - t21[:, 1] * t31[:, 0]
    v_os = t31[:, 1:2] * d1 - t21[:, 1:2] * d2                  # eq. 18
    v_ot = -t31[:, 0:1] * d1 + t21[:, 0:1] * d2                 # eq. 19
    orient = area2 > 0
    len_os2 = np.sum(v_os * v_os, axis=1)
    len_ot2 = np.sum(v_ot * v_ot, axis=1)
    has_area = np.abs(area2) > _TINY
    sign = np.where(orient, 1.0, -1.0)
    scale = np.divide(sign, np.sqrt(len_os2), out=np.zeros(f),
                      where=has_area & (len_os2 > _TINY))
    face_tangent = v_os * scale[:, None]
    contributes = ~degenerate & has_area & (len_os2 > _TINY) & (len_ot2 > _TINY)
    # Groups: corners at one welded vertex, joined across shared edges, same orientation.
    nb = _neighbours(welded, ~degenerate)
    pairs = []
    for i in range(3):
        for edge in (i, (i + 2) % 3):       # the two edges that meet at corner i
            other = nb[:, edge]
            tri = np.flatnonzero((other >= 0) & contributes)
            other = other[tri]
            keep = contributes[other] & (orient[other] == orient[tri])
            tri, other = tri[keep], other[keep]
            match = welded[other] == welded[tri, i][:, None]     # the same vertex there
            has = match.any(axis=1)
            j = np.argmax(match, axis=1)
            pairs.append(np.stack([tri[has] * 3 + i, other[has] * 3 + j[has]], axis=1))
    label = _components(3 * f, np.concatenate(pairs))
    # Each contributing corner adds its face tangent in its normal's plane times its angle.
    cos = np.empty((f, 3))
    for i in range(3):
        e1 = _project(n[:, i], p[:, (i + 1) % 3] - p[:, i])
        e2 = _project(n[:, i], p[:, (i + 2) % 3] - p[:, i])
        cos[:, i] = np.sum(e1 * e2, axis=1)
    angle = np.arccos(np.clip(cos, -1.0, 1.0))
    contrib = _project(n, face_tangent[:, None, :]) * angle[:, :, None]
    contrib[~contributes] = 0.0
    sums = np.zeros((3 * f, 3))
    np.add.at(sums, label, contrib.reshape(-1, 3))
    length = np.linalg.norm(sums, axis=1, keepdims=True)
    group_tangent = np.divide(sums, length, out=np.zeros_like(sums), where=length > 0)
    corner_tangent = group_tangent[label].reshape(f, 3, 3)
    corner_orient = np.repeat(orient, 3).reshape(f, 3)
    # Degenerate and zero-area triangles copy a good corner at the same welded vertex.
    good = np.repeat(contributes, 3)
    flat_welded = welded.reshape(-1)
    source = np.full(int(flat_welded.max()) + 1, -1)
    good_corners = np.flatnonzero(good)
    source[flat_welded[good_corners[::-1]]] = good_corners[::-1]    # the first good corner
    corners = np.arange(3 * f)
    pick = np.where(good, corners, source[flat_welded])
    found = pick >= 0
    tangent = np.where(found[:, None], corner_tangent.reshape(-1, 3)[np.maximum(pick, 0)],
                       np.array([1.0, 0.0, 0.0]))
    handed = np.where(found, corner_orient.reshape(-1)[np.maximum(pick, 0)], False)
    # One tangent per glTF vertex: its first corner's (a vertex's corners agree where the
    # exporter split the mesh at tangent seams, as glTF requires).
    vertex = triangles.reshape(-1)
    first = np.full(len(positions), -1)
    first[vertex[::-1]] = corners[::-1]
    used = first >= 0
    out[used, :3] = tangent[first[used]]
    out[used, 3] = np.where(handed[first[used]], 1.0, -1.0)
    return out
