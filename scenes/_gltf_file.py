"""A glTF 2.0 asset read with pygltflib, as untrusted input: the GLB container or a
``.gltf`` file, the version, the required extensions, and every buffer (a GLB's binary chunk,
a ``data:`` URI or a file in the asset's own folder), each checked against the length it
declares. Private to :mod:`scenes.gltf`.

pygltflib reads the GLB container (``GLTF2.load_from_bytes``) and decodes the JSON into its
object model (``GLTF2.gltf_from_json``), which every reader here uses. Around it:

- a GLB's header and chunks are checked first: pygltflib reads a cut chunk short, takes the
  last of several JSON or BIN chunks, and fails with an AttributeError on a BIN chunk first;
- the JSON is parsed to its raw dict too, and the types of every field read are checked on
  it (:mod:`scenes._gltf_schema`) before pygltflib coerces them;
- what pygltflib still raises on a malformed file (in a field that is not read) is one line
  naming the file;
- a buffer's or image's ``uri`` is read here, not by pygltflib (which opens any path,
  absolute or through ``..``, and decodes only one kind of data: URI, without checking its
  base64), and only within the asset's own folder.
"""

import base64
import binascii
from functools import partial
import json
import os
import re
import struct
from urllib.parse import unquote, unquote_to_bytes, urlsplit
import warnings

import pygltflib

from tangent_unit.models.errors import UserError
from ._gltf_schema import check_document, short

__all__ = ["Asset", "read_asset", "given", "MESHOPT"]

_GLB_MAGIC = b"glTF"
_CHUNKS = {0x4E4F534A: "JSON", 0x004E4942: "BIN"}

#: Every extension a file may list in ``extensionsRequired``, and what this reader does with
#: it; a required extension not named here is refused.
_EXTENSIONS = {
    "KHR_mesh_quantization": "read: integer positions, normals, tangents and UVs",
    "KHR_texture_transform": "read: the normal texture's UV offset, rotation and scale",
    "KHR_lights_punctual": "ignored: a scene brings its own lights",
    **{f"KHR_materials_{name}": "ignored: shading other than the normal texture"
       for name in ("anisotropy", "clearcoat", "diffuse_transmission", "dispersion",
                    "emissive_strength", "ior", "iridescence", "pbrSpecularGlossiness",
                    "sheen", "specular", "transmission", "unlit", "variants", "volume")},
}

#: The buffer-view compressions (a view's extension) that this reader does not decode.
MESHOPT = ("EXT_meshopt_compression", "KHR_meshopt_compression")

#: The top-level arrays that items are indexed in, with the name an item goes by.
_KINDS = {"scenes": "scene", "nodes": "node", "meshes": "mesh", "materials": "material",
          "textures": "texture", "images": "image", "accessors": "accessor",
          "bufferViews": "buffer view", "buffers": "buffer"}

#: What pygltflib raises on a malformed file that the checks here let through (a field that
#: is not read, of the wrong type; an unknown chunk type that is not ASCII).
_PYGLTFLIB_ERRORS = (AttributeError, KeyError, TypeError, ValueError, RecursionError,
                     struct.error)


def given(value, default):
    """``value``, or ``default`` where the file leaves it out (pygltflib's None)."""
    return default if value is None else value


def read_asset(path):
    """The :class:`Asset` of the file at ``path`` (a GLB by its magic, else JSON)."""
    try:
        with open(path, "rb") as file:
            data = file.read()
    except OSError as error:
        raise UserError(f"cannot read scene file {path!r}: {error.strerror}") from None
    if data[:4] == _GLB_MAGIC:
        kind = "binary file"
        # pygltflib decodes the JSON chunk as UTF-8 (a BOM is not skipped, as glTF has none).
        text = _text(path, kind, _glb_json(path, data), "utf-8")
        load = partial(pygltflib.GLTF2.load_from_bytes, data)
    elif path.lower().endswith(".glb"):
        raise UserError(f"{path}: not a glTF binary file (it does not start with 'glTF')")
    else:
        kind = "file"
        text = _text(path, kind, data, "utf-8-sig")
        load = partial(pygltflib.GLTF2.gltf_from_json, text)
    check_document(path, _parse_json(path, text, kind))
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")     # its notes on unknown chunks
            gltf = load()
    except _PYGLTFLIB_ERRORS as error:
        why = " ".join(str(error).split())
        raise UserError(f"{path}: not a valid glTF 2.0 {kind} (pygltflib cannot decode it: "
                        f"{type(error).__name__}: {why[:200]})") from None
    return Asset(path, gltf)


