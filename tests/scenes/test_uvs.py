"""Where a converted map cannot serve (scenes.uvs): texels claimed by surfaces whose
rotations into the unit's frame disagree."""

import numpy as np

from tangent_unit.scenes.mesh import Mesh
from tangent_unit.scenes.procedural import floor_mesh
from tangent_unit.scenes.uvs import uv_report


def _two_quads(second_uvs, second_tangent):
    """Two unit quads side by side in the y-up plane, the first mapped onto the whole map;
    the second with ``second_uvs`` (4, 2) and tangent ``second_tangent``."""
    quad = np.array([[0, 0, 0], [1, 0, 0], [1, 0, -1], [0, 0, -1]], dtype=np.float64)
    first_uvs = np.array([[0, 1], [1, 1], [1, 0], [0, 0]], dtype=np.float64)
    positions = np.concatenate([quad, quad + [2, 0, 0]])
    tangents = np.array([[1.0, 0, 0, 1]] * 4 + [second_tangent] * 4)
    triangles = np.array([[0, 1, 2], [0, 2, 3], [4, 5, 6], [4, 6, 7]])
    return Mesh(name="two quads", positions=positions, normals=np.tile([0.0, 1, 0], (8, 1)),
                uvs=np.concatenate([first_uvs, second_uvs]), tangents=tangents,
                triangles=triangles, normal_map=np.full((64, 64, 3), 128, dtype=np.uint8))


def test_a_plain_layout_has_no_disagreeing_texels():
    report = uv_report(floor_mesh())
    assert report["disagree"] == 0 and report["mirrored"] == 0
    assert report["verdict"] == "converted map serves"


def test_surfaces_sharing_texels_in_other_frames_disagree():
    # Planted: the second quad is laid mirrored onto the first's texels (its u runs the
    # other way, its tangent with it): every texel serves two frames.
    mirrored = _two_quads(np.array([[1, 1], [0, 1], [0, 0], [1, 0]], dtype=np.float64),
                          [-1.0, 0, 0, 1])
    report = uv_report(mirrored)
    assert report["shared"] > 0.9 and report["disagree"] > 0.9
    assert report["mirrored"] == 0.5
    assert report["verdict"] == "shared or mirrored UVs: carry the asset's frame"


def test_surfaces_sharing_texels_in_one_frame_agree():
    # The second quad on the same texels the same way (tiled): shared, but one converted
    # value serves both.
    tiled = _two_quads(np.array([[0, 1], [1, 1], [1, 0], [0, 0]], dtype=np.float64),
                       [1.0, 0, 0, 1])
    report = uv_report(tiled)
    assert report["shared"] > 0.9 and report["disagree"] == 0 and report["mirrored"] == 0
    assert report["verdict"] == "converted map serves"
