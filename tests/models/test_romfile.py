import math
import re

import numpy as np
import pytest

from tangent_unit.models.config import Config, PRESETS, preset
from tangent_unit.models.romfile import (METADATA_BANDS, ROM_FORMATS, rom_contents,
                                         rom_metadata)
from tangent_unit.models.rom import rom_image
from tangent_unit.models.rom import rom_codes
from tests.models._scalar import _address, _address_nxz
from tests.tolerances import FLOAT_RELATIVE

CONFIGS = [preset(name) for name in PRESETS] + [
    Config(name="seg-small", rom_index="segmented", rom_entries=64, rom_format="u7.9",
           rom_value="minimax", pole_policy="axis"),
    Config(name="wide-rom", in_format="s1.17", rom_entries=4096, rom_format="u6.13"),
]
IDS = [c.name for c in CONFIGS]


def _parse_hex(text, config):
    lines = text.split("\n")
    assert lines[-1] == "" and len(lines) == config.rom_entries + 1
    digits = math.ceil(rom_image(config).width / 4)
    for line in lines[:-1]:
        assert re.fullmatch(f"[0-9a-f]{{{digits}}}", line), line
    return [int(line, 16) for line in lines[:-1]]


def _parse_mif(text):
    lines = [line.strip() for line in text.splitlines()]
    assert lines[0].startswith("-- ")
    header = dict(re.fullmatch(r"(\w+)=(\w+);", line).groups() for line in lines[1:5])
    assert lines[5] == "CONTENT BEGIN" and lines[-1] == "END;"
    words = {}
    for line in lines[6:-1]:
        address, word = re.fullmatch(r"(\d+) : ([0-9a-f]+);", line).groups()
        words[int(address)] = int(word, 16)
    return header, [words[k] for k in range(len(words))]


def _parse_coe(text):
    lines = text.splitlines()
    assert lines[0].startswith("; ")
    assert lines[1] == "memory_initialization_radix=16;"
    assert lines[2] == "memory_initialization_vector="
    body = lines[3:]
    assert all(line.endswith(",") for line in body[:-1]) and body[-1].endswith(";")
    return [int(line[:-1], 16) for line in body]


def test_paper_hex_is_r_of_k_over_1024():
    """Every line k of paper's hex file is R(k/1024) rounded to u5.11, recomputed here from
    the exact formula with Python's math (not rom_codes)."""
    words = _parse_hex(rom_contents(preset("paper"), "hex"), preset("paper"))
    assert len(words) == 1024
    for k, word in enumerate(words):
        r = 1.0 / math.sqrt(1.0 - (k / 1024) ** 2)
        assert word == math.floor(r * 2048 + 0.5), k
    assert words[0] == 0x0800 and words[1023] == 0xb510   # R(0) = 1.0, R(1023/1024) = 22.63


@pytest.mark.parametrize("c", CONFIGS, ids=IDS)
def test_every_format_parses_back_to_the_rom(c):
    codes = rom_codes(c).tolist()
    assert _parse_hex(rom_contents(c, "hex"), c) == codes
    header, words = _parse_mif(rom_contents(c, "mif"))
    assert header == {"WIDTH": str(rom_image(c).width), "DEPTH": str(c.rom_entries),
                      "ADDRESS_RADIX": "UNS", "DATA_RADIX": "HEX"}
    assert words == codes
    assert _parse_coe(rom_contents(c, "coe")) == codes
    assert max(codes) < 1 << rom_image(c).width


def test_default_format_is_hex():
    assert rom_contents(preset("paper")) == rom_contents(preset("paper"), "hex")


def test_unknown_format_raises():
    with pytest.raises(ValueError, match=r"^`fmt` must be one of 'hex', 'mif', 'coe', "
                                         r"not 'bin'$"):
        rom_contents(preset("paper"), "bin")
    assert ROM_FORMATS == ("hex", "mif", "coe")


def _brute_force_errors(c):
    """|rom / R - 1| for every |Ny| code below the pole, with the scalar address function."""
    frac = c.in_format.frac_bits
    rom = rom_codes(c) * c.rom_format.ulp
    errors = []
    for code in range(1 << frac):
        address, pole = _address(code, c)
        if pole:
            continue
        r = 1.0 / math.sqrt(1.0 - (code / (1 << frac)) ** 2)
        errors.append((abs(rom[address] / r - 1.0), code, address))
    return errors


