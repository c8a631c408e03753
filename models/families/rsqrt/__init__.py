"""The ``rsqrt`` family, the renormalizing datapath: R = 1/sqrt(h) of the rounded normal's
own h through an even-shift normalization and an interpolated table, N renormalized to first
order (:mod:`.datapath`; its bound :mod:`.budget`, its table's metadata :mod:`.romfile`)."""

from tangent_unit.models.families._interface import DatapathFamily, RomImage
from .budget import RSQRT_TERM_HELP, RSQRT_TERMS, rsqrt_bound, rsqrt_budget_table
from .datapath import rsqrt_datapath, rsqrt_words
from .romfile import index_scheme, rom_header, rsqrt_metadata
from .vectors import cell_vectors

__all__ = ["FAMILY", "RsqrtFamily"]

#: What each combinational step computes, for the schedule document.
RSQRT_STEPS = {
    "axis": "the pole policy's x, y (ax, +-az)",
    "h": "h = nx\\*nx + nz\\*nz",
    "norm": "m, k = normalize(h); addr, pole, f = index(m)",
    "c": "c = C0 + q(D\\*f)",
    "S": "P = ax\\*nx + az\\*nz, S = P + ay\\*ny",
    "Xn": "Xn = ax\\*nz - az\\*nx",
    "Xk": "Xk = Xn 2^k, q(Xk)",
    "x": "x = q(Xk - q(Xk)\\*c); pole policy; saturate",
    "Hk": "Hk = h 2^k, q(Hk)",
    "Pk": "Pk = P 2^k, q(Pk)",
    "Yk": "Yk = ay\\*q(Hk) - ny\\*q(Pk), q(Yk)",
    "Y": "Y = Yk - q(Yk)\\*c, q(Y)",
    "n2": "d = q((1 - h - ny\\*ny) / 2)",
    "D": "q(S)",
    "y": "y = q(Y + q(q(Y)\\*d)); pole policy; saturate",
    "z": "z = q(S + q(q(S)\\*d)); saturate",
    "out": "flags",
}


class RsqrtFamily(DatapathFamily):
    """The renormalizing datapath (:class:`~models.families.DatapathFamily`)."""

    name = "rsqrt"
    summary = "R = 1/sqrt(h) of the rounded normal by an interpolated table, N renormalized"
    inputs = ("ax", "ay", "az", "nx", "ny", "nz")
    terms = RSQRT_TERMS
    term_help = RSQRT_TERM_HELP
    schedule_steps = RSQRT_STEPS
    budget_cells = "the stress cases with unit inputs"
    renormalizes = True

    def check(self, config):
        if config.skip != "none":
            raise ValueError(f"`skip` must be 'none' when `r_from` is 'rsqrt' (its datapath "
                             f"has no short path: A . N is known only after its last "
                             f"products), not {config.skip!r}")
        # The table interpolates on the bits of m below its address: at least one must be
        # left of h's 2F fraction bits and of the offset's (rsqrt_layout's W >= 1).
        most = min(2 * config.in_format.frac_bits - 1, config.rom_format.frac_bits + 3) + 2
        if config.rom_index_bits > most:
            raise ValueError(f"`rom_entries` must be at most 2**{most} for an rsqrt table on "
                             f"{config.in_format} inputs with `rom_format` {config.rom_format}"
                             f" (a cell must leave m a bit to interpolate on), not "
                             f"{config.rom_entries}")
        if (config.rom_index, config.rom_value) != ("uniform", "minimax"):
            raise ValueError(f"`rom_index` and `rom_value` must be 'uniform' and 'minimax' when "
                             f"`r_from` is 'rsqrt' (cells on the normalized m, each centred "
                             f"for its interpolation), not {config.rom_index!r} and "
                             f"{config.rom_value!r}")

    def check_rom(self, config):
        # x = X' - q(X') c and Y = Y' - q(Y') c are exact before their one rounding: c
        # has at least the fraction bits that X' has beyond q(X')'s.
        least = max(8, 2 * config.in_format.frac_bits - config.num_format.frac_bits)
        if config.rom_format.frac_bits < least or config.rom_format.int_bits not in (-1, 0):
            raise ValueError(f"`rom_format` must be u0.F or u-1.F with F >= {least} when "
                             f"`r_from` is 'rsqrt' (c = 1 - 1/sqrt(m) is in [0, 0.5)), "
                             f"not {config.rom_format}")

    def rom_key_bits(self, config):
        raise NotImplementedError(
            f"configuration {config.name!r} renormalizes: its table is on the normalized m = h "
            f"4^k, not a segmented key")

    def graph(self, config):
        return rsqrt_datapath(config)

    def rom_address(self, key, config, *, out=None):
        raise NotImplementedError(
            f"configuration {config.name!r} renormalizes: its table's address is the window of m "
            f"(a 'window' rom_index node), not a key's")

    def rom_key_shift(self, config):
        raise NotImplementedError(
            f"configuration {config.name!r} renormalizes: its table's address is the window of m "
            f"(a 'window' rom_index node), not a key's")

    def rom_image(self, config):
        return RomImage(*rsqrt_words(config), tables=True)

    def rom_header(self, config):
        return rom_header(config)

    def index_scheme(self, config):
        return index_scheme(config)

    def rom_metadata(self, config):
        return rsqrt_metadata(config)

    def bound_terms(self, config, ny_max):
        return rsqrt_bound(config, ny_max)

    def budget_table(self, config, bands, *, random, seed, per_point, search, adversary,
                     bound):
        # No ROM cell per |Ny| to aim at: random vectors of every band and the stress cases.
        return rsqrt_budget_table(config, bands, random=random, seed=seed,
                                  adversary=adversary)

    def cell_vectors(self, config, *, seed=0):
        return cell_vectors(config, seed=seed)


FAMILY = RsqrtFamily()
