"""The scene files :func:`scenes.load_scene` reads, by suffix: one registry, from which the
command line's help texts, the docs and the "unknown scene" message take the suffixes.

A new format costs its own module (a loader: path -> :class:`scenes.Mesh`) and one line in
:data:`SCENE_FORMATS`. Importing this module imports no loader: each is imported when a file
of its kind is read.

>>> scene_format("models/Barrel.GLB").suffix
'.glb'
>>> files_text()
'a glTF file (.glb or .gltf)'
>>> files_text(versions=True)
'a glTF 2.0 file (.glb or .gltf)'
>>> suffixes_text(), path_metavar()
('.glb or .gltf', 'PATH.glb|PATH.gltf')
"""

from dataclasses import dataclass
import importlib
import os

from tangent_unit.registry import Registry

__all__ = ["SceneFormat", "SCENE_FORMATS", "scene_format", "files_text", "suffixes_text",
           "path_metavar"]


@dataclass(frozen=True)
class SceneFormat:
    """One kind of scene file.

    Attributes
    ----------
    suffix : str
        How a path of this kind ends, lower case, with its dot (``".glb"``); matched without
        regard to case.
    family : str
        The standard it belongs to (``"glTF"``); formats of one family are named together
        (``"a glTF file (.glb or .gltf)"``).
    version : str
        The family's version read (``"2.0"``), or ``""``.
    description : str
        What a file of this kind holds, for the docs.
    loader : str
        ``"module:function"``, the module relative to :mod:`tangent_unit.scenes`: the
        function takes a path and returns a :class:`scenes.Mesh` (or raises
        :class:`models.errors.UserError`).
    """

    suffix: str
    family: str
    version: str
    description: str
    loader: str

    def load(self, path):
        """The :class:`scenes.Mesh` of the file at ``path``."""
        module, _, function = self.loader.partition(":")
        return getattr(importlib.import_module(module, __package__), function)(path)


#: The scene formats by suffix, in the order the help texts list them.
SCENE_FORMATS = Registry("scene format", {f.suffix: f for f in (
    SceneFormat(".glb", "glTF", "2.0", "a glTF binary: the JSON, its buffers and its images in "
                "one file", ".gltf:load_gltf"),
    SceneFormat(".gltf", "glTF", "2.0", "a glTF JSON file, its buffers and images beside it "
                "or in data: URIs", ".gltf:load_gltf"),
)})


def scene_format(path):
    """The :class:`SceneFormat` whose suffix ends ``path`` (in any case), or ``None``."""
    text = os.fspath(path).lower()
    return next((f for f in SCENE_FORMATS.values() if text.endswith(f.suffix)), None)


def _or(words):
    words = list(words)
    return words[0] if len(words) == 1 else f"{', '.join(words[:-1])} or {words[-1]}"


def files_text(*, versions=False):
    """The files :func:`scenes.load_scene` reads, family by family: ``"a glTF file (.glb or
    .gltf)"`` (``versions``: ``"a glTF 2.0 file (...)"``)."""
    families = {}
    for f in SCENE_FORMATS.values():
        name = f"{f.family} {f.version}" if versions and f.version else f.family
        families.setdefault(name, []).append(f.suffix)
    return _or(f"{'an' if name[0].lower() in 'aeiou' else 'a'} {name} file ({_or(suffixes)})"
               for name, suffixes in families.items())


def suffixes_text():
    """Every suffix read: ``".glb or .gltf"``."""
    return _or(SCENE_FORMATS)


def path_metavar():
    """A file argument's metavar for every suffix: ``"PATH.glb|PATH.gltf"``."""
    return "|".join(f"PATH{suffix}" for suffix in SCENE_FORMATS)
