"""A scene's pictures, each way: the classic TBN path with the asset's map, float64 formula
(9) and the bit-exact model with the converted map, and how far each is from the classic one.
"""

from dataclasses import dataclass
import math
import time

import numpy as np

from tangent_unit.models.flags import in_asset_frame
from .convert import convert_normal_map
from .frames import asset_frames
from .mesh import decode_normal_map
from .shading import (asset_formula_vectors, asset_model_vectors, blinn_phong, classic_vectors,
                      formula_vectors, model_vectors, to_levels)
from .streams import pixel_streams
from .texture import sample_bilinear

__all__ = ["Frame", "render", "frame_axis", "shade", "image_error", "BACKGROUND"]

#: The level of pixels no triangle covers.
BACKGROUND = 0


@dataclass(frozen=True)
class Frame:
    """Attributes
    ----------
    streams : PixelStreams
    converted : ConvertedMap
    values : dict, way -> (k,) float64 shaded values of the covered pixels (``"classic"``,
        ``"formula"``, ``"formula-asset"`` where a configuration is in the asset's frame,
        and each configuration's name)
    frames : AssetFrames of the mesh (:mod:`scenes.frames`), or None where no
        configuration is in the asset's frame
    seconds : dict, ``"convert"`` (the map, once per asset), ``"streams"`` (rasterization),
        and per configuration the frame end to end: streams, the model, lookups and shading
    """

    streams: object
    converted: object
    values: dict
    seconds: dict
    frames: object = None

    def image(self, way):
        """The (height, width) uint8 picture of one way."""
        s = self.streams
        out = np.full(s.width * s.height, BACKGROUND, dtype=np.uint8)
        out[s.pixels] = to_levels(self.values[way])
        return out.reshape(s.height, s.width)


def _normals(texels, uv, scale=1.0):
    return decode_normal_map(sample_bilinear(texels, uv), scale)


def shade(scene, streams, vectors, texels, *, scale=1.0):
    """Shade the covered pixels with tangent-space ``vectors`` (lights, view) and a map."""
    lights, view = vectors
    return blinn_phong(_normals(texels, streams.uv, scale), lights, view, scene.intensities)


def frame_axis(configs, converted=None):
    """The reference axis a frame of ``configs`` is rendered about (theirs, one for all; the
    converted map's, else the paper's y). A configuration in the asset's frame takes each
    triangle's own axis (:mod:`scenes.frames`) and names none here.

    Raises
    ------
    ValueError
        The configurations, or they and the map, name different axes.
    """
    axes = ({c.axis for c in configs if c.frame == "unit"}
            | ({converted.axis} if converted is not None else set()))
    if len(axes) > 1:
        raise ValueError(f"the configurations and map of one frame must share a reference "
                         f"axis, not {', '.join(sorted(axes))}")
    return axes.pop() if axes else "y"


def render(scene, configs, *, size=512, converted=None):
    """Render ``scene`` at ``size`` x ``size`` the classic way, with formula (9), and through
    the bit-exact model of each of ``configs``, all about their reference axis (one for
    all, :func:`frame_axis`), with ``converted`` (the map in that axis's frame; made here
    when None); a configuration in the asset's frame (``frame = "asset"``) with the
    asset's own map, each triangle about its own axis, and float64 formula (9) that way
    beside it (``"formula-asset"``).

    Returns
    -------
    Frame
    """
    seconds = {}
    axis = frame_axis(configs, converted)
    if converted is None:
        start = time.perf_counter()
        converted = convert_normal_map(scene.mesh, axis=axis)
        seconds["convert"] = time.perf_counter() - start
    start = time.perf_counter()
    streams = pixel_streams(scene, size, size)
    seconds["streams"] = time.perf_counter() - start
    mesh = scene.mesh
    values = {
        "classic": shade(scene, streams, classic_vectors(streams), mesh.normal_map,
                         scale=mesh.normal_scale),
        "formula": shade(scene, streams, formula_vectors(streams, axis), converted.texels),
    }
    frames = None
    if any(in_asset_frame(c) for c in configs):
        start = time.perf_counter()
        frames = asset_frames(mesh)
        seconds["frames"] = time.perf_counter() - start
        values["formula-asset"] = shade(scene, streams, asset_formula_vectors(streams, frames),
                                        mesh.normal_map, scale=mesh.normal_scale)
    for config in configs:
        start = time.perf_counter()
        frame_streams = pixel_streams(scene, size, size)
        if in_asset_frame(config):
            values[config.name] = shade(scene, frame_streams,
                                        asset_model_vectors(frame_streams, config, frames),
                                        mesh.normal_map, scale=mesh.normal_scale)
        else:
            values[config.name] = shade(scene, frame_streams,
                                        model_vectors(frame_streams, config), converted.texels)
        seconds[config.name] = time.perf_counter() - start
    return Frame(streams=streams, converted=converted, values=values, seconds=seconds,
                 frames=frames)


def image_error(got, reference):
    """PSNR (dB) and the worst difference (8-bit levels) of shaded values over the covered
    pixels, both rounded to levels first. PSNR is None where the pictures are equal.

    Returns
    -------
    psnr_db : float or None
    worst_levels : int
    """
    diff = to_levels(got).astype(np.int64) - to_levels(reference).astype(np.int64)
    mse = float(np.mean(diff * diff)) if len(diff) else 0.0
    psnr = None if mse == 0 else 10.0 * math.log10(255.0 ** 2 / mse)
    return psnr, int(np.abs(diff).max()) if len(diff) else 0