# paper-ii2 and paper-pipelined have paper's ROM.
NY_KEYED = [c for c in CONFIGS if c.r_from == "ny" and c.name not in ("paper-ii2",
                                                                       "paper-pipelined")]


@pytest.mark.parametrize("c", NY_KEYED, ids=[c.name for c in NY_KEYED])
def test_metadata_worst_error_is_the_brute_force_worst(c):
    meta = rom_metadata(c)
    errors = _brute_force_errors(c)
    worst, code, address = max(errors)
    w = meta["worst_relative_error"]
    assert w["value"] == pytest.approx(worst, rel=FLOAT_RELATIVE)
    assert (w["ny_code"], w["entry"]) == (code, address)
    lo, hi = w["cell_ny_codes"]
    assert lo <= code <= hi
    for band in meta["worst_relative_error_by_band"]:
        limit = band["ny_max"] * (1 << c.in_format.frac_bits)
        expected = max(e for e, k, _ in errors if k <= limit)
        assert band["value"] == pytest.approx(expected, rel=FLOAT_RELATIVE), band
    assert [b["ny_max"] for b in meta["worst_relative_error_by_band"]] == list(METADATA_BANDS)


def test_nxz_metadata_worst_error_is_the_brute_force_worst():
    # Every hk = h >> F code: the cell serves h from hk to hk + 1 codes, where R = 1/sqrt(h)
    # is farthest from the stored value at one of the two ends.
    c = preset("nxz")
    frac = c.in_format.frac_bits
    rom = rom_codes(c) * c.rom_format.ulp
    worst = (0.0, 0, 0)
    top = (2 * c.in_format.min_code ** 2) >> frac     # the largest hk of any two codes
    for hk in range(1, top + 1):
        address, pole = _address_nxz(hk << frac, c)
        assert not pole
        for h in (hk, hk + 1):
            worst = max(worst, (abs(rom[address] * math.sqrt(h / (1 << frac)) - 1.0), h,
                                address))
    w = rom_metadata(c)["worst_relative_error"]
    assert w["value"] == pytest.approx(worst[0], rel=FLOAT_RELATIVE)
    assert (w["key"] * (1 << frac), w["entry"]) == worst[1:]


def test_paper_metadata():
    meta = rom_metadata(preset("paper"))
    assert meta["entries"] == meta["used_entries"] == 1024
    assert meta["address_bits"] == 10 and meta["word_bits"] == 16
    assert meta["value_format"] == "u5.11" and meta["rom_value"] == "grid"
    assert meta["index_scheme"]["rom_index"] == "uniform"
    assert meta["index_scheme"]["description"] == (
        "uniform: address = |Ny| truncated to 10 fraction bits (the s1.14 code >> 4)")
    assert meta["config"] == preset("paper").to_dict()
    # The last cell serves |Ny| up to 16383/16384 with R(1023/1024): 3/4 too small there.
    w = meta["worst_relative_error"]
    assert (w["entry"], w["ny_code"]) == (1023, 16383)
    r_last = 1.0 / math.sqrt(1.0 - (16383 / 16384) ** 2)
    assert w["value"] == pytest.approx(1.0 - 0xb510 / 2048 / r_last, rel=FLOAT_RELATIVE)
    # Rounding to u5.11 alone: at most half an ulp (2**-12) over the smallest R (1.0).
    q = meta["worst_rounding_error"]
    assert 0.0 < q["value"] <= 2.0 ** -12
    reals = np.array([1.0 / math.sqrt(1.0 - (k / 1024) ** 2) for k in range(1024)])
    stored = np.floor(reals * 2048 + 0.5) / 2048
    assert q["value"] == pytest.approx(np.abs(stored / reals - 1).max(), rel=FLOAT_RELATIVE)
    assert q["entry"] == int(np.argmax(np.abs(stored / reals - 1)))


def test_segmented_metadata_counts_unused_entries():
    c = preset("accurate")
    meta = rom_metadata(c)
    assert meta["entries"] == 4096 and meta["address_bits"] == 12
    assert meta["used_entries"] == int(np.count_nonzero(rom_codes(c)))
    assert meta["used_entries"] < meta["entries"]
    assert meta["index_scheme"]["description"] == (
        "segmented: on u = 1 - 2^-14 - |Ny| (the ones' complement of the code), address = u "
        "below 2^9, else (leading-one position of u - 8) then the 9 bits below the leading one")
