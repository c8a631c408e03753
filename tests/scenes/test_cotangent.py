import dataclasses
import re

import numpy as np
import pytest

import tangent_unit.scenes.cotangent as cotangent
from tangent_unit.models import preset
from tangent_unit.models.datapaths import datapath
from tangent_unit.models.opcount import OpCounter, count_classic_ops
from tangent_unit.scenes.cotangent import (COTANGENT_OPS, cotangent_frame, cotangent_vectors,
                                           screen_derivatives)
from tangent_unit.scenes.mesh import Mesh
from tangent_unit.scenes.mikktspace import mikktspace_tangents
from tangent_unit.scenes.render import image_error, shade
from tangent_unit.scenes.scene import Camera, Scene, load_scene
from tangent_unit.scenes.shading import classic_vectors
from tangent_unit.scenes.streams import pixel_streams

#: Tolerances of this file (tests/tolerances.py is not this module's to edit).
#: Unit T', B' directions against the MikkTSpace T, B where a quad's UV map is orthogonal:
#: the same vectors up to float64 rounding.
FRAME_ATOL = 1e-9
#: The cotangent picture against the classic one where the UV map is a similarity, levels.
PICTURE_LEVELS = 1
#: 99th percentile of the angle (degrees) between the cotangent and MikkTSpace T, and B,
#: on the curved built-in scenes at 128 x 128 (measured: barrel 11.5 and 16.1, sphere 2.4
#: and 1.5, torus 3.0 and 1.8: the cotangent frame is the face's, MikkTSpace's is smoothed
#: over the vertices, and the barrel's UV map is not orthogonal).
CURVED_P99_DEGREES = {"barrel": 20.0, "sphere": 4.0, "torus": 5.0, "floor": 1e-6}
#: The frames of "quad" and "exact" derivatives: the formula sees only the triangle's plane
#: and UV map, whatever two screen directions span it.
DERIVATIVES_ATOL = 1e-9
SIZE = 128


def _quad_scene(uv_map):
    """A flat square in a tilted plane, seen in perspective, UV = ``uv_map`` @ (s, r) of its
    own coordinates, with the floor's normal map."""
    e1 = np.array([1.0, 0.3, -0.2])
    e1 /= np.linalg.norm(e1)
    e2 = np.cross([0.2, 0.4, 1.0], e1)
    e2 /= np.linalg.norm(e2)
    normal = np.cross(e1, e2)
    local = np.array([[-1.0, -1.0], [1.0, -1.0], [1.0, 1.0], [-1.0, 1.0]])
    positions = local @ np.stack([e1, e2])
    normals = np.tile(normal, (4, 1))
    uvs = local @ np.asarray(uv_map, dtype=np.float64).T + 0.5
    triangles = np.array([[0, 1, 2], [0, 2, 3]])
    mesh = Mesh(name="quad", positions=positions, normals=normals, uvs=uvs,
                tangents=mikktspace_tangents(positions, normals, uvs, triangles),
                triangles=triangles, normal_map=load_scene("floor").mesh.normal_map)
    camera = Camera(eye=tuple(normal * 3.0 + e1 * 1.2 + e2 * 0.6), target=(0.0, 0.0, 0.0))
    lights = np.stack([normal * 2.0 - e1 * 1.5 + e2, normal * 1.5 + e1 * 2.0])
    return Scene(name="quad", mesh=mesh, camera=camera, lights=lights,
                 intensities=np.array([0.8, 0.35]))


def _rotation(degrees):
    c, s = np.cos(np.radians(degrees)), np.sin(np.radians(degrees))
    return np.array([[c, -s], [s, c]])


#: Orthogonal UV maps of the quad: diag(scale) @ rotation (mirrored: u runs the other way).
ORTHOGONAL = {
    "rotated": _rotation(30.0) * 0.7,
    "stretched": np.diag([2.0, 0.5]) @ _rotation(-50.0),
    "mirrored": np.diag([-1.0, 1.0]) @ _rotation(20.0) * 1.3,
}
#: Similarities (one scale): the cotangent frame is the MikkTSpace frame itself.
SIMILAR = ("rotated", "mirrored")


def _unit(v):
    return v / np.linalg.norm(v, axis=1, keepdims=True)


def _frame(scene, streams, derivatives="exact"):
    # Through the module, so that a planted fault reaches it.
    return cotangent_frame(streams.normal, *cotangent.screen_derivatives(
        scene, streams, derivatives=derivatives))


def _worst_levels(scene, streams):
    mesh = scene.mesh
    got = shade(scene, streams, cotangent_vectors(scene, streams), mesh.normal_map,
                scale=mesh.normal_scale)
    classic = shade(scene, streams, classic_vectors(streams), mesh.normal_map,
                    scale=mesh.normal_scale)
    return image_error(got, classic)[1]


