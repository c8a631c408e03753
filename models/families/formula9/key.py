"""What formula (9)'s R table asks of its key: the ``ny`` family's |Ny| and the ``nxz``
family's h = Nx^2 + Nz^2 each implement :class:`RomKey` in their own folder, as their
family's ``key``; the shared table code (:mod:`models.families.formula9.rom`) asks
:func:`key_of` (the configuration's family's key) and names neither."""

from tangent_unit.models.families import FAMILIES, family_of

__all__ = ["RomKey", "key_of", "rom_scheme"]


class RomKey:
    """The key a formula (9) ROM is indexed by (every member raises until a key defines it).

    Attributes
    ----------
    name : str, the family's name (``Config.r_from``)
    indexes : tuple of str, the ``rom_index`` schemes the key is indexed by
    is_ny : bool, the key is |Ny| itself (a band's edge falls on a key code)
    """

    name = None
    indexes = ()
    is_ny = False

    def key(self, n):
        """The key of each normal: (m, 3) int64 codes -> (m,) int64."""
        raise NotImplementedError

    def key_bits(self, config):
        """Bits of the key the index sees."""
        raise NotImplementedError

    def r_of_key(self, key):
        """R of the real key values (float64 array)."""
        raise NotImplementedError

    def address(self, key, config, *, out=None):
        """``(address, pole)`` of the key codes (pole None where no element is); the pole's
        addresses are overwritten by the caller."""
        raise NotImplementedError

    def key_shift(self, config):
        """The low bits of the key :meth:`address` does not read (the address and the pole
        are functions of ``key >> key_shift(config)``)."""
        raise NotImplementedError

    def cell_keys(self, config):
        """``(keys, codes)``: every key value the index sees, in increasing order, and the
        key codes (as :meth:`key` gives them) that reach each."""
        raise NotImplementedError

    def cell_key_range(self, lo, hi, ulp):
        """The real key values a cell with key codes ``lo``..``hi`` serves."""
        raise NotImplementedError

    def ny_cells(self, config, lo, hi, used, k_lo, k_hi):
        """``(lo, hi, used)`` in |Ny| codes of the unit normals each cell serves."""
        raise NotImplementedError

    def grid(self, config, k_lo):
        """The key each cell's ``grid`` value is R at."""
        raise NotImplementedError

    def pole_address(self, config):
        """The entry the ``clamp`` pole policy reads."""
        raise NotImplementedError

    def rtl_address(self, m, key, config, *, stage=None):
        """The ROM address and pole flag in Amaranth (the key's ``rtl.py``), bit for bit as
        :meth:`address`; ``stage`` as :func:`tangent_unit.rtl._arith.rom_address` says."""
        raise NotImplementedError

    def two_cycle_index(self, config):
        """Whether a timing-closed unit gives the index two cycles (a segmented index: its
        leading-one search in the first, the shift and the address multiplexer in the
        second)."""
        raise NotImplementedError

    def graph_key(self, g, config):
        """Add the key's nodes to the graph builder ``g``; the name of the key value."""
        raise NotImplementedError

    def index_scheme(self, config):
        """One line saying how the key picks the ROM address."""
        raise NotImplementedError

    def check(self, config):
        """Refuse (ValueError) a configuration the key cannot index."""
        raise NotImplementedError

    def band_cells(self, config, ny_max, lo, used, k_lo, k_hi):
        """For the budget: ``(keep, k_lo, k_hi, a, b, by)``, the cells a band vector reaches,
        their key range as the band sees it, the true |Ny| range of their vectors and the
        largest |Ny| code."""
        raise NotImplementedError

    def ny_of_key(self, key):
        """|Ny| of a unit normal whose key is ``key`` (a float)."""
        raise NotImplementedError

    def cell_normals(self, config, lo, hi, used, k_lo, k_hi, rng):
        """Normal codes at both ends of every used cell, in pairs (``lo``, ``hi``, ``used``:
        the |Ny| cells of :func:`~models.families.formula9.rom.rom_ny_cells`; ``k_lo``,
        ``k_hi``: the key range of every cell)."""
        raise NotImplementedError


def key_of(config):
    """The :class:`RomKey` of ``config``'s family (a formula (9) family's)."""
    family = family_of(config)
    key = getattr(family, "key", None)
    if key is None:
        raise TypeError(f"family {family.name!r} of configuration {config.name!r} has no "
                        f"formula (9) ROM key")
    return key


def rom_scheme(config):
    """``(r_from, rom_index)`` of ``config``, refused (ValueError) where its key has no such
    index: a new ``rom_index`` must be built by a key, not fall through to another's."""
    key = key_of(config)
    if config.rom_index not in key.indexes:
        keys = [f.key for f in FAMILIES.values() if getattr(f, "key", None) is not None]
        schemes = ", ".join(f"{k.name}/{i}" for k in keys for i in k.indexes)
        raise ValueError(f"no ROM index for `r_from` {config.r_from!r} with `rom_index` "
                         f"{config.rom_index!r}; expected one of {schemes}")
    return key.name, config.rom_index
