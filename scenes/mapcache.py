"""Converted normal maps cached on disk, so that a frame of an asset already seen costs no
conversion (the barrel's 2048x2048 map takes seconds to convert, a frame a fraction of one).

A map is stored under the SHA-256 of everything it follows from: the mesh's arrays (the
asset's geometry, UVs, tangents and normal texture), the reference axis, the padding, and
the source of the code that converts it (so an edit to the conversion is a miss, never a
stale map). A file is written atomically and holds its key; one whose key differs, whose
arrays are not the shape and type of the mesh's map (``texels`` (h, w, 3) uint8, ``covered``
(h, w) bool), or that cannot be read, is a miss and is made again.
"""

from dataclasses import dataclass
import hashlib
import io
import os
import time
import zipfile

import numpy as np

import tangent_unit.models.axes

from tangent_unit import models
from tangent_unit.models.files import atomic_write
from . import convert, mesh as mesh_module, raster
from .convert import PAD_TEXELS, ConvertedMap, convert_normal_map

__all__ = ["MAP_CACHE_ENV", "default_map_cache_dir", "map_key", "cached_normal_map",
           "CachedMap"]

#: The environment variable that moves the map cache.
MAP_CACHE_ENV = "TANGENT_UNIT_MAP_CACHE"

#: The modules whose source is part of the key.
_CODE = (convert, raster, mesh_module, models.axes)


def default_map_cache_dir():
    """``$TANGENT_UNIT_MAP_CACHE`` where it is set, else ``~/.cache/tangent-unit/maps``."""
    return os.environ.get(MAP_CACHE_ENV) or os.path.join(
        os.path.expanduser("~"), ".cache", "tangent-unit", "maps")


def _code_digest():
    digest = hashlib.sha256()
    for module in _CODE:
        with open(module.__file__, "rb") as file:
            digest.update(file.read())
    return digest.hexdigest()


def map_key(mesh, *, axis="y", pad=PAD_TEXELS):
    """The hex SHA-256 a converted map of ``mesh`` is stored under."""
    digest = hashlib.sha256()
    for name in ("positions", "normals", "uvs", "tangents", "triangles", "normal_map"):
        array = np.ascontiguousarray(getattr(mesh, name))
        digest.update(f"{name}:{array.dtype.str}:{array.shape};".encode())
        digest.update(array.tobytes())
    digest.update(f"scale:{float(mesh.normal_scale)!r};axis:{axis};pad:{pad};"
                  f"code:{_code_digest()}".encode())
    return digest.hexdigest()


@dataclass(frozen=True)
class CachedMap:
    """Attributes
    ----------
    converted : ConvertedMap
    seconds : float, the time it took (a conversion, or reading the cache)
    hit : bool, read from the cache
    """

    converted: ConvertedMap
    seconds: float
    hit: bool


def _load(path, key, axis, shape):
    """The map stored at ``path`` under ``key``, where it is what a conversion of a map of
    ``shape`` (h, w) makes; else None (a miss)."""
    try:
        with np.load(path, allow_pickle=False) as data:
            if str(data["key"]) != key:
                return None
            texels, covered = data["texels"], data["covered"]
    except (OSError, ValueError, KeyError, zipfile.BadZipFile):
        return None
    if (texels.shape != (*shape, 3) or texels.dtype != np.uint8
            or covered.shape != shape or covered.dtype != np.bool_):
        return None
    return ConvertedMap(texels=texels, covered=covered, axis=axis)


def cached_normal_map(mesh, *, axis="y", cache_dir=None, use_cache=True):
    """The mesh's map converted for ``axis`` (:func:`~scenes.convert.convert_normal_map`),
    read from the cache where it holds it, else converted and stored (a cache that cannot
    be written is only not used).

    Returns
    -------
    CachedMap
    """
    start = time.perf_counter()
    if not use_cache:
        converted = convert_normal_map(mesh, axis=axis)
        return CachedMap(converted, time.perf_counter() - start, False)
    key = map_key(mesh, axis=axis)
    path = os.path.join(cache_dir or default_map_cache_dir(), f"{key}.npz")
    converted = _load(path, key, axis, tuple(mesh.normal_map.shape[:2]))
    if converted is not None:
        return CachedMap(converted, time.perf_counter() - start, True)
    converted = convert_normal_map(mesh, axis=axis)
    buffer = io.BytesIO()
    np.savez(buffer, key=np.array(key), texels=converted.texels, covered=converted.covered)
    try:
        os.makedirs(os.path.dirname(path), exist_ok=True)
        atomic_write(path, buffer.getvalue())
    except OSError:                 # WriteError too: the cache is only not used
        pass
    return CachedMap(converted, time.perf_counter() - start, False)
