"""What formula (9)'s R table asks of its key: the ``ny`` family's |Ny| and the ``nxz``
family's h = Nx^2 + Nz^2 each implement :class:`RomKey` in their own folder and register it
here (:func:`register_key`) when their family is loaded; the shared table code
(:mod:`models.families.formula9.rom`) asks :func:`key_of` and names neither."""

from tangent_unit.registry import Registry

__all__ = ["RomKey", "KEYS", "register_key", "key_of", "rom_scheme"]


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


#: The keys of the loaded formula (9) families, by ``Config.r_from``.
KEYS = Registry("formula (9) ROM key", {})


def register_key(key):
    """Make ``key`` the one :func:`key_of` gives for configurations of its family."""
    return KEYS.register(key.name, key)


def key_of(config):
    """The :class:`RomKey` of ``config`` (its family is loaded: a Config is validated by its
    family before it exists)."""
    return KEYS.lookup(config.r_from)


def rom_scheme(config):
    """``(r_from, rom_index)`` of ``config``, refused (ValueError) where its key has no such
    index: a new ``rom_index`` must be built by a key, not fall through to another's."""
    key = key_of(config)
    if config.rom_index not in key.indexes:
        schemes = ", ".join(f"{k.name}/{i}" for k in KEYS.values() for i in k.indexes)
        raise ValueError(f"no ROM index for `r_from` {config.r_from!r} with `rom_index` "
                         f"{config.rom_index!r}; expected one of {schemes}")
    return key.name, config.rom_index
