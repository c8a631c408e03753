"""A scene: a mesh with a normal map, point lights and a camera. The built-in ones by name,
or a file of any format in :data:`scenes.formats.SCENE_FORMATS` (glTF 2.0, .glb or .gltf):
its mesh, with a camera and lights fitted to its bounds."""

from dataclasses import dataclass
from functools import lru_cache
import os
from pathlib import Path

import numpy as np

from tangent_unit.registry import Registry
from tangent_unit.models.errors import UserError
from .formats import files_text, scene_format
from .gltf import load_glb
from .mesh import Mesh
from .procedural import floor_mesh, sphere_mesh, torus_mesh

__all__ = ["Camera", "Scene", "SCENES", "BARREL", "KHRONOS", "load_scene"]

#: The real asset shipped with the project (credit and licence in scenes/assets/README.md).
BARREL = Path(__file__).resolve().parent / "assets" / "barrel.glb"
#: The Khronos test assets shipped with the project (credits and licences in
#: scenes/assets/README.md): name -> path.
KHRONOS = {name: BARREL.parent / "khronos" / name / f"{name}.glb"
           for name in ("NormalTangentMirrorTest", "NormalTangentTest")}


@dataclass(frozen=True)
class Camera:
    """A pinhole camera looking from ``eye`` at ``target``, ``fov`` degrees vertically."""

    eye: tuple
    target: tuple
    up: tuple = (0.0, 1.0, 0.0)
    fov: float = 40.0


@dataclass(frozen=True)
class Scene:
    """Attributes
    ----------
    name : str
    mesh : Mesh
    camera : Camera
    lights : (m, 3) float64, point light positions
    intensities : (m,) float64
    """

    name: str
    mesh: Mesh
    camera: Camera
    lights: np.ndarray
    intensities: np.ndarray


def _fitted(name, mesh):
    """The mesh seen from above and to the front, framed by its bounding sphere; a key light
    above the camera's left and a weaker fill from the right."""
    lo, hi = mesh.positions.min(axis=0), mesh.positions.max(axis=0)
    center = (lo + hi) / 2
    radius = float(np.linalg.norm(hi - lo)) / 2
    fov = 40.0
    view = np.array([0.55, 0.45, 1.0]) / np.linalg.norm([0.55, 0.45, 1.0])
    distance = radius / np.sin(np.radians(fov / 2)) * 1.02
    camera = Camera(eye=tuple(center + view * distance), target=tuple(center), fov=fov)
    key = np.array([-0.6, 0.9, 0.8]) / np.linalg.norm([-0.6, 0.9, 0.8])
    fill = np.array([1.0, 0.1, 0.3]) / np.linalg.norm([1.0, 0.1, 0.3])
    lights = np.stack([center + key * radius * 3.0, center + fill * radius * 3.0])
    return Scene(name=name, mesh=mesh, camera=camera, lights=lights,
                 intensities=np.array([0.8, 0.35]))


def _barrel():
    return _fitted("barrel", load_glb(BARREL))


def _sphere():
    return _fitted("sphere", sphere_mesh())


def _torus():
    mesh = torus_mesh()
    scene = _fitted("torus", mesh)
    # From higher up, so that the top ring (normals at the pole) is in view.
    camera = Camera(eye=(0.0, 2.6, 3.2), target=(0.0, 0.0, 0.0), fov=40.0)
    return Scene(name="torus", mesh=mesh, camera=camera, lights=scene.lights,
                 intensities=scene.intensities)


def _floor():
    mesh = floor_mesh()
    camera = Camera(eye=(0.0, 3.2, 3.6), target=(0.0, 0.0, 0.2), fov=45.0)
    lights = np.array([[-0.8, 1.2, 0.6], [1.6, 0.8, -1.0]])
    return Scene(name="floor", mesh=mesh, camera=camera, lights=lights,
                 intensities=np.array([0.8, 0.35]))


#: The built-in scenes: name -> (what it is, builder).
SCENES = Registry('scene', {
    "barrel": ("the real asset: Shannon Poole's barrel (CC BY 4.0), |Ny| 0.53..0.88", _barrel),
    "sphere": ("a unit sphere: every normal direction, both poles", _sphere),
    "floor": ("a y-up floor: every normal exactly on the paper's pole", _floor),
    "torus": ("a torus around y: every elevation, a ring of normals at each pole", _torus),
})


@lru_cache(maxsize=8)
def _builtin(name):
    return SCENES[name][1]()


def load_scene(name):
    """A built-in scene by name, or a scene file by path (ending in a suffix of
    :data:`scenes.formats.SCENE_FORMATS`: ``.glb`` or ``.gltf``).

    Raises
    ------
    models.errors.UserError
        Neither a built-in name nor a scene file's path, or a file that is not a usable scene.
    """
    name = os.fspath(name)
    if name in SCENES:
        return _builtin(name)
    form = scene_format(name)
    if form is not None:
        return _fitted(Path(name).stem, form.load(name))
    raise SCENES.unknown(name, alternatives=files_text())
