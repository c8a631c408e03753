"""The ``nxz`` family's key: h = Nx^2 + Nz^2 of the rounded normal, exact with 2F fraction
bits; the index keeps F of them (hk = h >> F), segmented, and R(k) = 1 / sqrt(k). For the
rounded N this is the length of its own horizontal part, so R * (Ax Nz - Az Nx) stays a
rotation however N was rounded."""

import numpy as np

from tangent_unit.models.families.formula9.key import RomKey, rom_scheme
from tangent_unit.models.families._normals import normals_at_h
from tangent_unit.models.tables import segmented_address

__all__ = ["NxzKey"]


def _largest_hk(config):
    """The largest hk = (Nx^2 + Nz^2) >> F that two input codes make."""
    return (2 * config.in_format.min_code ** 2) >> config.in_format.frac_bits


class NxzKey(RomKey):
    """h = Nx^2 + Nz^2 (:class:`~models.families.formula9.key.RomKey`)."""

    name = "nxz"
    indexes = ("segmented",)

    def key(self, n):
        return n[:, 0] * n[:, 0] + n[:, 2] * n[:, 2]

    def key_bits(self, config):
        return _largest_hk(config).bit_length()

    def r_of_key(self, key):
        with np.errstate(divide="ignore", invalid="ignore"):
            return 1.0 / np.sqrt(key)

    def address(self, key, config, *, out=None):
        rom_scheme(config)
        u = np.right_shift(key, config.in_format.frac_bits)
        pole = u == 0
        address = segmented_address(u, config.rom_mantissa_bits, out=out)
        return address, (pole if pole.any() else None)

    def key_shift(self, config):
        # The index reads hk = h >> F only.
        return config.in_format.frac_bits

    def cell_keys(self, config):
        keys = np.arange(1, _largest_hk(config) + 1, dtype=np.int64)    # every hk but 0
        return keys, keys << config.in_format.frac_bits

    def cell_key_range(self, lo, hi, ulp):
        # h from its first hk code up to, not including, the next cell's.
        return lo * ulp, (hi + 1) * ulp

    def ny_cells(self, config, lo, hi, used, k_lo, k_hi):
        scale = 1 << config.in_format.frac_bits
        # |Ny| = sqrt(1 - h) for a unit N: the cell's largest h gives its smallest |Ny| (a narrow
        # cell can lie within one |Ny| code: the range is widened to whole codes).
        ny_lo = np.floor(np.sqrt(np.clip(1.0 - k_hi, 0.0, 1.0)) * scale).astype(np.int64)
        ny_hi = np.ceil(np.sqrt(np.clip(1.0 - k_lo, 0.0, 1.0)) * scale).astype(np.int64)
        used = used & (k_lo < 1.0)
        return np.where(used, ny_lo, -1), np.where(used, np.minimum(ny_hi, scale - 1), -1), used

    def grid(self, config, k_lo):
        return k_lo

    def pole_address(self, config):
        rom_scheme(config)
        return 1            # hk = 1, the cell nearest hk = 0

    def rtl_address(self, m, key, config, *, stage=None):
        # Amaranth, imported where the RTL is built only.
        from .rtl import rtl_address
        return rtl_address(m, key, config, stage=stage)

    def two_cycle_index(self, config):
        rom_scheme(config)
        return True                 # segmented, always

    def graph_key(self, g, config):
        g.step = "h"
        g.mul("nx*nx", "nx", "nx")
        g.mul("nz*nz", "nz", "nz")
        return g.add("h", [(1, "nx*nx"), (1, "nz*nz")])

    def index_scheme(self, config):
        frac = config.in_format.frac_bits
        mbits = config.rom_mantissa_bits
        return (f"segmented on h = Nx^2 + Nz^2: on hk = h >> {frac} (h to {frac} fraction "
                f"bits), address = hk below 2^{mbits}, else (leading-one position of hk - "
                f"{mbits - 1}) then the {mbits} bits below the leading one; hk = 0 is the pole")

    def check(self, config):
        if config.rom_index != "segmented":
            raise ValueError(f"`rom_index` must be 'segmented' when `r_from` is 'nxz' (R = "
                             f"1 / sqrt(h) needs cells that shrink as h goes to 0), not "
                             f"{config.rom_index!r}")

    def band_cells(self, config, ny_max, lo, used, k_lo, k_hi):
        q = config.in_format.ulp
        h = q / 2
        # The key is h-hat = nx-hat^2 + nz-hat^2 of the rounded normal; a unit normal's
        # own h = 1 - Ny^2 differs from it by at most 2 h_q |(nx, nz)|_1 + 2 h_q^2.
        with np.errstate(invalid="ignore"):
            delta = 2 * h * np.sqrt(2 * np.clip(k_hi + 4 * h, 0.0, 1.0)) + 2 * h * h
            a = np.sqrt(1.0 - np.clip(k_hi + delta, 0.0, 1.0))
            b = np.sqrt(1.0 - np.clip(k_lo - delta, 0.0, 1.0))
        keep = used & (a <= ny_max) & (k_lo < 1.0 + delta)
        b = np.minimum(b, ny_max)
        k_lo = np.maximum(k_lo, 1.0 - ny_max * ny_max - delta)
        by = np.minimum(b + h, 1.0)
        return keep, k_lo, k_hi, a, b, by

    def ny_of_key(self, key):
        return float(np.sqrt(max(0.0, 1.0 - key)))

    def cell_normals(self, config, lo, hi, used, k_lo, k_hi, rng):
        # Nx truncated from the azimuth, Nz the code that puts h nearest the cell's end inside
        # the cell, and Ny the code that makes N nearest unit length.
        one = 1 << config.in_format.frac_bits
        # The cell's h-hat codes (2F fraction bits) run from k_lo to just below k_hi.
        ends = np.stack([k_lo[used] * one * one, k_hi[used] * one * one - 1], axis=1)
        return normals_at_h(ends.reshape(-1), one, rng)