@pytest.mark.parametrize("derivatives", sorted(cotangent.DERIVATIVES))
@pytest.mark.parametrize("uv_map", sorted(ORTHOGONAL))
def test_frame_follows_mikktspace_where_the_uv_map_is_orthogonal(uv_map, derivatives):
    scene = _quad_scene(ORTHOGONAL[uv_map])
    streams = pixel_streams(scene, SIZE, SIZE)
    assert len(streams.pixels) > 1000
    t, b = _frame(scene, streams, derivatives)
    assert np.abs(_unit(t) - streams.tangent).max() < FRAME_ATOL
    assert np.abs(_unit(b) - streams.bitangent).max() < FRAME_ATOL
    # The longer of the two has unit length (Schüler's invmax).
    longest = np.maximum(np.linalg.norm(t, axis=1), np.linalg.norm(b, axis=1))
    assert np.abs(longest - 1.0).max() < FRAME_ATOL


@pytest.mark.parametrize("name", ["floor", *SIMILAR])
def test_picture_matches_the_classic_one_on_a_flat_quad(name):
    scene = load_scene(name) if name == "floor" else _quad_scene(ORTHOGONAL[name])
    assert _worst_levels(scene, pixel_streams(scene, SIZE, SIZE)) <= PICTURE_LEVELS


def _planted(fault):
    """``screen_derivatives`` with a sign error: glTF's v taken as Schüler's (up the image),
    or the raster's rows taken as Schüler's dFdy (up the window)."""
    true = cotangent.screen_derivatives

    def wrong(scene, streams, *, derivatives="exact"):
        dp_dx, dp_dy, duv_dx, duv_dy = true(scene, streams, derivatives=derivatives)
        if fault == "v":
            flip = np.array([1.0, -1.0])
            return dp_dx, dp_dy, duv_dx * flip, duv_dy * flip
        return dp_dx, -dp_dy, duv_dx, -duv_dy

    return wrong


@pytest.mark.parametrize("fault", ["v", "rows"])
def test_the_picture_check_catches_a_flipped_sign(fault, monkeypatch):
    scene = _quad_scene(ORTHOGONAL["rotated"])
    streams = pixel_streams(scene, SIZE, SIZE)
    assert _worst_levels(scene, streams) <= PICTURE_LEVELS
    monkeypatch.setattr(cotangent, "screen_derivatives", _planted(fault))
    assert _worst_levels(scene, streams) > 10 * PICTURE_LEVELS
    t, b = _frame(scene, streams)
    # A flipped v turns B around; rows taken as up the window turn T and B.
    assert np.allclose(_unit(b), -streams.bitangent, rtol=0, atol=FRAME_ATOL)
    expected = streams.tangent if fault == "v" else -streams.tangent
    assert np.allclose(_unit(t), expected, rtol=0, atol=FRAME_ATOL)


@pytest.fixture(scope="module", params=["barrel", "sphere", "torus", "floor"])
def builtin(request):
    scene = load_scene(request.param)
    return request.param, scene, pixel_streams(scene, SIZE, SIZE)


def _degrees(a, b):
    return np.degrees(np.arccos(np.clip(np.sum(_unit(a) * b, axis=1), -1.0, 1.0)))


def test_frame_stays_near_mikktspace_on_the_builtin_scenes(builtin):
    name, scene, streams = builtin
    t, b = _frame(scene, streams)
    assert np.percentile(_degrees(t, streams.tangent), 99) < CURVED_P99_DEGREES[name]
    assert np.percentile(_degrees(b, streams.bitangent), 99) < CURVED_P99_DEGREES[name]


def test_quad_differences_give_the_exact_frame(builtin):
    _, scene, streams = builtin
    exact = screen_derivatives(scene, streams)
    quad = screen_derivatives(scene, streams, derivatives="quad")
    # The differences themselves are not the derivatives (a pixel's step, perspective) ...
    assert not np.allclose(exact[1], quad[1], rtol=1e-6, atol=0)
    # ... but the frame is the same: only the plane they span and the UV map enter.
    for e, q in zip(_frame(scene, streams), _frame(scene, streams, "quad")):
        assert np.abs(e - q).max() < DERIVATIVES_ATOL


def test_exact_derivatives_are_the_limit_of_differences():
    # Evaluate the triangle's interpolation a small step away, as the quad path does.
    scene = load_scene("sphere")
    streams = pixel_streams(scene, SIZE, SIZE)
    corner, xy, inv_w, w = cotangent._corners(scene, streams)
    bx, by = cotangent._screen_gradients(xy)
    exact = cotangent._exact(streams, bx, by, inv_w, w)
    b = streams.weight * w / np.sum(streams.weight * w, axis=1, keepdims=True)
    h = 1e-6
    for grad, d in zip((bx, by), exact):
        moved = (b + grad * h) * inv_w
        moved /= np.sum(moved, axis=1, keepdims=True)
        assert np.abs((moved - streams.weight) / h - d).max() < 1e-4 * np.abs(d).max()


