import numpy as np

from tangent_unit.scenes.convert import convert_normal_map
from tangent_unit.scenes.mapcache import cached_normal_map, map_key
from tangent_unit.scenes.scene import load_scene


def test_a_map_is_converted_once_then_read(tmp_path):
    mesh = load_scene("floor").mesh
    first = cached_normal_map(mesh, axis="x", cache_dir=tmp_path)
    again = cached_normal_map(mesh, axis="x", cache_dir=tmp_path)
    assert not first.hit and again.hit and again.converted.axis == "x"
    fresh = convert_normal_map(mesh, axis="x")
    assert np.array_equal(again.converted.texels, fresh.texels)
    assert np.array_equal(again.converted.covered, fresh.covered)
    assert len(list(tmp_path.iterdir())) == 1


def test_the_key_follows_the_axis_and_the_map(tmp_path):
    mesh = load_scene("floor").mesh
    other = type(mesh)(**{**mesh.__dict__, "normal_map": mesh.normal_map[::-1].copy()})
    keys = {map_key(mesh, axis="x"), map_key(mesh, axis="y"), map_key(other, axis="x")}
    assert len(keys) == 3


def test_a_damaged_or_foreign_file_is_a_miss(tmp_path):
    mesh = load_scene("floor").mesh
    cached_normal_map(mesh, axis="z", cache_dir=tmp_path)
    (path,) = tmp_path.iterdir()
    path.write_bytes(b"not a zip")
    again = cached_normal_map(mesh, axis="z", cache_dir=tmp_path)
    assert not again.hit
    # A file under this key that holds another key's map is not taken.
    other = next(p for p in [tmp_path / "other.npz"])
    path.rename(other)
    other.rename(tmp_path / f"{map_key(mesh, axis='x')}.npz")
    assert not cached_normal_map(mesh, axis="x", cache_dir=tmp_path).hit


def test_an_entry_with_the_key_but_not_the_maps_shape_is_a_miss(tmp_path):
    """An entry with the right key and the wrong shape was trusted (the barrel came out at
    9 dB, exit 0): what is read is checked against the mesh's map."""
    mesh = load_scene("floor").mesh
    first = cached_normal_map(mesh, axis="y", cache_dir=tmp_path)
    (path,) = tmp_path.iterdir()
    key = map_key(mesh, axis="y")
    h, w = mesh.normal_map.shape[:2]
    for texels, covered in ((first.converted.texels[: h // 2], first.converted.covered[: h // 2]),
                            (first.converted.texels.astype(np.float64),
                             first.converted.covered),
                            (first.converted.texels, first.converted.covered.astype(np.uint8))):
        np.savez(path, key=np.array(key), texels=texels, covered=covered)
        again = cached_normal_map(mesh, axis="y", cache_dir=tmp_path)
        assert not again.hit
        assert np.array_equal(again.converted.texels, first.converted.texels)
