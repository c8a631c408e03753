import importlib
import re

import numpy as np
import pytest

from tangent_unit.models.config import preset
from tangent_unit.scenes.render import render
from tangent_unit.scenes.rtl_tile import rtl_tile, tile_region
from tangent_unit.scenes.scene import load_scene
from tangent_unit.rtl.export import VERILOG_FILE
from tangent_unit.sim.rtl_run import RTL_SIMULATORS

pytestmark = pytest.mark.sim


@pytest.fixture(scope="module")
def sphere_frame():
    scene = load_scene("sphere")
    return scene, render(scene, [preset("paper"), preset("paper-pipelined")], size=64)


@pytest.mark.parametrize("simulator", RTL_SIMULATORS)
@pytest.mark.parametrize("name", ["paper", "paper-pipelined"])
def test_tile_through_the_rtl_is_bit_exact(sphere_frame, name, simulator):
    scene, frame = sphere_frame
    result = rtl_tile(scene, frame, preset(name), size=6, simulator=simulator)
    assert result.simulator == simulator
    assert result.region[2] == 6
    assert result.keep.sum() == 36                  # the sphere fills the middle
    assert result.vectors == 3 * 36
    assert result.mismatches == 0 and result.worst_levels == 0
    assert result.cycles >= result.vectors * (4 if name == "paper" else 1)


@pytest.mark.parametrize("simulator", RTL_SIMULATORS)
def test_a_model_the_rtl_does_not_match_is_counted(sphere_frame, monkeypatch, simulator):
    scene, frame = sphere_frame
    module = importlib.import_module("tangent_unit.scenes.rtl_tile")
    real = module.transform_codes

    def off_by_one(a, n, config, **kwargs):
        result = real(a, n, config, **kwargs)
        codes = result.codes.copy()
        codes[::2, 0] += 1
        return type(result)(codes=codes, flags=result.flags)

    monkeypatch.setattr(module, "transform_codes", off_by_one)
    result = rtl_tile(scene, frame, preset("paper"), size=4, simulator=simulator)
    assert result.mismatches == (result.vectors + 1) // 2


def test_the_whole_frame_through_verilator_is_the_models_picture(sphere_frame):
    scene, frame = sphere_frame
    result = rtl_tile(scene, frame, preset("paper"), size=64, simulator="verilator")
    assert result.region == (0, 0, 64) and result.keep.all()
    assert result.vectors == 3 * len(frame.streams.pixels) and result.mismatches == 0
    assert result.worst_levels == 0 and result.builds


def test_a_verilog_that_differs_from_the_model_is_caught_over_the_frame(sphere_frame,
                                                                         monkeypatch):
    """The planted fault of the Verilator path: the low bit of the exported Verilog's x
    output flipped is counted on every vector."""
    scene, frame = sphere_frame
    module = importlib.import_module("tangent_unit.sim.external")
    real = module.write_export

    def flipped(config, directory, **kwargs):
        written = real(config, directory, **kwargs)
        path = f"{directory}/{VERILOG_FILE}"
        with open(path) as file:
            text = file.read()
        with open(path, "w") as file:
            planted, count = re.subn(r"(    out_x <= )([^;]+);", r"\1\2 ^ 16'h0001;", text)
            assert count == 1
            file.write(planted)
        return written
    monkeypatch.setattr(module, "write_export", flipped)
    result = rtl_tile(scene, frame, preset("paper"), size=64, simulator="verilator")
    assert result.mismatches == result.vectors


def test_tile_region_stays_inside_the_picture(sphere_frame):
    _, frame = sphere_frame
    c, r, s = tile_region(frame.streams, 64)
    assert (c, r, s) == (0, 0, 64)
    c, r, s = tile_region(frame.streams, 10)
    rows, cols = np.divmod(frame.streams.pixels, 64)
    assert abs(c + 5 - cols.mean()) <= 1 and abs(r + 5 - rows.mean()) <= 1
