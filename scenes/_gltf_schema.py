"""The types of a glTF asset's raw JSON, checked before pygltflib decodes it. Private to
:mod:`scenes.gltf`.

pygltflib's decoding (dataclasses-json) coerces what it is given: ``1.5`` becomes the index
``1``, ``"yes"`` becomes ``True``, ``2`` the version ``"2"``, ``5`` the name ``"5"``; and a
wrong container (a number for an array, a list for an object) fails inside it with a
TypeError or an AttributeError. So every field that the reader uses is checked here on the
raw dict, in every item of the file, each mistake one :class:`~models.errors.UserError` line
naming the item as the reader does ("mesh 0 primitive 0 POSITION: accessor index 1.5 is not
an integer"). The values that pygltflib then gives back are the file's own. Ranges (an
index against its array, a count of at least 1) are checked where the value is used. A
``null`` counts as absent, as pygltflib reads it.
"""

import math

from tangent_unit.models.errors import UserError

__all__ = ["check_document", "short", "mesh_label"]


def short(value, limit=60):
    """``repr(value)``, cut to ``limit`` characters (a message stays one readable line)."""
    text = repr(value)
    return text if len(text) <= limit else text[:limit - 3] + "..."


def mesh_label(index, name):
    """How a mesh is named in messages: by its name where it has one, else by its index."""
    return f"mesh {(name if type(name) is str else None) or index!r}"


def _is_int(value):
    return type(value) is int          # not a bool, not a float


def _is_number(value):
    if type(value) not in (int, float):
        return False
    try:
        return math.isfinite(value)
    except OverflowError:               # an integer too large for a float
        return False


class _Value:
    """A JSON value of one type; ``expected`` says which in a message."""

    def __init__(self, expected, test):
        self.expected, self.test = expected, test

    def check(self, fail, value, what, key):
        if not self.test(value):
            fail(f"{what}'s {key} must be {self.expected}, not {short(value)}")


def _numbers(n):
    return _Value(f"{n} finite numbers",
                  lambda v: type(v) is list and len(v) == n and all(map(_is_number, v)))


_INTEGER = _Value("an integer", _is_int)
_BOOLEAN = _Value("true or false", lambda v: type(v) is bool)
_NUMBER = _Value("a finite number", _is_number)
_STRING = _Value("a string", lambda v: type(v) is str)
_STRINGS = _Value("a JSON array of strings",
                  lambda v: type(v) is list and all(type(s) is str for s in v))


class _Ref:
    """An index into a top-level array; ``context`` names the referrer (``{what}`` the
    object holding it, ``{key}`` the field), as the reader does where it follows it."""

    def __init__(self, kind, context="{what}"):
        self.kind, self.context = kind, context

    def check(self, fail, value, what, key):
        if not _is_int(value):
            fail(f"{self.context.format(what=what, key=key)}: {self.kind} index "
                 f"{short(value)} is not an integer")


class _Refs(_Ref):
    """A JSON array of indices."""

    def check(self, fail, value, what, key):
        if type(value) is not list:
            fail(f"{what}'s {key} must be a JSON array, not {short(value)}")
        for item in value:
            super().check(fail, item, what, key)


class _Map:
    """A JSON object whose every value is ``value`` (a primitive's attributes)."""

    def __init__(self, value):
        self.value = value

    def check(self, fail, value, what, key):
        if type(value) is not dict:
            fail(f"{what}'s {key} must be a JSON object, not {short(value)}")
        for name, item in value.items():
            if item is not None:
                self.value.check(fail, item, what, name)


class _Object:
    """A JSON object with these ``fields``, named ``name`` in messages (``{what}`` the one
    holding it, ``{key}`` its field, ``{k}`` its place in an array)."""

    def __init__(self, fields, name="{what}'s {key}", required=()):
        self.fields, self.name, self.required = fields, name, required

    def check(self, fail, value, what, key, k=None):
        name = self.name.format(what=what, key=key, k=k)
        if type(value) is not dict:
            fail(f"{name} is not a JSON object" if k is not None
                 else f"{what}'s {key} must be a JSON object, not {short(value)}")
        self.check_fields(fail, value, name)

    def check_fields(self, fail, value, name):
        """``value``'s fields (it is a dict), the object named ``name``."""
        for field in self.required:
            if value.get(field) is None:
                fail(f"{name} has no {field}")
        for field, spec in self.fields.items():
            if value.get(field) is not None:
                spec.check(fail, value[field], name, field)


