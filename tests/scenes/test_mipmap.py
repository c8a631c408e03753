"""Mipmapped lookups (scenes.mipmap)."""

import numpy as np

from tangent_unit.scenes import load_scene, pixel_streams
from tangent_unit.scenes.mesh import decode_normal_map
from tangent_unit.scenes.mipmap import level_of_detail, mip_chain, trilinear_normals
from tangent_unit.scenes.texture import sample_bilinear


def test_each_level_averages_two_by_two_texels():
    texels = np.arange(8 * 4 * 3, dtype=np.uint8).reshape(8, 4, 3)
    levels = mip_chain(texels)
    assert [lv.shape[:2] for lv in levels] == [(8, 4), (4, 2), (2, 1), (1, 1)]
    assert np.allclose(levels[1][0, 0], texels[:2, :2].reshape(-1, 3).mean(axis=0))
    assert np.allclose(levels[-1][0, 0], texels.reshape(-1, 3).mean(axis=0))


def test_level_of_detail_is_texels_per_pixel():
    # The floor's map (512 texels across 4 units) seen at 64 pixels: several texels per
    # pixel, so a level above 0; at 2048 pixels it is magnified where the floor is near.
    scene = load_scene("floor")
    size = scene.mesh.normal_map.shape[:2]
    small = level_of_detail(scene, pixel_streams(scene, 64, 64), size)
    large = level_of_detail(scene, pixel_streams(scene, 512, 512), size)
    assert small.min() > 1.0 and np.median(small) > np.median(large) + 2.5
    assert (large >= 0).all()


def test_magnified_pixels_read_level_zero():
    scene = load_scene("sphere")
    streams = pixel_streams(scene, 512, 512)
    texels = scene.mesh.normal_map
    lod = level_of_detail(scene, streams, texels.shape[:2])
    near = lod == 0
    assert near.any()
    got = trilinear_normals(scene, streams, texels)[near]
    want = decode_normal_map(sample_bilinear(texels, streams.uv[near]))
    assert np.allclose(got, want)
