"""A glTF asset's buffer views, accessors and images, each checked against the bytes that
back it before it is read. Private to :mod:`scenes.gltf`.

An accessor's array is allocated only from a count its buffer view's bytes hold, or one the
caller has checked (a vertex attribute without a buffer view has POSITION's count, which is
stored). Integer components are read as KHR_mesh_quantization has them: normalized ones
divided as glTF says (signed ``max(c / (2^(b-1) - 1), -1)``, unsigned ``c / (2^b - 1)``),
others as they are (the node's transform scales them). The items are pygltflib's objects,
their values of the types glTF gives them (:mod:`scenes._gltf_schema`).
"""

import io

import numpy as np
from PIL import Image, UnidentifiedImageError

from ._gltf_file import MESHOPT, given
from ._gltf_schema import short

__all__ = ["view_bytes", "accessor", "texture_image", "IMAGE_EXTENSIONS"]

#: componentType: (name, dtype).
_COMPONENTS = {5120: ("BYTE", np.int8), 5121: ("UNSIGNED_BYTE", np.uint8),
               5122: ("SHORT", np.int16), 5123: ("UNSIGNED_SHORT", np.uint16),
               5125: ("UNSIGNED_INT", np.uint32), 5126: ("FLOAT", np.float32)}
_INDEX_COMPONENTS = (5121, 5123, 5125)
#: glTF forbids ``normalized`` on these.
_NOT_NORMALIZED = (5125, 5126)
_WIDTHS = {"SCALAR": 1, "VEC2": 2, "VEC3": 3, "VEC4": 4}

#: A texture's image extensions that this reader does not decode: the format each holds.
IMAGE_EXTENSIONS = {"KHR_texture_basisu": "KTX2 / Basis Universal", "EXT_texture_webp": "WebP",
                    "EXT_texture_avif": "AVIF", "MSFT_texture_dds": "DDS"}
#: The formats that those extensions hold, known by their first bytes.
_SIGNATURES = {
    "KHR_texture_basisu": lambda d: d[:12] == b"\xabKTX 20\xbb\r\n\x1a\n",
    "EXT_texture_webp": lambda d: d[:4] == b"RIFF" and d[8:12] == b"WEBP",
    "EXT_texture_avif": lambda d: d[4:12] in (b"ftypavif", b"ftypavis"),
    "MSFT_texture_dds": lambda d: d[:4] == b"DDS ",
}
_PNG, _JPEG = b"\x89PNG\r\n\x1a\n", b"\xff\xd8\xff"


def view_bytes(asset, index, context):
    """Buffer view ``index``'s bytes and its ``byteStride`` (or None)."""
    view = asset.item("bufferViews", index, context)
    what = f"buffer view {index}"
    buffer = view.buffer
    asset.item("buffers", buffer, what)
    offset = asset.at_least(given(view.byteOffset, 0), 0, what, "byteOffset")
    length = asset.at_least(view.byteLength, 1, what, "byteLength")
    stride = view.byteStride
    if stride is not None:
        asset.at_least(stride, 1, what, "byteStride")
    for name in MESHOPT:
        if name in asset.extensions(view) and not asset.holds_data(buffer):
            asset.fail(f"{what} is compressed with {name}, which this reader does not decode")
    data = asset.buffer(buffer, what)
    if offset + length > len(data):
        asset.fail(f"{what} (bytes {offset} to {offset + length}) runs past the end of buffer "
                   f"{buffer} ({len(data)} bytes)")
    return data[offset:offset + length], stride


def _elements(asset, what, data, offset, count, stride, dtype, width, source):
    """``count`` elements of ``width`` components from ``data``, checked to fit."""
    size = dtype.itemsize * width
    stride = stride or size
    if stride < size:
        asset.fail(f"{what}: {source}'s byteStride {stride} is less than its {size}-byte "
                   f"elements")
    need = offset + (count - 1) * stride + size
    if need > len(data):
        asset.fail(f"{what} ({count} elements of {size} bytes from byte {offset}, stride "
                   f"{stride}) runs past the end of {source} ({len(data)} bytes)")
    return np.ndarray((count, width), dtype=dtype, buffer=data, offset=offset,
                      strides=(stride, dtype.itemsize)).astype(np.float64)