class _Objects(_Object):
    """A JSON array of such objects."""

    def check(self, fail, value, what, key):
        if type(value) is not list:
            fail(f"{what}'s {key} must be a JSON array, not {short(value)}")
        for k, item in enumerate(value):
            super().check(fail, item, what, key, k)


#: An ``extensions`` object, named as what holds it; only the names in it are read.
_EXTENSIONS = _Object({}, "{what}")
_TRANSFORM = _Object({"offset": _numbers(2), "rotation": _NUMBER, "scale": _numbers(2),
                      "texCoord": _INTEGER}, "{what} {key}")
_NORMAL_TEXTURE = _Object({"index": _Ref("texture"), "scale": _NUMBER, "texCoord": _INTEGER,
                           "extensions": _Object({"KHR_texture_transform": _TRANSFORM},
                                                 "{what}")},
                          required=("index",))
_PRIMITIVE = _Objects({"attributes": _Map(_Ref("accessor", "{what} {key}")),
                       "indices": _Ref("accessor", "{what} indices"),
                       "material": _Ref("material"), "mode": _INTEGER,
                       "extensions": _EXTENSIONS},
                      "{what} primitive {k}", required=("attributes",))
_SPARSE_PART = {"bufferView": _Ref("buffer view"), "byteOffset": _INTEGER}
_SPARSE = _Object({
    "count": _INTEGER,
    "indices": _Object({**_SPARSE_PART, "componentType": _INTEGER}, "{what} index list",
                       required=("bufferView", "componentType")),
    "values": _Object(_SPARSE_PART, "{what} value list", required=("bufferView",)),
}, required=("count", "indices", "values"))

#: Each top-level array: the name its items go by, their fields, the fields they need.
_ARRAYS = {
    "scenes": ("scene", {"nodes": _Refs("node")}, ()),
    "nodes": ("node", {"children": _Refs("node", "{what}'s children"), "mesh": _Ref("mesh"),
                       "matrix": _numbers(16), "translation": _numbers(3),
                       "rotation": _numbers(4), "scale": _numbers(3)}, ()),
    "meshes": ("mesh", {"name": _STRING, "primitives": _PRIMITIVE}, ()),
    "materials": ("material", {"normalTexture": _NORMAL_TEXTURE}, ()),
    "textures": ("texture", {"source": _Ref("image"), "extensions": _EXTENSIONS}, ()),
    "images": ("image", {"uri": _STRING, "bufferView": _Ref("buffer view")}, ()),
    "accessors": ("accessor", {"bufferView": _Ref("buffer view"), "byteOffset": _INTEGER,
                               "componentType": _INTEGER, "normalized": _BOOLEAN,
                               "count": _INTEGER, "type": _STRING, "sparse": _SPARSE},
                  ("componentType", "count", "type")),
    "bufferViews": ("buffer view", {"buffer": _Ref("buffer"), "byteOffset": _INTEGER,
                                    "byteLength": _INTEGER, "byteStride": _INTEGER,
                                    "extensions": _EXTENSIONS}, ("buffer", "byteLength")),
    "buffers": ("buffer", {"uri": _STRING, "byteLength": _INTEGER, "extensions": _EXTENSIONS},
                ("byteLength",)),
    # Not read, but decoded by pygltflib: their containers are checked.
    **{key: (key[:-1], {}, ()) for key in ("animations", "cameras", "samplers", "skins")},
}
_TOP = _Object({"scene": _Ref("scene", "the default scene"), "extensionsRequired": _STRINGS})


def check_document(path, doc):
    """Refuse (:class:`~models.errors.UserError` ``"{path}: ..."``) a document ``doc`` (the
    file's JSON object) where a field that the reader uses has the wrong JSON type."""
    def fail(what):
        raise UserError(f"{path}: {what}")
    _TOP.check_fields(fail, doc, "the file")
    for key, (kind, fields, required) in _ARRAYS.items():
        items = doc.get(key)
        if items is None:
            continue
        if type(items) is not list:
            fail(f"{key} must be a JSON array, not {short(items)}")
        spec = _Object(fields, required=required)
        for i, item in enumerate(items):
            if type(item) is not dict:
                fail(f"{kind} {i} is not a JSON object")
            spec.check_fields(fail, item, mesh_label(i, item.get("name"))
                              if key == "meshes" else f"{kind} {i}")
