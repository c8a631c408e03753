"""Scenes: a mesh with a normal map, point lights and a camera, whose pixels give the unit's
(A, N) stream; the pictures each way of bringing L and V into tangent space, and how far they
are apart. Uses the models, and the simulation only for the RTL tile."""

from .mesh import Mesh, decode_normal_map, encode_normal_map
from .gltf import SceneWarning, load_glb, load_gltf
from .mikktspace import mikktspace_tangents
from .scene import BARREL, SCENES, Camera, Scene, load_scene
from .raster import Fragments, rasterize
from .streams import PixelStreams, pixel_streams
from .convert import ConvertedMap, convert_normal_map, unit_frame
from .render import Frame, image_error, render
from .report import FILES, scene_summary, write_scene

__all__ = ["Mesh", "decode_normal_map", "encode_normal_map", "SceneWarning", "load_glb",
           "load_gltf", "mikktspace_tangents", "BARREL", "SCENES", "Camera", "Scene",
           "load_scene",
           "Fragments", "rasterize", "PixelStreams", "pixel_streams", "ConvertedMap",
           "convert_normal_map", "unit_frame", "Frame", "image_error", "render", "FILES",
           "scene_summary", "write_scene"]