def _glb_json(path, data):
    """The JSON chunk's bytes of a GLB, its header and chunks checked: every chunk within the
    file, the JSON chunk first, and a BIN chunk, if any, second."""
    def bad(why):
        raise UserError(f"{path}: not a valid glTF 2.0 binary file ({why})")
    if len(data) < 12:
        bad("its 12-byte header is cut short")
    version, length = struct.unpack_from("<II", data, 4)
    if version != 2:
        raise UserError(f"{path}: glTF binary version must be 2, not {version}")
    if length != len(data):
        bad(f"its header says {length} bytes, the file has {len(data)}")
    chunks, offset = [], 12
    while offset < len(data):
        if offset + 8 > len(data):
            bad(f"chunk {len(chunks)}'s header is cut short")
        size, kind = struct.unpack_from("<II", data, offset)
        if offset + 8 + size > len(data):
            bad(f"chunk {len(chunks)} ({size} bytes) runs past the end of the file")
        chunks.append((_CHUNKS.get(kind), offset + 8, size))
        offset += 8 + size
    if not chunks or chunks[0][0] != "JSON":
        bad("its first chunk is not JSON")
    for i, (kind, _, _) in enumerate(chunks[1:], 1):
        if kind == "JSON" or (kind == "BIN" and i != 1):
            bad(f"chunk {i} is a {kind} chunk; only chunk 0 may be JSON and chunk 1 BIN")
    _, start, size = chunks[0]
    return data[start:start + size]


def _text(path, kind, data, encoding):
    try:
        return data.decode(encoding)
    except UnicodeDecodeError as error:
        raise UserError(f"{path}: not a valid glTF 2.0 {kind} (its JSON is not UTF-8: "
                        f"{error})") from None


def _parse_json(path, text, kind):
    """The file's raw JSON object, its ``asset.version`` checked to be 2.x."""
    def bad(why):
        raise UserError(f"{path}: not a valid glTF 2.0 {kind} ({why})")
    try:
        doc = json.loads(text)
    except RecursionError:
        bad("its JSON is nested too deeply")
    except ValueError as error:
        # json.JSONDecodeError is a ValueError, and so is an integer of too many digits.
        bad(f"its JSON is invalid: {error}")
    if not isinstance(doc, dict):
        bad(f"its JSON is {type(doc).__name__}, not an object")
    asset = doc.get("asset")
    version = asset.get("version") if isinstance(asset, dict) else None
    if not isinstance(version, str):
        bad("it has no asset.version")
    if version.split(".")[0] != "2":
        raise UserError(f"{path}: glTF version must be 2.x, not {short(version)}")
    return doc


