"""A glTF asset's node hierarchy: checked to be strict trees (no node reached twice, no
cycle) before it is walked, and each node's transform checked to be finite, affine and
invertible (a normal is carried by the inverse transpose). Private to :mod:`scenes.gltf`.
The nodes and scenes are pygltflib's, their values checked to be of glTF's types
(:mod:`scenes._gltf_schema`)."""

import numpy as np

from ._gltf_file import given

__all__ = ["mesh_instances", "singular"]

#: A linear map counts as singular where its smallest singular value is at most this times
#: its largest: its inverse (the normals' transform) would be lost to rounding.
_SINGULAR = 1e-12
#: How far from 1 a rotation quaternion's length may be (an export's float32 rounding is
#: some 1e-8); it is used as written, as glTF says it is a unit quaternion.
_UNIT_QUATERNION = 1e-3


def singular(linear):
    """Whether the square matrix ``linear`` (finite) is singular, as :data:`_SINGULAR`
    says; measured on the matrix scaled to its largest entry, so no size overflows."""
    top = np.abs(linear).max()
    if top == 0:
        return True
    values = np.linalg.svd(linear / top, compute_uv=False)
    return values[-1] <= values[0] * _SINGULAR


def mesh_instances(asset):
    """(mesh index, world matrix (4, 4), node index) of every node with a mesh in the default
    scene (the first scene where none is named; every root node where there is no scene)."""
    gltf = asset.gltf
    nodes = given(gltf.nodes, [])
    parent = _parents(asset, nodes)
    _refuse_cycles(asset, len(nodes), parent)
    if gltf.scenes or gltf.scene is not None:
        index = given(gltf.scene, 0)
        scene = asset.item("scenes", index, "the default scene")
        roots = given(scene.nodes, [])
        listed = set()
        for root in roots:
            asset.item("nodes", root, f"scene {index}")
            if root in parent:
                asset.fail(f"node {root} is reached twice: it is a child of node "
                           f"{parent[root]} and scene {index} lists it as a root")
            if root in listed:
                asset.fail(f"node {root} is reached twice: scene {index} lists it twice")
            listed.add(root)
    else:
        roots = [i for i in range(len(nodes)) if i not in parent]
    out, stack = [], [(i, np.eye(4)) for i in reversed(roots)]
    while stack:
        index, above = stack.pop()
        node = nodes[index]
        with np.errstate(all="ignore"):
            world = above @ _local_matrix(asset, node, index)
        if not np.isfinite(world).all():
            asset.fail(f"node {index}'s world transform is not finite (its ancestors' "
                       f"transforms overflow)")
        if node.mesh is not None:
            asset.item("meshes", node.mesh, f"node {index}")
            if singular(world[:3, :3]):
                asset.fail(f"node {index}'s world transform is singular, so its normals "
                           f"cannot be transformed")
            out.append((node.mesh, world, index))
        stack.extend((c, world) for c in reversed(given(node.children, [])))
    return out


def _parents(asset, nodes):
    """child -> parent, every index checked; a node with two parents (or listed twice by
    one) is refused."""
    parent = {}
    for i, node in enumerate(nodes):
        for child in given(node.children, []):
            asset.item("nodes", child, f"node {i}'s children")
            if child in parent:
                asset.fail(f"node {child} is reached twice: it is a child of node "
                           f"{parent[child]} and of node {i}")
            parent[child] = i
    return parent


def _refuse_cycles(asset, n, parent):
    """With one parent each, a cycle is a walk up the parents that comes back."""
    settled = set()
    for start in range(n):
        path, seen, j = [], set(), start
        while j in parent and j not in settled:
            if j in seen:
                loop = path[path.index(j):]
                first = loop.index(min(loop))
                loop = (loop[first:] + loop[:first])
                down = [loop[0]] + loop[:0:-1]     # parent to child, from the lowest index
                chain = " -> ".join(f"node {k}" for k in down + [down[0]])
                asset.fail(f"the nodes form a cycle: {chain} (each a child of the one "
                           f"before)")
            seen.add(j)
            path.append(j)
            j = parent[j]
        settled.update(path)


def _local_matrix(asset, node, index):
    """The node's matrix, or its translation x rotation x scale; finite, affine, and
    invertible."""
    what = f"node {index}"
    if node.matrix is not None:
        m = np.array(node.matrix, dtype=np.float64).reshape(4, 4).T
        if not np.array_equal(m[3], [0.0, 0.0, 0.0, 1.0]):
            asset.fail(f"{what}'s matrix is not affine (its last row is "
                       f"{m[3].tolist()}, not [0, 0, 0, 1])")
        if singular(m[:3, :3]):
            asset.fail(f"{what}'s matrix is singular, so its normals cannot be transformed")
        return m
    t = [float(v) for v in given(node.translation, [0.0, 0.0, 0.0])]
    q = [float(v) for v in given(node.rotation, [0.0, 0.0, 0.0, 1.0])]
    s = [float(v) for v in given(node.scale, [1.0, 1.0, 1.0])]
    length = float(np.linalg.norm(q))
    if abs(length - 1) > _UNIT_QUATERNION:
        asset.fail(f"{what}'s rotation {q} is not a unit quaternion (its length is "
                   f"{length:.6g})")
    if 0 in s:
        asset.fail(f"{what}'s scale {s} is singular (a zero), so its normals cannot be "
                   f"transformed")
    x, y, z, w = q
    m = np.eye(4)
    m[:3, :3] = np.array([
        [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
        [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
        [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]]) @ np.diag(s)
    m[:3, 3] = t
    return m
