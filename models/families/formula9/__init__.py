"""Formula (9) of the paper, shared by the ``ny`` and ``nxz`` families: its graph
(:mod:`.datapath`), its R table (:mod:`.rom`, indexed by a family's :class:`~.key.RomKey`),
its error budget (:mod:`.budget`), ROM metadata (:mod:`.romfile`) and cell vectors
(:mod:`.vectors`), and the family class (:class:`~.family.Formula9Family`)."""

__all__ = []
