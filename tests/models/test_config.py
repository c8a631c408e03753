import json

import numpy as np
import pytest

from tangent_unit.models.config import CONFIG_VERSION, Config, PRESETS, preset
from tangent_unit.models.datapaths import datapath
from tangent_unit.models.errors import UserError
from tangent_unit.models.fixed import FixedFormat
from tangent_unit.models.families.formula9.rom import rom_real_values
from tangent_unit.models.rom import rom_codes


def test_paper_is_the_paper():
    c = preset("paper")
    assert c.rom_index == "uniform" and c.rom_entries == 1024
    assert c.index_rounding == "truncate" and c.rom_value == "grid"
    assert c.schedule == "figure2" and c.multipliers == 5
    assert c.rom_index_bits == 10


@pytest.mark.parametrize("name", list(PRESETS))
def test_json_round_trip(name):
    c = preset(name)
    again = Config.from_json(c.to_json())
    assert again == c
    data = json.loads(c.to_json())
    assert data["version"] == CONFIG_VERSION and data["in_format"] == str(c.in_format)


def test_presets_differ_only_where_named():
    paper, ii2, piped = preset("paper"), preset("paper-ii2"), preset("paper-pipelined")
    assert ii2 == paper.replace(name="paper-ii2", schedule="ii2")
    assert piped == paper.replace(name="paper-pipelined", schedule="pipelined", multipliers=8)
    # cheap changes the ROM (and the pole policy) only: the same datapath and multipliers.
    assert preset("cheap") == paper.replace(name="cheap", rom_index="segmented",
                                            rom_format="u7.9", rom_value="minimax",
                                            pole_policy="axis")


def test_formats_from_strings():
    c = Config(in_format="s1.17", out_format="s1.15", num_format="s1.17", dot_format="s1.17")
    assert c.in_format == FixedFormat(True, 1, 17) and c.in_format.width == 19


@pytest.mark.parametrize("changes, message", [
    (dict(rom_entries=1000),
     r"^`rom_entries` must be a power of two between 16 and 65536, not 1000$"),
    (dict(rom_entries=8),
     r"^`rom_entries` must be a power of two between 16 and 65536, not 8$"),
    (dict(rom_entries=32768),
     r"^`rom_entries` must be at most 2\*\*14 for a uniform index on s1\.14 inputs, "
     r"not 32768$"),
    (dict(rom_index="segmented", rom_entries=16),
     r"^`rom_entries` must be at least 32 for a segmented index on s1\.14 inputs, not 16$"),
    (dict(rom_index="segmentd"),
     r"^`rom_index` must be one of 'uniform', 'segmented', not 'segmentd'; "
     r"did you mean 'segmented'\?$"),
    (dict(schedule="fig2"),
     r"^`schedule` must be one of 'figure2', 'ii2', 'ii2-4', 'pipelined', not 'fig2'; "
     r"did you mean 'figure2'\?$"),
    (dict(out_rounding="round"),
     r"^`out_rounding` must be one of 'truncate', 'nearest', not 'round'$"),
    (dict(pole_policy="zero"), r"^`pole_policy` must be one of 'clamp', 'axis', not 'zero'$"),
    (dict(in_format="u1.14"), r"^`in_format` must be signed \(sI\.F\), not u1\.14$"),
    (dict(rom_format="s5.11"), r"^`rom_format` must be unsigned \(uI\.F\), not s5\.11$"),
    (dict(in_format="s1.2"),
     r"^`in_format` must have between 4 and 22 fraction bits, not s1\.2$"),
    (dict(in_format="s1.23"),
     r"^`in_format` must have between 4 and 22 fraction bits, not s1\.23$"),
    (dict(in_format="s41.1"),
     r"^`in_format`: `int_bits` must be an integer between -40 and 40, not 41$"),
    (dict(in_format="x1.14"),
     r"^`in_format`: a fixed-point format must look like 's1\.14' or 'u5\.11', not 'x1\.14'$"),
    (dict(num_format="s7.40", rom_format="u7.20"),
     r"^the formats make the intermediate Xn\*R 69 bits wide; at most 62 are "
     r"supported \(the model computes in 64-bit integers\)$"),
    (dict(rom_rounding="floor"),
     r"^`rom_rounding` must be one of 'truncate', 'nearest', not 'floor'$"),
    (dict(rom_format="u4.11"),
     r"^`rom_format` u4\.11 cannot hold the largest ROM value 22\.6329 \(max 15\.9995\); "
     r"it needs at least 5 integer bits$"),
    (dict(multipliers=0), r"^`multipliers` must be an integer between 1 and 16, not 0$"),
    (dict(name=""), r"^`name` must be a non-empty string, not ''$"),
    (dict(dot_format="s1,14"),
     r"^`dot_format`: a fixed-point format must look like 's1\.14' or 'u5\.11', "
     r"not 's1,14'$"),
    (dict(num_format=16), r"^`num_format` must be a fixed-point format such as 's1\.14', "
                          r"not 16$"),
])
def test_invalid_values_raise(changes, message):
    with pytest.raises(ValueError, match=message):
        Config(**changes)