def test_vectors_have_the_classic_form(builtin):
    _, scene, streams = builtin
    lights, view = cotangent_vectors(scene, streams)
    classic_lights, classic_view = classic_vectors(streams)
    assert lights.shape == classic_lights.shape and view.shape == classic_view.shape
    assert lights.dtype == view.dtype == np.float64
    assert np.abs(np.linalg.norm(lights, axis=2) - 1.0).max() < FRAME_ATOL
    assert np.abs(np.linalg.norm(view, axis=1) - 1.0).max() < FRAME_ATOL


def test_unknown_derivatives_are_named():
    scene = load_scene("floor")
    streams = pixel_streams(scene, 8, 8)
    with pytest.raises(ValueError, match=r"^`derivatives` must be one of 'exact', 'quad', "
                                         r"not 'quads'; did you mean 'quad'\?$"):
        cotangent_vectors(scene, streams, derivatives="quads")


# Operation counts ------------------------------------------------------------------------

_FRAME_SITES = {"_cross", "_frame_dot", "schuler_frame"}
_VECTOR_SITES = {"_dot", "classic_transform"}
_NAMES = {"multiply": "multiplications", "add": "additions", "subtract": "additions",
          "power": "square_roots", "sqrt": "square_roots", "divide": "divisions",
          "maximum": "comparisons"}
#: Free: wiring and sign modifiers.
_FREE = {"stack", "concatenate", "tile", "negative"}
#: The guard that zeroes a frame without UV variation (a GPU would give NaN): not counted.
_GUARD = {"isfinite", "logical_and", "logical_or", "bitwise_and", "invert"}


def test_op_counts_are_the_codes(monkeypatch):
    scene = load_scene("sphere")
    streams = pixel_streams(scene, 32, 32)
    derivatives = screen_derivatives(scene, streams)
    counter = OpCounter()
    monkeypatch.setattr(cotangent, "screen_derivatives",
                        lambda *args, **kwargs: tuple(counter.wrap(d) for d in derivatives))
    counted = dataclasses.replace(streams, **{f: counter.wrap(getattr(streams, f))
                                              for f in ("normal", "lights", "view")})
    lights, view = cotangent_vectors(scene, counted)
    m, k = streams.lights.shape[:2]
    ops = {"frame": dict.fromkeys(COTANGENT_OPS["frame"], 0.0),
           "vector": dict.fromkeys(COTANGENT_OPS["vector"], 0.0)}
    for (op, method, site, elements), _ in zip(counter.calls, counter.constant):
        if op in _FREE or (op in _GUARD and site == "cotangent_frame"):
            continue
        assert method == "__call__" and op in _NAMES, (op, method, site)
        if site in _FRAME_SITES:
            ops["frame"][_NAMES[op]] += elements / k
        else:
            assert site in _VECTOR_SITES, (op, site)
            ops["vector"][_NAMES[op]] += elements / ((m + 1) * k)
    assert ops == {part: COTANGENT_OPS[part] for part in ("frame", "vector")}
    # The counted run is the uncounted one.
    plain = cotangent_vectors(scene, streams)
    assert np.array_equal(lights.view(np.ndarray), plain[0])
    assert np.array_equal(view.view(np.ndarray), plain[1])


def test_classic_and_unit_counts_are_the_projects():
    classic = count_classic_ops()
    expected = {name: classic["transform"].get(name, 0) + classic["normalization"].get(name, 0)
                for name in ("multiplications", "additions", "square_roots", "divisions")}
    assert {k: v for k, v in COTANGENT_OPS["classic_vector"].items() if k in expected} \
        == expected
    assert COTANGENT_OPS["vector"] == COTANGENT_OPS["classic_vector"]
    graph = datapath(preset("paper")).op_count()
    assert {k: COTANGENT_OPS["unit_vector"][k] for k in ("multiplications", "additions",
                                                          "rom_reads")} \
        == {k: graph[k] for k in ("multiplications", "additions", "rom_reads")}


def test_docstring_table_is_the_dict():
    rows = re.findall(r"^(frame|vector|derivatives|classic vector|unit vector)\s+([\d\s]+)$",
                      cotangent.__doc__, flags=re.MULTILINE)
    columns = ("multiplications", "additions", "square_roots", "divisions", "comparisons",
               "rom_reads")
    table = {name.replace(" ", "_"): dict(zip(columns, map(int, numbers.split())))
             for name, numbers in rows}
    assert table == COTANGENT_OPS


def test_a_triangle_without_uv_variation_gets_no_tangents():
    scene = _quad_scene(np.zeros((2, 2)))
    streams = pixel_streams(scene, 32, 32)
    t, b = _frame(scene, streams)
    assert not t.any() and not b.any()
    lights, view = cotangent_vectors(scene, streams)
    assert np.isfinite(lights).all() and np.isfinite(view).all()
