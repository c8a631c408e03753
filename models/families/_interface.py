"""What a datapath family is: the one interface the core asks.

A family is one way to compute the unit's outputs: formula (9) with R read by |Ny|
(``ny``, the paper) or by Nx^2 + Nz^2 (``nxz``), the renormalizing datapath (``rsqrt``), the
classic TBN baseline (``classic``). Each lives in a folder of its own under
:mod:`models.families` and exposes one :class:`DatapathFamily`; the core (the graph and its
evaluator, the RTL builder, the ROM files, the budget and stress drivers, the exports, the
benchmark) asks the family of a configuration (:func:`models.families.family_of`) and never
names one. A new family is a folder and its name in :data:`models.families.NAMES`.
"""

from typing import NamedTuple

__all__ = ["DatapathFamily", "RomImage", "MEMBERS"]


class RomImage(NamedTuple):
    """The words of a family's table, as the RTL initializes its ROM and the contents file
    holds them: one word per entry, ``width`` bits, ``layout`` saying what the bits hold;
    ``tables``: the words are a cell's tables side by side (or a table other than R's), not
    one R value each."""

    words: object           # (entries,) int64
    width: int
    layout: str
    tables: bool = False


#: The members every family has (the contract test checks each).
MEMBERS = ("name", "summary", "r_from", "takes_frames", "bounded_formats", "inputs", "terms", "term_help", "schedule_steps", "check",
           "check_rom", "rom_key_bits", "graph", "rom_address", "rom_key_shift", "rom_image", "rom_header", "index_scheme", "rom_metadata", "bound_terms",
           "budget_table", "budget_cells", "cell_vectors", "renormalizes")


class DatapathFamily:
    """The interface (every method raises until a family defines it; the attributes have
    the defaults of a formula (9)-like family).

    Attributes
    ----------
    name : str
        The registry's name (a :class:`~models.config.Config`'s ``r_from``; ``classic``).
    summary : str
        One line for help texts and docs.
    inputs : tuple of str
        The input values of the datapath before the optional ports (cull, the asset frame).
    terms, term_help : tuple of str, dict
        The error budget's terms, in the order tables print them, and what each is.
    schedule_steps : dict
        Step name -> the formula the schedule document prints for it.
    budget_cells : str
        What the budget table's "cells" column measures.
    renormalizes : bool
        The datapath treats N as a unit vector whatever its rounding: its float64 reference
        is built on N / |N|.
    r_from : bool
        A :class:`~models.config.Config` names the family by its ``r_from`` (False: the
        family has a configuration class of its own).
    takes_frames : bool
        The inputs are A and the frame's rows T, B, N (the classic baseline), not A and N.
    bounded_formats : tuple of str
        The configuration's formats the budget driver checks can hold 1 + the bound (the
        bound assumes nothing saturates); empty where the family's bound checks itself.
    """

    name = summary = budget_cells = None
    renormalizes = False
    r_from = True
    takes_frames = False
    bounded_formats = ("dot_format", "num_format", "out_format")
    inputs = terms = ()
    term_help = schedule_steps = {}

    def check(self, config):
        """Refuse (ValueError, one line) a configuration this family cannot build."""
        raise NotImplementedError

    def check_rom(self, config):
        """Refuse (ValueError, one line) a ROM format that cannot hold the family's table
        (after the checks every configuration makes)."""
        raise NotImplementedError

    def rom_key_bits(self, config):
        """Bits of the key a segmented ROM index sees (its mantissa bits follow)."""
        raise NotImplementedError

    def graph(self, config):
        """The datapath's :class:`~models.graph.Graph` (cached by the caller)."""
        raise NotImplementedError

    def rom_address(self, key, config, *, out=None):
        """``(address, pole)`` of a ``rom_index`` node's key codes (the graph's evaluator
        asks; a family whose graph has no such node raises)."""
        raise NotImplementedError

    def rom_key_shift(self, config):
        """The low bits of a ``rom_index`` node's key that its address and pole do not read:
        :meth:`rom_address` is a function of ``key >> rom_key_shift(config)``, so that the
        compiled model (:mod:`models.compiled`) reads both from a table of the key's high
        bits (a family whose graph has no such node raises)."""
        raise NotImplementedError

    def rom_image(self, config):
        """The table as a :class:`RomImage`."""
        raise NotImplementedError

    def rom_header(self, config):
        """The one-line header of a MIF or COE contents file."""
        raise NotImplementedError

    def index_scheme(self, config):
        """One line: how the key picks the ROM address."""
        raise NotImplementedError

    def rom_metadata(self, config):
        """What the table is and how far its values are from the exact ones (a JSON-able
        dict, :func:`models.romfile.rom_metadata`)."""
        raise NotImplementedError

    def bound_terms(self, config, ny_max):
        """The analytic bound of the band |Ny| <= ny_max in the unit's frame, with its terms
        (the budget driver adds the asset frame and checks saturation)."""
        raise NotImplementedError

    def budget_table(self, config, bands, *, random, seed, per_point, search, adversary,
                     bound):
        """The bound of each band beside the measured worst error: ``(rows, pole)``
        (:func:`models.budget.budget_table`); ``adversary`` is :mod:`models.adversary`,
        which runs the bit-exact model, and ``bound`` the driver's
        :func:`models.budget.bound_terms` (passed in, so that no family imports either)."""
        raise NotImplementedError

    def cell_vectors(self, config, *, seed=0):
        """Two input vectors per ROM cell, at its two ends: ``(a, n, address)`` codes."""
        raise NotImplementedError