class Asset:
    """One file's pygltflib model (``gltf``), its GLB binary chunk (``blob``, or None) and
    the buffers read so far, with the checked access to them that every reader here uses.
    The model's values have the types glTF gives them (:mod:`scenes._gltf_schema`).

    Every failure raises a :class:`~models.errors.UserError` ``"{path}: {what}"``.
    """

    def __init__(self, path, gltf):
        self.path, self.gltf, self.blob = path, gltf, gltf.binary_blob()
        self.folder = os.path.dirname(os.path.abspath(path))
        self._buffers = {}
        self._check_required()

    def fail(self, what):
        raise UserError(f"{self.path}: {what}")

    def item(self, key, index, context):
        """Item ``index`` (an integer) of the top-level array ``key``, checked to exist.
        ``context`` names what refers to it."""
        items = given(getattr(self.gltf, key), [])
        if not 0 <= index < len(items):
            self.fail(f"{context}: {_KINDS[key]} {index} does not exist")
        return items[index]

    def at_least(self, value, minimum, what, key):
        """``value`` (an integer, ``what``'s ``key``), checked to be at least ``minimum``."""
        if value < minimum:
            self.fail(f"{what}'s {key} must be an integer >= {minimum}, not {value}")
        return value

    @staticmethod
    def extensions(obj):
        """``obj``'s ``extensions`` object, empty where absent."""
        return obj.extensions or {}

    # Extensions ---------------------------------------------------------------------------

    def _check_required(self):
        unknown = [name for name in self.gltf.extensionsRequired or []
                   if name not in _EXTENSIONS]
        if unknown:
            names = " and ".join(repr(name) for name in unknown)
            plural = "s" if len(unknown) > 1 else ""
            self.fail(f"requires extension{plural} {names}, which this reader does not "
                      f"decode")

    # Buffers ------------------------------------------------------------------------------

    def buffer(self, index, context):
        """Buffer ``index``'s bytes (a memoryview of exactly its ``byteLength``)."""
        if index in self._buffers:
            return self._buffers[index]
        buf = self.item("buffers", index, context)
        what = f"buffer {index}"
        length = self.at_least(buf.byteLength, 1, what, "byteLength")
        uri = buf.uri
        if uri is not None:
            data, source = self.uri_bytes(uri, what, limit=length)
        elif index == 0 and self.blob is not None:
            data, source = self.blob, "the binary chunk"
        else:
            compressed = [name for name in MESHOPT if name in self.extensions(buf)]
            if compressed:
                self.fail(f"{what} is a fallback of {compressed[0]} with no data of its own "
                          f"(its views are compressed, which this reader does not decode)")
            self.fail(f"{what} has no uri and the file has no binary chunk" if index == 0
                      else f"{what} has no uri (only buffer 0 of a .glb may be its binary "
                           f"chunk)")
        if len(data) < length:
            self.fail(f"{what} declares {length} bytes but {source} holds {len(data)}")
        self._buffers[index] = memoryview(data)[:length]
        return self._buffers[index]

    def holds_data(self, index):
        """Whether buffer ``index`` (checked to exist) has bytes of its own to read."""
        buf = self.item("buffers", index, "buffer")
        return buf.uri is not None or (index == 0 and self.blob is not None)

    def uri_bytes(self, uri, what, *, limit=None):
        """The bytes a buffer's or image's ``uri`` names (at most ``limit``), and a phrase
        for where they came from. A ``data:`` URI is decoded; anything else must be a
        relative path (percent-encoded) to a file inside the asset's own folder."""
        if not uri:
            self.fail(f"{what}'s uri must be a non-empty string, not {short(uri)}")
        if uri[:5].lower() == "data:":
            header, comma, payload = uri[5:].partition(",")
            if not comma:
                self.fail(f"{what}'s data URI has no ',' before its data")
            if header.lower().endswith(";base64"):
                try:
                    return base64.b64decode(payload, validate=True), "its data URI"
                except binascii.Error as error:
                    self.fail(f"{what}'s data URI is not valid base64 ({error})")
            return unquote_to_bytes(payload), "its data URI"
        if uri.startswith(("/", "\\")) or re.match(r"[A-Za-z]:[\\/]", uri):
            self.fail(f"{what}'s uri {short(uri)} is an absolute path; only data: URIs and "
                      f"paths relative to the asset's folder are read")
        parts = urlsplit(uri)
        if parts.scheme:
            self.fail(f"{what}'s uri {short(uri)} has the scheme {parts.scheme!r}; only "
                      f"data: URIs and paths relative to the asset's folder are read")
        if parts.query or parts.fragment:
            self.fail(f"{what}'s uri {short(uri)} has a query or fragment ('?' or '#'); "
                      f"a file path is expected")
        try:
            relative = unquote(parts.path, errors="strict")
        except UnicodeDecodeError:
            self.fail(f"{what}'s uri {short(uri)} is not percent-encoded UTF-8")
        if "\x00" in relative:
            self.fail(f"{what}'s uri {short(uri)} holds a NUL character")
        folder = os.path.realpath(self.folder)
        target = os.path.realpath(os.path.join(folder, relative))
        if os.path.commonpath([folder, target]) != folder:
            self.fail(f"{what}'s uri {short(uri)} leaves the asset's folder")
        try:
            with open(target, "rb") as file:
                data = file.read() if limit is None else file.read(limit)
        except OSError as error:
            self.fail(f"{what}'s file {short(relative)} cannot be read ({error.strerror})")
        return data, f"its file {short(relative)}"
