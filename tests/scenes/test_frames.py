"""The asset's frame carried per vertex (scenes.frames) and the bevel split (scenes.refine)."""

from dataclasses import replace

import numpy as np

from tangent_unit.models.axes import AXES
from tangent_unit.scenes import load_scene, pixel_streams
from tangent_unit.scenes.convert import unit_frame
from tangent_unit.scenes.frames import asset_frames, choose_axes, corner_angles, pixel_frames
from tangent_unit.scenes.refine import refine_mesh
from tangent_unit.scenes.render import image_error, shade
from tangent_unit.scenes.shading import classic_vectors
from tests.tolerances import FLOAT_IDENTITY


def test_corner_angles_rebuild_the_assets_tangent():
    mesh = load_scene("torus").mesh
    for axis in AXES:
        c, s = corner_angles(mesh, axis)
        tu, bu = unit_frame(mesh.normals, axis)
        t = mesh.tangents[:, :3]
        t = t - mesh.normals * np.sum(t * mesh.normals, axis=1, keepdims=True)
        t /= np.linalg.norm(t, axis=1, keepdims=True)
        assert np.abs(c[:, None] * tu + s[:, None] * bu - t).max() < 1e-9
        assert np.abs(np.hypot(c, s) - 1).max() < FLOAT_IDENTITY * 100


def test_each_triangle_keeps_its_axis_pole_outside():
    # The sphere reaches every normal direction: no chosen axis has a corner near its pole.
    mesh = load_scene("sphere").mesh
    axes, error = choose_axes(mesh)
    corners = np.abs(mesh.normals[mesh.triangles])          # (f, 3, 3)
    along = np.take_along_axis(corners, axes[:, None, None].repeat(3, axis=1), axis=2)
    assert along.max() < 0.99
    assert np.degrees(error.max()) < 1.0


def test_a_wrong_axis_choice_is_seen():
    # Planted: every triangle about y. The torus's top and bottom rings carry the normal
    # through y's pole, so the interpolated angle fails there.
    mesh = load_scene("torus").mesh
    axes, error = choose_axes(mesh)
    frames = asset_frames(mesh)
    assert (frames.axes == axes).all() and frames.vertices >= len(mesh.positions)
    forced = replace(frames, axes=np.full_like(frames.axes, AXES.index("y")))
    c, s = corner_angles(mesh, "y")
    forced = replace(forced, corners=np.stack([c[mesh.triangles], s[mesh.triangles]], axis=2))
    scene = load_scene("torus")
    streams = pixel_streams(scene, 96, 96)
    _, good = pixel_frames(frames, streams)
    _, bad = pixel_frames(forced, streams)
    assert np.isfinite(good).all() and not np.allclose(good, bad)


def test_splitting_bevels_leaves_the_classic_picture():
    scene = load_scene("barrel")
    split = replace(scene, mesh=refine_mesh(scene.mesh, rounds=2))
    assert len(split.mesh.triangles) > len(scene.mesh.triangles)
    before, after = pixel_streams(scene, 128, 128), pixel_streams(split, 128, 128)
    assert (before.pixels == after.pixels).all()
    classic = shade(scene, before, classic_vectors(before), scene.mesh.normal_map)
    again = shade(split, after, classic_vectors(after), split.mesh.normal_map)
    assert image_error(again, classic) == (None, 0)


def test_a_vertex_is_stored_once_per_axis_its_triangles_use():
    # The floor's triangles all take one axis: every vertex once. The torus's take all
    # three: its shared vertices are stored once per axis they meet.
    floor = load_scene("floor").mesh
    frames = asset_frames(floor)
    assert len(set(frames.axes.tolist())) == 1 and frames.vertices == len(floor.positions)
    torus = load_scene("torus").mesh
    frames = asset_frames(torus)
    pairs = {(int(v), int(a)) for tri, a in zip(torus.triangles, frames.axes) for v in tri}
    assert frames.vertices == len(pairs) > len(torus.positions)
