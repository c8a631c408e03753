"""Formula (9) as a family: the ``ny`` and ``nxz`` families are one
:class:`Formula9Family` each, with their own :class:`~.key.RomKey`."""

import math

from tangent_unit.models.families._interface import DatapathFamily, RomImage
from .budget import TERM_HELP, TERMS, formula9_bound, formula9_budget_table
from .datapath import formula9_datapath
from .rom import rom_address, rom_codes, rom_real_values
from .romfile import rom_header, rom_metadata
from .vectors import cell_vectors

__all__ = ["Formula9Family", "FORMULA9_STEPS"]

#: The formula of each step of formula (9), for the schedule document.
FORMULA9_STEPS = {
    "addr": "addr, pole = index(\\|ny\\|)",
    "S": "S = ax\\*nx + ay\\*ny + az\\*nz",
    "D": "D = q(S)",
    "Xn": "Xn = q(ax\\*nz - az\\*nx)",
    "Yn": "Yn = q(ay - ny\\*D)",
    "out": "x = q(Xn\\*R), y = q(Yn\\*R), z = q(S); pole policy; saturate",
}


class Formula9Family(DatapathFamily):
    """Formula (9) with R from a ROM on ``key`` (a :class:`~.key.RomKey`, registered here)."""

    inputs = ("ax", "ay", "az", "nx", "ny", "nz")
    terms = TERMS
    term_help = TERM_HELP
    budget_cells = "every ROM cell, adversarial A and N at both ends, then a local search"

    def __init__(self, key, summary, schedule_steps):
        self.key = key
        self.name = key.name
        self.summary = summary
        self.schedule_steps = schedule_steps

    def check(self, config):
        self.key.check(config)

    def check_rom(self, config):
        if rom_codes(config).max() > config.rom_format.max_code:
            fmt = config.rom_format
            largest = float(rom_real_values(config).max())
            need = max(1, math.ceil(math.log2(largest + fmt.ulp)))
            raise ValueError(f"`rom_format` {fmt} cannot hold the largest ROM value "
                             f"{largest:.4f} (max {fmt.max_code * fmt.ulp:.4f}); it needs at "
                             f"least {need} integer bits")

    def rom_key_bits(self, config):
        return self.key.key_bits(config)

    def graph(self, config):
        return formula9_datapath(config)

    def rom_address(self, key, config, *, out=None):
        return rom_address(key, config, out=out)

    def rom_key_shift(self, config):
        return self.key.key_shift(config)

    def rom_image(self, config):
        return RomImage(rom_codes(config), config.rom_format.width, str(config.rom_format))

    def rom_header(self, config):
        return rom_header(config)

    def index_scheme(self, config):
        return self.key.index_scheme(config)

    def rom_metadata(self, config):
        return rom_metadata(config)

    def bound_terms(self, config, ny_max):
        return formula9_bound(config, ny_max)

    def budget_table(self, config, bands, *, random, seed, per_point, search, adversary,
                     bound):
        return formula9_budget_table(config, bands, random=random, seed=seed,
                                     per_point=per_point, search=search, adversary=adversary,
                                     bound=bound)

    def cell_vectors(self, config, *, seed=0):
        return cell_vectors(config, seed=seed)