def test_minimax_last_cell_needs_more_integer_bits():
    # The last uniform cell reaches |Ny| = 16383/16384 where R = 90.5; its minimax value is 36.2.
    with pytest.raises(ValueError, match=r"^`rom_format` u5\.11 cannot hold the largest ROM "
                                         r"value 36\.2\d+ \(max 31\.9995\); it needs at least "
                                         r"6 integer bits$"):
        Config(rom_value="minimax")


def test_unknown_preset():
    with pytest.raises(ValueError, match=r"^unknown configuration 'papr'; expected one of "
                                         r"paper, paper-ii2, paper-pipelined, accurate, nxz, "
                                         r"cheap, wide, floor, paper-asset, floor-asset, each "
                                         r"also as NAME-closed \(its timing-closed form\); "
                                         r"did you mean 'paper'\?$"):
        preset("papr")


def test_from_dict_errors():
    data = preset("paper").to_dict()
    with pytest.raises(ValueError, match=r"^unknown configuration field 'rom_entires'; "
                                         r"did you mean 'rom_entries'\?$"):
        Config.from_dict({**data, "rom_entires": 1024})
    with pytest.raises(ValueError, match=r"^configuration `version` must be an integer from 1 "
                                         r"to 6, not 99$"):
        Config.from_dict({**data, "version": 99})
    # True == 1 in Python: it used to read as version 1.
    with pytest.raises(ValueError, match=r"^configuration `version` must be an integer from 1 "
                                         r"to 6, not True$"):
        Config.from_dict({**data, "version": True})
    with pytest.raises(ValueError, match=r"^a configuration must be valid JSON: "):
        Config.from_json("{nope")
    with pytest.raises(ValueError, match=r"^a configuration must be a JSON object, not list$"):
        Config.from_json("[]")


def test_version_1_files_meant_the_paper_key():
    data = preset("accurate").to_dict()
    del data["r_from"], data["timing"], data["axis"], data["skip"], data["frame"], \
        data["frame_format"], data["delays"]
    assert Config.from_dict({**data, "version": 1}) == preset("accurate")
    with pytest.raises(UserError, match=r"^configuration lacks fields 'r_from', 'axis', "
                                        r"'timing', 'skip', 'frame', 'frame_format', 'delays'$"):
        Config.from_dict(data)


def test_version_2_files_meant_the_paper_axis():
    data = preset("accurate").replace(axis="z").to_dict()
    del data["axis"], data["skip"], data["frame"], data["frame_format"], data["delays"]
    assert Config.from_dict({**data, "version": 2}) == preset("accurate")
    # A version 2 file that names an axis is not a version 2 file.
    with pytest.raises(UserError, match=r"^a configuration of `version` 2 cannot give 'axis', "
                                        r"added in version 3; a file with it says `version` 6$"):
        Config.from_dict({**data, "version": 2, "axis": "z"})
    with pytest.raises(UserError, match=r"^configuration lacks fields 'axis', 'skip', "
                                        r"'frame', 'frame_format', 'delays'$"):
        Config.from_dict(data)


def test_version_3_files_meant_no_skip():
    data = preset("paper").replace(skip="facing").to_dict()
    del data["skip"], data["frame"], data["frame_format"], data["delays"]
    assert Config.from_dict({**data, "version": 3}) == preset("paper")
    with pytest.raises(UserError, match=r"^a configuration of `version` 3 cannot give 'skip', "
                                        r"added in version 4; a file with it says `version` 6$"):
        Config.from_dict({**data, "version": 3, "skip": "facing"})
    with pytest.raises(UserError, match=r"^configuration lacks fields 'skip', 'frame', "
                                        r"'frame_format', 'delays'$"):
        Config.from_dict(data)


