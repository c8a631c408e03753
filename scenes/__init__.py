"""Scenes: a mesh with a normal map, point lights and a camera, whose pixels give the unit's
(A, N) stream; the pictures each way of bringing L and V into tangent space, and how far they
are apart. Uses the models, and the simulation only for the RTL tile."""

from tangent_unit._lazy import lazy_exports

__all__ = ["Mesh", "decode_normal_map", "encode_normal_map", "SceneWarning", "load_glb",
           "load_gltf", "mikktspace_tangents", "BARREL", "SCENES", "Camera", "Scene",
           "load_scene",
           "Fragments", "rasterize", "PixelStreams", "pixel_streams", "ConvertedMap",
           "convert_normal_map", "unit_frame", "Frame", "image_error", "render", "FILES",
           "scene_summary", "write_scene"]

# Each name from its module, imported on first use (importing one module imports no other).
# ``render`` stays the function where scenes/render.py is imported first (tangent_unit._lazy).
lazy_exports(__name__, {
    ".mesh": ("Mesh", "decode_normal_map", "encode_normal_map"),
    ".gltf": ("SceneWarning", "load_glb", "load_gltf"),
    ".mikktspace": ("mikktspace_tangents",),
    ".scene": ("BARREL", "SCENES", "Camera", "Scene", "load_scene"),
    ".raster": ("Fragments", "rasterize"),
    ".streams": ("PixelStreams", "pixel_streams"),
    ".convert": ("ConvertedMap", "convert_normal_map", "unit_frame"),
    ".render": ("Frame", "image_error", "render"),
    ".report": ("FILES", "scene_summary", "write_scene"),
})
