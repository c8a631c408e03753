"""The fit's choices and numbers on made-up inputs, where a tie or a bound decides: the
cheapest ROM where two candidates cost the same bits, the narrowest intermediates it tries,
the ROM cells the pixels read, the budget's exact bound. The judge that passes or fails a
candidate is replaced by a rule written here, so each expected choice is worked out by hand
from the candidates' bits (entries x (integer + fraction bits))."""

from types import SimpleNamespace

import numpy as np
import pytest

from tangent_unit.jobs import Sweep
from tangent_unit.models.config import preset
from tangent_unit.scenes import fit as fit_module
from tangent_unit.scenes.fit import _cells_used, _check_budget, _cheapest_rom, rom_bits

#: The fit's base: paper's datapath with the axis pole policy (what fit_scene hands on).
BASE = preset("paper").replace(pole_policy="axis")


class _Rule:
    """A judge that passes a ROM of ``index`` with at least ``entries`` words and ``frac``
    fraction bits, for each ``(index, entries, frac)`` of ``rules``."""

    def __init__(self, *rules):
        self.rules = rules
        self.tried = 0

    def meets(self, config):
        self.tried += 1
        return any(config.rom_index == index and config.rom_entries >= entries
                   and config.rom_format.frac_bits >= frac for index, entries, frac in self.rules)


def _rom(config):
    return config.rom_index, config.rom_entries, str(config.rom_format)


def test_the_integer_bits_the_candidates_below_get():
    """The premise of the hand-worked costs below: a uniform ROM of 64 minimax words holds R in
    4 integer bits, a segmented one in 7."""
    assert fit_module._rom_config(BASE, "uniform", 64, 8).rom_format.int_bits == 4
    assert fit_module._rom_config(BASE, "segmented", 64, 5).rom_format.int_bits == 7


def test_the_fewest_bits_win():
    """A segmented 64 x u7.4 (704 bits) beats a uniform 64 x u4.8 (768 bits) that was found
    first. The bug it exists for: a later candidate dropped by a bound on its cost that
    assumed the most fraction bits, not the fewest."""
    judge = _Rule(("uniform", 64, 8), ("segmented", 64, 4))
    chosen = _cheapest_rom(judge, BASE)
    assert _rom(chosen) == ("segmented", 64, "u7.4") and rom_bits(chosen) == 704


def test_equal_bits_keep_the_first_found():
    """A uniform 64 x u4.8 and a segmented 64 x u7.5 both store 768 bits: the first tried (the
    uniform index, tried before the segmented one of the same depth) stays. The bug it exists
    for: the tie going to the later candidate."""
    judge = _Rule(("uniform", 64, 8), ("segmented", 64, 5))
    chosen = _cheapest_rom(judge, BASE)
    assert _rom(chosen) == ("uniform", 64, "u4.8") and rom_bits(chosen) == 768
    # One fraction bit fewer for the segmented one breaks the tie its way (704 bits).
    assert _rom(_cheapest_rom(_Rule(("uniform", 64, 8), ("segmented", 64, 4)), BASE)) == (
        "segmented", 64, "u7.4")


def test_equal_bits_in_one_batch_keep_the_first_found():
    """Three workers search three (depth, index) pairs at once: the uniform and segmented
    ROMs of 64 words, tied at 768 bits, share a batch (the uniform 16 and 32 and the
    segmented 32 fill the first; there is no segmented 16), and the uniform one, the first
    in cost order, stays, as one pair at a time. Seen to fail with a batch's results taken
    last first."""
    judge = _Rule(("uniform", 64, 8), ("segmented", 64, 5))
    with Sweep(workers=3, shared=judge) as sweep:
        chosen = _cheapest_rom(judge, BASE, sweep)
    assert _rom(chosen) == ("uniform", 64, "u4.8")
    # It ran more candidates than one at a time (the later pairs of a batch that one at a
    # time would have skipped), counted from the workers' copies of the judge.
    assert judge.tried > _searched(_Rule(("uniform", 64, 8), ("segmented", 64, 5)), 1)


def _searched(judge, workers):
    """The candidates a search with ``workers`` ran."""
    with Sweep(workers=workers, shared=judge) as sweep:
        _cheapest_rom(judge, BASE, sweep)
    return judge.tried


def test_nothing_that_passes_is_none():
    """No candidate passes: no choice (fit_scene then widens the inputs or says so)."""
    assert _cheapest_rom(_Rule(), BASE) is None


def test_the_intermediates_narrow_to_s1_10_and_no_further():
    """With a judge that passes everything, Axyz and the numerators go from s1.14 to the
    narrowest the fit tries, s1.10 (the configuration would take s1.9). The bug it exists
    for: the last step of the bound taken one past it."""
    narrowed = fit_module._narrowest_intermediates(_Rule(("uniform", 1, 0)), BASE)
    assert (str(narrowed.dot_format), str(narrowed.num_format)) == ("s1.10", "s1.10")
    assert str(BASE.replace(dot_format="s1.9", num_format="s1.9").num_format) == "s1.9"


def test_the_rom_cells_a_fit_uses_are_the_distinct_cells_its_pixels_read():
    """paper's uniform index of 1024 cells on s1.14 inputs: a cell is 16 |Ny| codes (|Ny|
    code = round(|Ny| 2^14), cell = code // 16), and |Ny| = 1 (code 16384) is the pole.
    |Ny| 0 and 0.0005 (code 8) share cell 0, 0.001 (code 16) is cell 1, 0.5 and -0.5 are
    both cell 512: 3 cells, 1 pixel on the pole. The bug it exists for: every pixel counted
    as a cell, or the pole's pixels counted as cells."""
    ny = np.array([0.0, 0.0005, 0.001, 0.5, -0.5, 1.0])
    normal = np.stack([np.sqrt(1 - ny * ny), ny, np.zeros_like(ny)], axis=1)
    assert _cells_used(SimpleNamespace(normal=normal), preset("paper"), None) == (3, 1)
    # About x instead, the same normals read |Nx|: sqrt(1 - ny^2) = 1, 0.99999987..., ...
    codes = np.rint(np.sqrt(1 - ny * ny) * 2 ** 14).astype(int)
    cells = {int(c) // 16 for c in codes if c < 2 ** 14}
    poles = int(np.sum(codes >= 2 ** 14))
    assert _cells_used(SimpleNamespace(normal=normal), preset("paper").replace(axis="x"),
                       None) == (len(cells), poles)


@pytest.mark.parametrize("budget", [0, 0.0, -1e-300, float("nan"), True, "0.5", None])
def test_a_budget_of_zero_or_less_or_not_a_number_is_refused(budget):
    """The bound is strict: zero levels is refused, with the one-line message."""
    with pytest.raises(ValueError, match=r"^`budget` must be a positive number of levels or "
                                         r"'paper', not "):
        _check_budget(budget)


def test_the_smallest_positive_budget_is_taken():
    """The bug it exists for: the bound taken one step inside (the smallest positive
    budget refused); 0 is the first refused."""
    assert _check_budget(5e-324) == 5e-324
    assert _check_budget(1) == 1.0 and isinstance(_check_budget(1), float)
    assert _check_budget("paper") == "paper"
    with pytest.raises(ValueError, match=r"^`budget` must be a positive number of levels or "
                                         r"'paper', not 0$"):
        _check_budget(0)
