"""``tangent-unit scene``'s argument checks at their exact bounds: the largest and smallest
value each takes, and the first it refuses on either side with its one-line message. The
rendering is replaced by a stop, so that a value taken costs no picture."""

import pytest

from tangent_unit.cli import main
from tests.tangent_unit._cli import usage_error


class _Reached(Exception):
    """The arguments passed every check: the rendering would start now."""


@pytest.fixture
def seen(monkeypatch):
    """What ``write_scene`` was asked for, once the checks let the arguments through (a
    value the checks should refuse but take then fails its test at once, rendering nothing)."""
    import tangent_unit.commands.scene as command
    asked = {}

    def write_scene(scene, config, output, *, size, tile, skip_pixels, simulator):
        asked.update(size=size, tile=tile, skip_pixels=skip_pixels, simulator=simulator)
        raise _Reached
    monkeypatch.setattr(command, "write_scene", write_scene)
    return asked


def _taken(argv, tmp_path):
    with pytest.raises(_Reached):
        main(["scene", "--scene", "floor", "--config", "paper", "-o", str(tmp_path / "out"),
              *argv])


@pytest.mark.parametrize("size", [16, 2048])
def test_the_size_bounds_are_taken(size, seen, tmp_path):
    """The bug it exists for: a bound of --size off by one (16 or 2048 refused)."""
    _taken(["--size", str(size), "--rtl-tile", "0", "--skip-pixels", "0"], tmp_path)
    assert seen["size"] == size


@pytest.mark.parametrize("size", [15, 2049])
def test_one_past_a_size_bound_is_refused(size, seen, tmp_path, capsys):
    """The first refused on either side, with the one-line message."""
    err = usage_error(["scene", "--scene", "floor", "-o", str(tmp_path / "out"), "--size",
                       str(size)], capsys)
    assert err == f"tangent-unit scene: error: --size must be between 16 and 2048, not {size}"


@pytest.mark.parametrize("tile", [0, 32])
def test_a_tile_from_none_to_the_whole_picture_is_taken(tile, seen, tmp_path):
    """The bug it exists for: a tile as large as the picture (or none) refused."""
    _taken(["--size", "32", "--rtl-tile", str(tile), "--skip-pixels", "0"], tmp_path)
    assert seen["tile"] == tile


@pytest.mark.parametrize("tile", [-1, 33])
def test_one_past_a_tile_bound_is_refused(tile, seen, tmp_path, capsys):
    """The first refused on either side (--rtl-tile=-1: argparse would take a lone -1 for
    an option), with the one-line message."""
    err = usage_error(["scene", "--scene", "floor", "-o", str(tmp_path / "out"), "--size",
                       "32", f"--rtl-tile={tile}"], capsys)
    assert err == (f"tangent-unit scene: error: --rtl-tile must be between 0 and --size (32), "
                   f"not {tile}")


@pytest.mark.parametrize("pixels", [0, 256])
def test_skip_pixels_from_none_to_every_pixel_are_taken(pixels, seen, tmp_path):
    """The bug it exists for: every pixel of the picture (16 x 16 = 256) refused as too
    many, or none refused."""
    _taken(["--size", "16", "--rtl-tile", "0", "--skip-pixels", str(pixels)], tmp_path)
    assert seen["skip_pixels"] == pixels


@pytest.mark.parametrize("pixels", [-1, 257])
def test_one_past_a_skip_pixels_bound_is_refused(pixels, seen, tmp_path, capsys):
    """The first refused on either side, with the one-line message."""
    err = usage_error(["scene", "--scene", "floor", "-o", str(tmp_path / "out"), "--size",
                       "16", "--rtl-tile", "0", f"--skip-pixels={pixels}"], capsys)
    assert err == (f"tangent-unit scene: error: --skip-pixels must be between 0 and the "
                   f"picture's 256 pixels, not {pixels}")


@pytest.mark.parametrize("size", [16, 200])
def test_the_defaults_under_each_simulator(size, seen, tmp_path, monkeypatch):
    """Under Verilator the whole frame and every pixel; under Amaranth a 64-pixel tile and
    SKIP_PIXELS (or the picture, where it is smaller). The bug it exists for: a default
    that leaves the picture, or Amaranth given the whole frame."""
    from tangent_unit.scenes.skip import SKIP_PIXELS
    from tangent_unit.sim import verilator
    monkeypatch.setattr(verilator, "available", lambda: "/usr/bin/verilator")
    _taken(["--size", str(size)], tmp_path)
    assert seen == {"size": size, "tile": size, "skip_pixels": size * size,
                    "simulator": "verilator"}
    _taken(["--size", str(size), "--rtl-sim", "amaranth"], tmp_path)
    assert seen == {"size": size, "tile": min(64, size),
                    "skip_pixels": min(SKIP_PIXELS, size * size), "simulator": "amaranth"}
