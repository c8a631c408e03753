import numpy as np
import pytest

from tangent_unit.scenes.gltf import load_glb
from tangent_unit.scenes.mikktspace import mikktspace_tangents
from tangent_unit.scenes.scene import BARREL
from tests.tolerances import MIKKTSPACE_DEGREES


def test_port_matches_blenders_tangents_on_the_barrel():
    mesh = load_glb(BARREL)
    ours = mikktspace_tangents(mesh.positions, mesh.normals, mesh.uvs, mesh.triangles)
    cos = np.sum(ours[:, :3] * mesh.tangents[:, :3], axis=1)
    assert np.degrees(np.arccos(np.clip(cos, -1, 1))).max() < MIKKTSPACE_DEGREES
    assert (ours[:, 3] == mesh.tangents[:, 3]).all()


def _quad(uvs):
    positions = np.array([[0.0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0]])
    normals = np.tile([0.0, 0, 1], (4, 1))
    return mikktspace_tangents(positions, normals, np.array(uvs, dtype=float),
                               np.array([[0, 1, 2], [0, 2, 3]]))


def test_tangent_follows_u_and_bitangent_points_up_the_image():
    # glTF's v runs down the image: here v grows with -y, so "up the image" is +y.
    t = _quad([[0, 1], [1, 1], [1, 0], [0, 0]])
    assert np.allclose(t[:, :3], [1, 0, 0])
    # B = w N x T = w (0, 1, 0) must point up the image (+y): w = +1.
    assert (t[:, 3] == 1).all()


@pytest.mark.parametrize("mirror", ["u", "v"])
def test_a_mirrored_map_flips_the_handedness(mirror):
    uvs = np.array([[0, 1], [1, 1], [1, 0], [0, 0]], dtype=float)
    if mirror == "u":
        uvs[:, 0] = 1 - uvs[:, 0]
        expected = [-1, 0, 0]
    else:
        uvs[:, 1] = 1 - uvs[:, 1]
        expected = [1, 0, 0]
    t = _quad(uvs)
    assert np.allclose(t[:, :3], expected)
    assert (t[:, 3] == -1).all()


def test_corners_are_angle_weighted_in_the_normals_plane():
    # A vertex shared by two triangles whose face tangents differ: the result is their
    # angle-weighted mean, normalized (90 and 45 degree corners here).
    positions = np.array([[0.0, 0, 0], [1, 0, 0], [0, 1, 0], [-1, -1, 0]])
    normals = np.tile([0.0, 0, 1], (4, 1))
    uvs = np.array([[0.0, 1], [1, 1], [0, 0], [0, 1]])
    uvs[3] = [-0.5, 1.0 + 2.0]      # a second face whose dP/du points elsewhere
    t = mikktspace_tangents(positions, normals, uvs, np.array([[0, 1, 2], [0, 2, 3]]))
    p, tex = positions, np.stack([uvs[:, 0], 1 - uvs[:, 1]], axis=1)

    def face(tri):
        d1, d2 = p[tri[1]] - p[tri[0]], p[tri[2]] - p[tri[0]]
        t21, t31 = tex[tri[1]] - tex[tri[0]], tex[tri[2]] - tex[tri[0]]
        sign = np.sign(t21[0] * t31[1] - t21[1] * t31[0])
        v = (t31[1] * d1 - t21[1] * d2) * sign
        return v / np.linalg.norm(v), sign

    (f0, s0), (f1, s1) = face([0, 1, 2]), face([0, 2, 3])
    assert s0 == s1                     # one group at vertex 0
    def angle(e1, e2):
        return np.arccos(np.dot(e1, e2) / np.linalg.norm(e1) / np.linalg.norm(e2))

    a0 = angle(p[1] - p[0], p[2] - p[0])        # 90 degrees
    a1 = angle(p[2] - p[0], p[3] - p[0])        # 135 degrees
    expected = f0 * a0 + f1 * a1
    assert np.allclose(t[0, :3], expected / np.linalg.norm(expected))
