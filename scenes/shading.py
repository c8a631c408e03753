"""Blinn-Phong in tangent space, and the ways of bringing L and V there.

(i) ``classic``: float64, the rows T, B, N of the interpolated MikkTSpace frame, then a
normalization (:func:`models.classic.classic_transform`), lit with the asset's own map;
(ii) ``formula``: float64 formula (9) (:func:`models.reference.closed_form`; at |Ny| = 1 the
limit of the frame with azimuth 0), lit with the map converted to the unit's frame;
(iii) the bit-exact model of a configuration (:func:`models.fixed_model.transform_floats`),
the same converted map; (iv) the RTL, in :mod:`scenes.rtl_tile`.
"""

from dataclasses import dataclass

import numpy as np

from tangent_unit.models.axes import AXES, axis_index
from tangent_unit.models.classic import classic_transform
from tangent_unit.models.fixed_model import (encode_frame, encode_inputs, transform_codes,
                                             transform_floats)
from tangent_unit.models.reference import asset_rotation, closed_form
from .frames import pixel_frames
from .convert import to_unit_frame

__all__ = ["Material", "MATERIAL", "blinn_phong", "classic_vectors", "formula_vectors",
           "model_vectors", "asset_formula_vectors", "asset_model_vectors", "asset_codes",
           "cull_bits", "unit_inputs", "unit_codes", "to_levels"]


@dataclass(frozen=True)
class Material:
    """Blinn-Phong terms (the light's intensity multiplies diffuse and specular), and the
    self-shadowing factor ``clip(shadow * Lz, 0, 1)`` (Lz = N . L of the geometric normal):
    a normal map cannot light a pixel whose surface faces away from the light, and the
    factor is continuous so that two ways of computing Lz cannot flip a pixel."""

    ambient: float = 0.05
    diffuse: float = 0.9
    specular: float = 0.4
    shininess: float = 40.0
    shadow: float = 4.0


MATERIAL = Material()


def blinn_phong(normal, lights, view, intensities, *, material=MATERIAL):
    """Shade in tangent space.

    Parameters
    ----------
    normal : (k, 3) float64, the map's unit normal
    lights : (m, k, 3) float64, L in tangent space (z: the geometric N . L)
    view : (k, 3) float64, V in tangent space
    intensities : (m,) float64

    Returns
    -------
    (k,) float64, the pixel's value, clipped to [0, 1]
    """
    out = np.full(len(normal), material.ambient)
    for light, power in zip(lights, intensities):
        shadow = np.clip(material.shadow * light[:, 2], 0.0, 1.0)
        nl = np.sum(normal * light, axis=1)
        half = light + view
        half /= np.maximum(np.linalg.norm(half, axis=1, keepdims=True), 1e-30)
        nh = np.maximum(np.sum(normal * half, axis=1), 0.0)
        spec = np.where(nl > 0, nh ** material.shininess, 0.0)
        out += power * shadow * (material.diffuse * np.maximum(nl, 0.0)
                                 + material.specular * spec)
    return np.clip(out, 0.0, 1.0)


def to_levels(values):
    """[0, 1] to 8-bit levels, rounded to nearest."""
    return np.rint(values * 255.0).astype(np.uint8)


def _vectors(streams):
    """The (m + 1) k world vectors a pixel stream sends through a transform: each light's,
    then the view's."""
    return np.concatenate([*streams.lights, streams.view])


def _split(out, streams):
    m, k = streams.lights.shape[:2]
    return out[:m * k].reshape(m, k, 3), out[m * k:]


def classic_vectors(streams):
    """(i): L and V through the classic TBN rows, normalized."""
    a = _vectors(streams)
    reps = len(a) // len(streams.normal)
    t, b, n = (np.tile(v, (reps, 1)) for v in
               (streams.tangent, streams.bitangent, streams.normal))
    return _split(classic_transform(a, t, b, n), streams)


def formula_vectors(streams, axis="y"):
    """(ii): L and V through formula (9) in float64 about the reference ``axis``, the axis
    frame at |Ny| = 1."""
    return _split(_formula(streams, axis), streams)


