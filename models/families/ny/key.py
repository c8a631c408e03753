"""The ``ny`` family's key (the paper's): |Ny|, a code of ``in_format`` (F fraction bits),
R(k) = 1 / sqrt(1 - k^2), indexed uniformly (the paper) or segmented on 1 - |Ny|."""

import math

import numpy as np

from tangent_unit.models.families.formula9.key import RomKey, rom_scheme
from tangent_unit.models.families.formula9.rom import r_exact
from tangent_unit.models.reference import unit_normal
from tangent_unit.models.tables import segmented_address

__all__ = ["NyKey"]


class NyKey(RomKey):
    """|Ny| (:class:`~models.families.formula9.key.RomKey`)."""

    name = "ny"
    indexes = ("uniform", "segmented")
    is_ny = True

    def key(self, n):
        return np.abs(n[:, 1])

    def key_bits(self, config):
        return config.in_format.frac_bits

    def r_of_key(self, key):
        return r_exact(key)

    def address(self, key, config, *, out=None):
        # The graph's key is the signed Ny (the ROM index reads its magnitude).
        key = np.abs(key, out=out)
        frac = config.in_format.frac_bits
        entries = config.rom_entries
        if rom_scheme(config)[1] == "uniform":
            shift = frac - config.rom_index_bits
            if config.index_rounding == "nearest" and shift > 0:
                address = np.add(key, 1 << (shift - 1), out=out)
                np.right_shift(address, shift, out=address)
            else:
                address = np.right_shift(key, shift, out=out)
            if address.size == 0 or address.max() < entries:
                return address, None
            return address, address >= entries
        # u = the ones' complement of the F-bit |Ny| code, 1 - ulp - |Ny|: 0 next to the pole.
        u = ((1 << frac) - 1) - key
        pole = u < 0
        u[pole] = 0
        address = segmented_address(u, config.rom_mantissa_bits, out=out)
        return address, (pole if pole.any() else None)

    def key_shift(self, config):
        # Every bit of |Ny| can move the address (a segmented index reads them all).
        return 0

    def cell_keys(self, config):
        keys = np.arange(0, 1 << config.in_format.frac_bits, dtype=np.int64)
        return keys, keys

    def cell_key_range(self, lo, hi, ulp):
        return lo * ulp, hi * ulp

    def ny_cells(self, config, lo, hi, used, k_lo, k_hi):
        return lo, hi, used

    def grid(self, config, k_lo):
        if rom_scheme(config)[1] == "uniform":
            return np.arange(config.rom_entries) / config.rom_entries
        return k_lo

    def pole_address(self, config):
        # The last entry of a uniform index; address 0 (u = 0) of a segmented one.
        return config.rom_entries - 1 if rom_scheme(config)[1] == "uniform" else 0

    def rtl_address(self, m, key, config, *, stage=None):
        # Amaranth, imported where the RTL is built only.
        from .rtl import rtl_address
        return rtl_address(m, key, config, stage=stage)

    def two_cycle_index(self, config):
        return rom_scheme(config)[1] == "segmented"

    def graph_key(self, g, config):
        return "ny"

    def index_scheme(self, config):
        frac = config.in_format.frac_bits
        if config.rom_index == "uniform":
            how = "rounded to nearest" if config.index_rounding == "nearest" else "truncated"
            return (f"uniform: address = |Ny| {how} to {config.rom_index_bits} fraction bits "
                    f"(the {config.in_format} code >> {frac - config.rom_index_bits})")
        mbits = config.rom_mantissa_bits
        return (f"segmented: on u = 1 - 2^-{frac} - |Ny| (the ones' complement of the code), "
                f"address = u below 2^{mbits}, else (leading-one position of u - {mbits - 1}) "
                f"then the {mbits} bits below the leading one")

    def check(self, config):
        if config.rom_index == "uniform" and config.rom_index_bits > config.in_format.frac_bits:
            raise ValueError(f"`rom_entries` must be at most 2**{config.in_format.frac_bits} "
                             f"for a uniform index on {config.in_format} inputs, not "
                             f"{config.rom_entries}")

    def band_cells(self, config, ny_max, lo, used, k_lo, k_hi):
        q = config.in_format.ulp
        h = q / 2
        top = math.floor(ny_max / q + 0.5)          # largest |Ny| code of a band vector
        keep = used & (lo <= top)
        k_hi = np.minimum(k_hi, top * q)
        a = np.maximum(k_lo - h, 0.0)               # true |Ny| of the cell's vectors
        b = np.minimum(k_hi + h, ny_max)
        return keep, k_lo, k_hi, a, b, k_hi

    def ny_of_key(self, key):
        return key

    def cell_normals(self, config, lo, hi, used, k_lo, k_hi, rng):
        # Nx, Nz are the unit normal's rounded to codes and Ny its exact code.
        fmt = config.in_format
        mag = np.stack([lo[used], hi[used]], axis=1).reshape(-1)
        count = len(mag)
        ny_code = mag * rng.choice(np.array([-1, 1]), count)
        n, _ = fmt.encode(unit_normal(fmt.decode(ny_code), rng.uniform(-np.pi, np.pi, count)))
        n[:, 1] = ny_code
        return n
