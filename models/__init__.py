"""What the unit computes: float references, the configuration, the ROM, the bit-exact
fixed-point model, the error budget and the stress suite. NumPy only."""

from tangent_unit._lazy import lazy_exports

__all__ = ["Config", "PRESETS", "preset", "FixedFormat", "Flag", "RTL_FLAG_BITS",
           "FixedResult", "encode_inputs", "transform_codes", "transform_columns",
           "transform_floats", "closed_form", "implicit_frame", "inverse_transform", "normalize",
           "polar_rotation", "tbn_transform", "r_exact", "rom_address", "rom_cells", "rom_codes",
           "rom_contents", "rom_metadata", "error_bound", "run_stress", "stress_cases",
           "ClassicConfig", "CLASSIC_PRESETS", "classic_preset", "classic_codes",
           "classic_reference"]

# Each name from its module, imported on first use (importing one module imports no other).
lazy_exports(__name__, {
    ".config": ("Config", "PRESETS", "preset"),
    ".fixed": ("FixedFormat",),
    ".flags": ("Flag", "RTL_FLAG_BITS"),
    ".fixed_model": ("FixedResult", "encode_inputs", "transform_codes", "transform_columns",
                     "transform_floats"),
    ".reference": ("closed_form", "implicit_frame", "inverse_transform", "normalize",
                   "polar_rotation", "tbn_transform"),
    ".families.formula9.rom": ("r_exact", "rom_address", "rom_cells"),
    ".rom": ("rom_codes",),
    ".romfile": ("rom_contents", "rom_metadata"),
    ".budget": ("error_bound",),
    ".stress": ("run_stress", "stress_cases"),
    ".families.classic.config": ("CLASSIC_PRESETS", "ClassicConfig", "classic_preset"),
    ".families.classic.model": ("classic_codes", "classic_reference"),
})