def _formula(streams, axis):
    """The stream's vectors (:func:`_vectors`' order) through float64 formula (9) about
    ``axis``, the axis frame at its pole."""
    a = _vectors(streams)
    n = np.tile(streams.normal, (len(a) // len(streams.normal), 1))
    out = closed_form(a, n, axis=axis)
    across = [k for k in range(3) if k != axis_index(axis)]
    pole = n[:, across[0]] ** 2 + n[:, across[1]] ** 2 <= 0.0
    out[pole] = to_unit_frame(a[pole], n[pole], axis)
    return out


def cull_bits(streams):
    """The ``cull`` bit of each vector of a pixel stream (:func:`_vectors`' order) for a unit
    with run-time skip: 1 for the lights (a light behind the surface lights nothing: the
    self-shadowing factor is 0 wherever A . N <= 0, so its x and y are never needed), 0 for
    the view (the specular half vector needs all of V wherever some light shines)."""
    m, k = streams.lights.shape[:2]
    return np.concatenate([np.ones(m * k, dtype=np.int64), np.zeros(k, dtype=np.int64)])


def unit_inputs(streams):
    """The (j, 6) float (A, N) pairs a pixel stream sends through the unit: each light's
    vector, then the view's (:func:`_vectors`' order), each with its pixel's N."""
    a = _vectors(streams)
    n = np.tile(streams.normal, (streams.lights.shape[0] + 1, 1))
    return np.concatenate([a, n], axis=1)


def unit_codes(streams, config):
    """:func:`unit_inputs` as ``config``'s input codes: ``(a, n)``, (j, 3) each."""
    a, n, _ = encode_inputs(unit_inputs(streams), config)
    return a, n


def model_vectors(streams, config):
    """(iii): L and V through the bit-exact model of ``config`` (with run-time skip, the
    lights culled: :func:`cull_bits`).

    Returns
    -------
    lights, view : as :func:`blinn_phong` takes them (the decoded outputs)
    """
    cull = cull_bits(streams) if config.skip != "none" else None
    out, _ = transform_floats(unit_inputs(streams), config, cull=cull)
    return _split(out, streams)


def _axis_parts(streams, frames, *, renormalize=True):
    """The stream split by the reference axis its triangles are sent about: for each axis
    used, ``(axis, sub_streams, rows, frame)``, the rows of :func:`_vectors`' order its
    vectors take and each vector's interpolated (c, s, w)."""
    axes, frame = pixel_frames(frames, streams, renormalize=renormalize)
    reps = streams.lights.shape[0] + 1
    for k, axis in enumerate(AXES):
        keep = axes == k
        if keep.any():
            yield (axis, streams.select(keep), np.flatnonzero(np.tile(keep, reps)),
                   np.tile(frame[keep], (reps, 1)))


def asset_formula_vectors(streams, frames):
    """L and V through float64 formula (9) about each triangle's axis, rotated into the
    asset's frame by the interpolated, renormalized (c, s, w) of :mod:`scenes.frames`: lit
    with the asset's own map."""
    out = np.empty(((streams.lights.shape[0] + 1) * len(streams.pixels), 3))
    for axis, sub, rows, frame in _axis_parts(streams, frames):
        out[rows] = asset_rotation(_formula(sub, axis), frame)
    return _split(out, streams)


def asset_codes(streams, config, frames, *, renormalize=True):
    """What a driver sends a unit in the asset's frame, axis by axis: a list of
    ``(axis_config, rows, a, n, frame)``, ``config`` about each axis its pixels use, the
    rows of :func:`_vectors`' order it takes, their (A, N) codes and fc, fs, fw codes."""
    out = []
    for axis, sub, rows, frame in _axis_parts(streams, frames, renormalize=renormalize):
        axis_config = config.replace(axis=axis)
        a, n = unit_codes(sub, axis_config)
        out.append((axis_config, rows, a, n, encode_frame(frame, config)))
    return out


def asset_model_vectors(streams, config, frames, *, renormalize=True):
    """L and V through the bit-exact model of ``config`` (``frame = "asset"``) about each
    triangle's axis (the inputs permuted: ``config`` with that axis), fed the interpolated
    (c, s, w) rounded to its ``frame_format`` (``renormalize``: to unit length first): the
    codes :func:`asset_codes` sends, decoded."""
    cull = cull_bits(streams) if config.skip != "none" else None
    out = np.empty(((streams.lights.shape[0] + 1) * len(streams.pixels), 3))
    for axis_config, rows, a, n, codes in asset_codes(streams, config, frames,
                                                      renormalize=renormalize):
        result = transform_codes(a, n, axis_config, cull=None if cull is None else cull[rows],
                                 frame=codes)
        out[rows] = config.out_format.decode(result.codes)
    return _split(out, streams)
