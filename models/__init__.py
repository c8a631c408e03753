"""What the unit computes: float references, the configuration, the ROM, the bit-exact
fixed-point model, the error budget and the stress suite. NumPy only."""

from .config import Config, PRESETS, preset
from .fixed import FixedFormat
from .flags import Flag, RTL_FLAG_BITS
from .fixed_model import FixedResult, encode_inputs, transform_codes, transform_columns, \
    transform_floats
from .reference import (closed_form, implicit_frame, inverse_transform, normalize,
                        polar_rotation, tbn_transform)
from .families.formula9.rom import r_exact, rom_address, rom_cells
from .rom import rom_codes
from .romfile import rom_contents, rom_metadata
from .budget import error_bound
from .stress import run_stress, stress_cases
from .families.classic.config import CLASSIC_PRESETS, ClassicConfig, classic_preset
from .families.classic.model import classic_codes, classic_reference

__all__ = ["Config", "PRESETS", "preset", "FixedFormat", "Flag", "RTL_FLAG_BITS",
           "FixedResult", "encode_inputs", "transform_codes", "transform_columns",
           "transform_floats", "closed_form", "implicit_frame", "inverse_transform", "normalize",
           "polar_rotation", "tbn_transform", "r_exact", "rom_address", "rom_cells", "rom_codes",
           "rom_contents", "rom_metadata", "error_bound", "run_stress", "stress_cases",
           "ClassicConfig", "CLASSIC_PRESETS", "classic_preset", "classic_codes",
           "classic_reference"]