def accessor(asset, index, context, kind, *, count=None, stored=False, indices=False):
    """Accessor ``index`` as (n, width) float64, checked to be ``kind`` (``"VEC3"`` ...),
    to have ``count`` elements where given, and with ``stored``, to have a buffer view (its
    count then backed by bytes); with ``indices``, an unsigned integer type."""
    acc = asset.item("accessors", index, context)
    what = f"{context}: accessor {index}"
    component = acc.componentType
    if component not in _COMPONENTS:
        asset.fail(f"{what} has an unknown componentType {component}")
    name, dtype = _COMPONENTS[component]
    dtype = np.dtype(dtype).newbyteorder("<")
    if acc.type != kind:
        asset.fail(f"{what} must be {kind}, not {short(acc.type)}")
    width = _WIDTHS[kind]
    n = asset.at_least(acc.count, 1, what, "count")
    normalized = given(acc.normalized, False)
    if normalized and component in _NOT_NORMALIZED:
        asset.fail(f"{what} is normalized {name}, which glTF does not allow")
    if indices and (component not in _INDEX_COMPONENTS or normalized):
        asset.fail(f"{what} must be UNSIGNED_BYTE, UNSIGNED_SHORT or UNSIGNED_INT, not "
                   f"{'normalized ' if normalized else ''}{name}")
    if count is not None and n != count:
        asset.fail(f"{what} has {n} elements; POSITION has {count}")
    if acc.bufferView is None:
        if stored:
            asset.fail(f"{what} has no buffer view, so its {n} elements are not stored in "
                       f"the file")
        values = np.zeros((n, width))
    else:
        data, stride = view_bytes(asset, acc.bufferView, what)
        offset = asset.at_least(given(acc.byteOffset, 0), 0, what, "byteOffset")
        values = _elements(asset, what, data, offset, n, stride, dtype, width,
                           f"buffer view {acc.bufferView}")
    if acc.sparse is not None:
        _apply_sparse(asset, what, acc.sparse, values, dtype, width)
    if normalized:
        values = np.maximum(values / np.iinfo(dtype).max, -1.0)
    return values


def _apply_sparse(asset, what, sparse, values, dtype, width):
    """Write a sparse accessor's substitutions into ``values`` (in place)."""
    n = len(values)
    where = f"{what}'s sparse"
    k = asset.at_least(sparse.count, 1, where, "count")
    if k > n:
        asset.fail(f"{where} count {k} exceeds its {n} elements")
    part = sparse.indices
    component = part.componentType
    if component not in _INDEX_COMPONENTS:
        asset.fail(f"{where} indices must be UNSIGNED_BYTE, UNSIGNED_SHORT or UNSIGNED_INT, "
                   f"not componentType {component}")
    at = _sparse_part(asset, f"{where} index list", part, k,
                      np.dtype(_COMPONENTS[component][1]).newbyteorder("<"), 1)
    at = at[:, 0].astype(np.int64)
    if (np.diff(at) <= 0).any():
        asset.fail(f"{where} indices are not strictly increasing")
    if at[-1] >= n:
        asset.fail(f"{where} index {at[-1]} is not below its {n} elements")
    values[at] = _sparse_part(asset, f"{where} value list", sparse.values, k, dtype, width)


def _sparse_part(asset, what, part, k, dtype, width):
    data, _ = view_bytes(asset, part.bufferView, what)
    offset = asset.at_least(given(part.byteOffset, 0), 0, what, "byteOffset")
    return _elements(asset, what, data, offset, k, None, dtype, width,
                     f"buffer view {part.bufferView}")


def texture_image(asset, texture_index, context):
    """Texture ``texture_index``'s image, decoded: (h, w, 3) uint8."""
    texture = asset.item("textures", texture_index, context)
    what = f"texture {texture_index}"
    source = texture.source
    if source is None:
        extensions = asset.extensions(texture)
        for name, fmt in IMAGE_EXTENSIONS.items():
            if name in extensions:
                asset.fail(f"{context}: {what}'s image is {fmt} ({name}), which this reader "
                           f"does not decode")
        asset.fail(f"{context}: {what} has no image (no source)")
    image = asset.item("images", source, f"{context} ({what})")
    where = f"{context}: image {source}"
    uri, view = image.uri, image.bufferView
    if (uri is None) == (view is None):
        asset.fail(f"{where} must have one of uri and bufferView, not "
                   f"{'both' if uri is not None else 'neither'}")
    data = bytes(view_bytes(asset, view, where)[0] if view is not None
                 else asset.uri_bytes(uri, where)[0])
    if not data.startswith((_PNG, _JPEG)):
        for name, matches in _SIGNATURES.items():
            if matches(data):
                asset.fail(f"{where} is {IMAGE_EXTENSIONS[name]} ({name}), which this reader "
                           f"does not decode")
        asset.fail(f"{where} is neither PNG nor JPEG")
    try:
        with Image.open(io.BytesIO(data), formats=("PNG", "JPEG")) as picture:
            return np.asarray(picture.convert("RGB"), dtype=np.uint8)
    except UnidentifiedImageError:
        # Its message names the BytesIO object (an address): say what it means instead.
        asset.fail(f"{where} cannot be decoded (its PNG or JPEG header is broken)")
    except (OSError, Image.DecompressionBombError) as error:
        asset.fail(f"{where} cannot be decoded ({error})")