def test_version_4_files_meant_the_unit_frame():
    data = preset("paper").replace(frame="asset", frame_format="s1.7").to_dict()
    del data["frame"], data["frame_format"], data["delays"]
    assert Config.from_dict({**data, "version": 4}) == preset("paper")
    with pytest.raises(UserError, match=r"^a configuration of `version` 4 cannot give 'frame', "
                                        r"added in version 5; a file with it says `version` 6$"):
        Config.from_dict({**data, "version": 4, "frame": "asset"})
    with pytest.raises(UserError, match=r"^configuration lacks fields 'frame', "
                                        r"'frame_format', 'delays'$"):
        Config.from_dict(data)


def test_version_5_files_meant_registers():
    data = preset("floor").to_dict()
    del data["delays"]
    assert Config.from_dict({**data, "version": 5}) == preset("floor").replace(
        delays="registers")
    with pytest.raises(UserError, match=r"^a configuration of `version` 5 cannot give "
                                        r"'delays', added in version 6; a file with it says "
                                        r"`version` 6$"):
        Config.from_dict({**data, "version": 5, "delays": "memory"})
    with pytest.raises(UserError, match=r"^configuration lacks field 'delays'$"):
        Config.from_dict(data)


def test_delays_is_checked():
    with pytest.raises(ValueError, match=r"^`delays` must be one of 'registers', 'memory', "
                                         r"not 'ram'$"):
        Config(delays="ram")


def test_frame_is_checked():
    with pytest.raises(ValueError, match=r"^`frame` must be one of 'unit', 'asset', not "
                                         r"'assets'; did you mean 'asset'\?$"):
        Config(frame="assets")
    with pytest.raises(ValueError, match=r"^`frame_format` must hold \+1.0 \(a cosine of 1: at "
                                         r"least one integer bit\), not s0.9$"):
        Config(frame_format="s0.9")
    with pytest.raises(ValueError, match=r"^`frame_format` must be signed \(sI.F\), not "
                                         r"u1.9$"):
        Config(frame_format="u1.9")


def test_skip_is_checked():
    with pytest.raises(ValueError, match=r"^`skip` must be one of 'none', 'facing', not "
                                         r"'always'$"):
        preset("paper").replace(skip="always")


def test_axis_is_checked_and_kept():
    with pytest.raises(ValueError, match=r"^`axis` must be one of 'x', 'y', 'z', not 'w'$"):
        Config(axis="w")
    c = preset("paper").replace(axis="x")
    assert Config.from_json(c.to_json()) == c and c.to_dict()["axis"] == "x"


def test_from_dict_refuses_missing_fields():
    data = preset("paper").to_dict()
    del data["rom_format"], data["schedule"]
    with pytest.raises(UserError, match=r"^configuration lacks fields 'rom_format', "
                                        r"'schedule'$"):
        Config.from_dict(data)
    with pytest.raises(UserError, match=r"^configuration lacks field 'name'$"):
        Config.from_dict({k: v for k, v in preset("paper").to_dict().items() if k != "name"})


@pytest.mark.parametrize("name", PRESETS)
def test_saved_presets_load_back(name):
    assert Config.from_dict(preset(name).to_dict()) == preset(name)


def test_from_dict_errors_are_user_errors():
    data = preset("paper").to_dict()
    with pytest.raises(UserError, match=r"^`rom_entries` must be a power of two between 16 "
                                        r"and 65536, not 1000$"):
        Config.from_dict({**data, "rom_entries": 1000})
    with pytest.raises(UserError, match=r"^unknown configuration field 'x'$"):
        Config.from_dict({**data, "x": 1})


def test_segmented_geometry():
    # (F - M + 1) * 2**M entries: 14 fraction bits and 4096 entries give M = 9 (3072 used).
    assert preset("accurate").rom_mantissa_bits == 9
    assert Config(rom_index="segmented", rom_entries=32, rom_format="u7.9").rom_mantissa_bits == 1
    assert Config(rom_index="segmented", rom_entries=16384,
                  rom_format="u7.9").rom_mantissa_bits == 14


def test_widest_supported_configuration_builds():
    c = Config(in_format="s1.20", dot_format="s1.20", num_format="s1.20", out_format="s1.20",
               rom_entries=16384, rom_format="u10.18")
    assert max(v.width for v in datapath(c).values.values()) <= 62


def test_rom_rounding_truncates():
    nearest, truncate = preset("paper"), preset("paper").replace(rom_rounding="truncate")
    exact = rom_real_values(nearest) * 2 ** 11
    assert (rom_codes(truncate) == np.floor(exact)).all()
    assert (rom_codes(nearest) == np.floor(exact + 0.5)).all()
