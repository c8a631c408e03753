"""Per-pixel streams of a scene: what the unit is fed, pixel by pixel.

The mesh is rasterized from the camera (:mod:`scenes.raster`, perspective-correct
interpolation); each covered pixel gets the interpolated position, the interpolated and
normalized normal N, the UV, the tangent frame (T made orthogonal to N and normalized, B = w
N x T), the unit vectors L towards each point light and V towards the camera.
"""

from dataclasses import dataclass

import numpy as np

from .frame_cost import classic_pixel_frame
from .raster import rasterize

__all__ = ["PixelStreams", "pixel_streams", "view_projection"]

#: Near clipping distance of the camera (a triangle with a vertex nearer is dropped).
NEAR = 1e-3


@dataclass(frozen=True)
class PixelStreams:
    """Attributes
    ----------
    width, height : int
    pixels : (k,) int64, covered pixels, ``row * width + column``
    triangle : (k,) int64, the mesh triangle seen at each
    weight : (k, 3) float64, the perspective-correct weights of its three corners (sum 1)
    position, normal, tangent, bitangent : (k, 3) float64 (the last three unit length)
    uv : (k, 2) float64
    lights : (m, k, 3) float64, unit vectors towards each light
    view : (k, 3) float64, unit vectors towards the camera
    """

    width: int
    height: int
    pixels: np.ndarray
    triangle: np.ndarray
    weight: np.ndarray
    position: np.ndarray
    normal: np.ndarray
    uv: np.ndarray
    tangent: np.ndarray
    bitangent: np.ndarray
    lights: np.ndarray
    view: np.ndarray

    def select(self, keep):
        """The streams of the pixels where the boolean array ``keep`` (k,) holds."""
        return PixelStreams(width=self.width, height=self.height, pixels=self.pixels[keep],
                            triangle=self.triangle[keep], weight=self.weight[keep],
                            position=self.position[keep], normal=self.normal[keep],
                            uv=self.uv[keep], tangent=self.tangent[keep],
                            bitangent=self.bitangent[keep], lights=self.lights[:, keep],
                            view=self.view[keep])


def view_projection(camera, aspect):
    """The 4x4 world-to-clip matrix of ``camera`` (OpenGL's conventions, depth unused)."""
    eye, target, up = (np.asarray(v, dtype=np.float64) for v in
                       (camera.eye, camera.target, camera.up))
    forward = target - eye
    forward /= np.linalg.norm(forward)
    right = np.cross(forward, up)
    right /= np.linalg.norm(right)
    true_up = np.cross(right, forward)
    view = np.eye(4)
    view[0, :3], view[1, :3], view[2, :3] = right, true_up, -forward
    view[:3, 3] = -view[:3, :3] @ eye
    f = 1.0 / np.tan(np.radians(camera.fov) / 2)
    proj = np.zeros((4, 4))
    proj[0, 0], proj[1, 1] = f / aspect, f
    proj[2, 2], proj[2, 3], proj[3, 2] = -1.0, -2 * NEAR, -1.0
    return proj @ view


def _unit(v):
    return v / np.linalg.norm(v, axis=-1, keepdims=True)


def pixel_streams(scene, width, height):
    """Rasterize ``scene`` at ``width`` x ``height`` pixels.

    Returns
    -------
    PixelStreams
    """
    mesh = scene.mesh
    clip = np.concatenate([mesh.positions, np.ones((len(mesh.positions), 1))], axis=1) \
        @ view_projection(scene.camera, width / height).T
    w = clip[:, 3]
    kept = np.flatnonzero((w[mesh.triangles] > NEAR).all(axis=1))
    tris = mesh.triangles[kept]
    inv_w = 1.0 / np.where(w > NEAR, w, 1.0)
    xy = np.stack([(clip[:, 0] * inv_w * 0.5 + 0.5) * width,
                   (0.5 - clip[:, 1] * inv_w * 0.5) * height], axis=1)
    frags = rasterize(xy, -inv_w, tris, width, height)
    corner = tris[frags.triangles]                                  # (k, 3)
    weight = frags.bary * inv_w[corner]
    weight /= weight.sum(axis=1, keepdims=True)                     # perspective-correct

    def lerp(attr):
        return np.einsum("kc,kcd->kd", weight, attr[corner])

    position = lerp(mesh.positions)
    normal = _unit(lerp(mesh.normals))
    tangent, bitangent = classic_pixel_frame(normal, lerp(mesh.tangents[:, :3]),
                                             lerp(mesh.tangents[:, 3:])[:, 0])
    lights = _unit(scene.lights[:, None, :] - position[None, :, :])
    view = _unit(np.asarray(scene.camera.eye, dtype=np.float64) - position)
    return PixelStreams(width=width, height=height, pixels=frags.pixels,
                        triangle=kept[frags.triangles], weight=weight, position=position,
                        normal=normal, uv=lerp(mesh.uvs), tangent=tangent, bitangent=bitangent,
                        lights=lights, view=view)
