"""The ``classic`` family: the classic TBN baseline (normalize(M A), M the interpolated rows
T, B, N, through an rsqrt table), its configuration (:mod:`.config`), graph
(:mod:`.datapath`), model (:mod:`.model`), bound (:mod:`.bound`), measured budget
(:mod:`.budget`), stress cases (:mod:`.stress`) and the measured choice of its rsqrt
(:mod:`.choices`)."""

from tangent_unit.models.families._interface import DatapathFamily, RomImage
from .bound import CLASSIC_TERM_HELP, CLASSIC_TERMS, classic_bound
from .datapath import CLASSIC_INPUTS, classic_datapath, rsqrt_words

__all__ = ["FAMILY", "ClassicFamily"]


class ClassicFamily(DatapathFamily):
    """The classic baseline (:class:`~models.families.DatapathFamily`). It has no ROM on a
    key of N and no |Ny| band: its bound holds over a contract of frames
    (:mod:`.bound`), the same in every band."""

    name = "classic"
    summary = "the classic TBN transform: normalize(M A) through an rsqrt table"
    inputs = CLASSIC_INPUTS
    terms = CLASSIC_TERMS
    term_help = CLASSIC_TERM_HELP
    schedule_steps = {}
    budget_cells = "the stress cases that keep the contract"
    r_from = False
    takes_frames = True
    bounded_formats = ()        # classic_bound refuses a saturating configuration itself

    def check(self, config):
        """A ClassicConfig checks itself (every field, then its graph)."""

    def check_rom(self, config):
        """The rsqrt table's format is checked with the configuration."""

    def rom_key_bits(self, config):
        raise NotImplementedError(
            f"configuration {config.name!r} is the classic baseline: its table is on L2 = |M A|^2,"
            f" not on a key of N")

    def graph(self, config):
        return classic_datapath(config)

    def rom_address(self, key, config, *, out=None):
        raise NotImplementedError(
            f"configuration {config.name!r} is the classic baseline: its table's address is the "
            f"window of L2 (a 'window' rom_index node), not a key's")

    def rom_key_shift(self, config):
        raise NotImplementedError(
            f"configuration {config.name!r} is the classic baseline: its table's address is the "
            f"window of L2 (a 'window' rom_index node), not a key's")

    def rom_image(self, config):
        return RomImage(*rsqrt_words(config), tables=True)

    def rom_header(self, config):
        return (f"R = 1/sqrt(L2) for configuration {config.name!r}: "
                f"{config.rsqrt_entries} entries, {self.index_scheme(config)}, "
                f"{rsqrt_words(config)[2]}")

    def index_scheme(self, config):
        return (f"uniform on L2 = |M A|^2: cell k serves L2 in [k, k + 1) 2^-{config.cell_bits}; "
                f"the cells below {config.low_address} (L2 < {config.rsqrt_min:g}) are not read")

    def rom_metadata(self, config):
        raise NotImplementedError(
            f"configuration {config.name!r} is the classic baseline: its table's error is in "
            f"`tangent-unit baseline` (docs/baseline.md)")

    def bound_terms(self, config, ny_max):
        return classic_bound(config)

    def budget_table(self, config, bands, *, random, seed, per_point, search, adversary,
                     bound):
        raise NotImplementedError(
            f"configuration {config.name!r} is the classic baseline: its budget table is `tangent-"
            f"unit baseline`")

    def cell_vectors(self, config, *, seed=0):
        raise NotImplementedError(
            f"configuration {config.name!r} is the classic baseline: its inputs are frames; its "
            f"cell cases are models.families.classic.stress.contract_cases")


FAMILY = ClassicFamily()
