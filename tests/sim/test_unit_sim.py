"""The RTL, cycle by cycle under random stalls, against the bit-exact model (every bit of x, y,
z and the flags) and against the float reference within the error budget."""

import numpy as np
import pytest

from tangent_unit.models.config import preset
from tangent_unit.models.flags import Flag
from tangent_unit.models.families.formula9.rom import rom_address, rom_key, rom_ny_cells
from tangent_unit.models.stress import UNIT_INPUT_TOLERANCE, stress_cases
from tangent_unit.sim import random_vectors, rom_cell_vectors, simulate

pytestmark = pytest.mark.sim

#: Random unit vectors per configuration: 10,000 for the paper's schedule and the pipelined
#: one (required), fewer for the other two (the same arithmetic as one of them).
RANDOM_VECTORS = {"paper": 10_000, "paper-pipelined": 10_000, "paper-ii2": 5_000,
                  "accurate": 5_000, "nxz": 5_000, "floor": 3_000}
#: Chance that input valid or output ready is withheld in a cycle, in the ordinary runs ...
STALL = 0.25
#: ... and in the back-pressure runs.
HEAVY_STALL = 0.75
#: Mean length of a stall burst in the back-pressure runs (cycles).
MEAN_STALL = 30
#: Vectors of a back-pressure run and of a reset run.
PRESSURE_VECTORS = 1_500
RESET_VECTORS = 600
#: Random vectors per randomly drawn stress case (the structured cases keep their sizes).
STRESS_COUNT = 64
CONFIGS = list(RANDOM_VECTORS)


def _norms_are_unit(v):
    return bool(np.all(np.abs(np.linalg.norm(v, axis=1) - 1.0) <= UNIT_INPUT_TOLERANCE))


def _assert_ok(result, count):
    assert result.ok, result.summary()
    assert len(result.codes) == count and len(result.accepted) == count


@pytest.mark.parametrize("name", CONFIGS)
def test_random_unit_vectors_bit_exact_under_stalls(name):
    config = preset(name)
    count = RANDOM_VECTORS[name]
    a, n, floats = random_vectors(count, config, seed=1)
    result = simulate(a, n, config, floats=floats, p_in=STALL, p_out=STALL, seed=2)
    _assert_ok(result, count)
    np.testing.assert_array_equal(result.indices, np.arange(count))
    # The budget was really checked (random vectors almost never reach the pole).
    assert 0 < result.max_error <= result.error_bound


@pytest.mark.parametrize("name", CONFIGS)
def test_every_rom_cell_at_both_ends(name):
    config = preset(name)
    a, n, address = rom_cell_vectors(config, seed=3)
    if config.r_from == "rsqrt":
        # The table is on the normalized m: every cell from m = 1 up.
        from tangent_unit.models.families.rsqrt.datapath import rsqrt_address, rsqrt_layout
        used = np.arange(config.rom_entries) >= rsqrt_layout(config)[2]
        got, _, pole = rsqrt_address(n, config)
        pole = pole.any() or None
    else:
        _lo, _hi, used = rom_ny_cells(config)
        got, pole = rom_address(rom_key(n, config), config)
    # Every cell unit normals reach, at its smallest and its largest key, reaches its own
    # entry.
    assert np.array_equal(np.unique(address), np.flatnonzero(used))
    assert pole is None and np.array_equal(got, address)
    if name == "paper":
        assert used.all() and len(address) == 2 * 1024
    result = simulate(a, n, config, p_in=STALL, p_out=STALL, seed=4)
    _assert_ok(result, len(a))


@pytest.mark.parametrize("name", CONFIGS)
def test_stress_cases(name):
    config = preset(name)
    cases = stress_cases(config, count=STRESS_COUNT)
    a = np.concatenate([case.a for case in cases])
    n = np.concatenate([case.n for case in cases])
    # One run with all cases back to back, bit for bit; the float check needs unit inputs.
    result = simulate(a, n, config, p_in=STALL, p_out=STALL, seed=5, check_budget=False)
    _assert_ok(result, len(a))
    assert np.any(result.flags & int(Flag.POLE)), "the pole cases must reach the pole"
    unit = [case for case in cases
            if _norms_are_unit(case.a_float) and _norms_are_unit(case.n_float)]
    assert {case.name for case in unit} >= {"pole-band", "pole-exact", "axes", "signs"}
    start = 0
    for case in cases:
        stop = start + len(case)
        if case in unit:
            floats = np.concatenate([case.a_float, case.n_float], axis=1)
            part = simulate(case.a, case.n, config, floats=floats, seed=6)
            assert part.ok, f"{case.name}: {part.summary()}"
            np.testing.assert_array_equal(part.codes, result.codes[start:stop])
        start = stop


@pytest.mark.parametrize("name", CONFIGS)
def test_back_pressure_loses_duplicates_and_reorders_nothing(name):
    config = preset(name)
    a, n, floats = random_vectors(PRESSURE_VECTORS, config, seed=7)
    # Bursty stalls: the consumer and the producer pause for tens of cycles at a time.
    result = simulate(a, n, config, floats=floats, p_in=STALL, p_out=HEAVY_STALL,
                      mean_stall=MEAN_STALL, seed=8)
    # Each vector's output is its tag: they are all different, so a lost, duplicated or
    # reordered output cannot match the model's stream.
    tags = np.concatenate([result.codes, result.flags[:, None]], axis=1)
    assert len(np.unique(tags, axis=0)) == PRESSURE_VECTORS
    _assert_ok(result, PRESSURE_VECTORS)
    np.testing.assert_array_equal(result.accepted, np.arange(PRESSURE_VECTORS))


@pytest.mark.parametrize("name", CONFIGS)
def test_reset_in_the_middle_of_a_stream(name):
    config = preset(name)
    a, n, floats = random_vectors(RESET_VECTORS, config, seed=9)
    # The output is stalled often, so the pipeline is full when the reset comes.
    result = simulate(a, n, config, floats=floats, p_in=STALL, p_out=HEAVY_STALL, seed=10,
                      reset_at=4 * RESET_VECTORS // 3, reset_cycles=2)
    assert result.ok, result.summary()
    assert len(result.flushed) > 0, "the reset must catch vectors in flight"
    assert len(result.accepted) == RESET_VECTORS
    assert len(result.codes) == RESET_VECTORS - len(result.flushed)
    # What came out is every vector except the flushed ones, in order.
    kept = np.setdiff1d(np.arange(RESET_VECTORS), result.flushed)
    np.testing.assert_array_equal(result.indices, kept)
    assert result.flushed.min() > 0 and result.flushed.max() < RESET_VECTORS - 1


# -- run-time skip -------------------------------------------------------------------------

#: The paper's unit with run-time skip (``Config.skip``): a skipped vector frees MUL5's
#: last two slots, so the next one may follow two cycles after it instead of four.
SKIP = preset("paper").replace(name="paper-skip", skip="facing")
SKIP_VECTORS = 3_000


def _skip_stream(count, seed):
    a, n, floats = random_vectors(count, SKIP, seed=seed)
    cull = np.random.default_rng(seed).integers(0, 2, count)
    return a, n, floats, cull


def test_skip_bit_exact_under_stalls_and_reset():
    a, n, floats, cull = _skip_stream(SKIP_VECTORS, 11)
    result = simulate(a, n, SKIP, floats=floats, cull=cull, p_in=STALL, p_out=STALL, seed=12)
    _assert_ok(result, SKIP_VECTORS)
    assert np.any(result.flags & int(Flag.SKIP)) and 0 < result.max_error <= result.error_bound
    pressure = simulate(a, n, SKIP, floats=floats, cull=cull, p_in=STALL, p_out=HEAVY_STALL,
                        mean_stall=MEAN_STALL, seed=13, reset_at=2 * SKIP_VECTORS,
                        reset_cycles=2)
    assert pressure.ok, pressure.summary()
    assert len(pressure.flushed) > 0


def test_skip_lets_the_next_vector_in_sooner():
    a, n, floats, cull = _skip_stream(SKIP_VECTORS, 14)
    spacing = {}
    for name, bits in (("skip", cull), ("none", 0 * cull), ("all", 1 + 0 * cull)):
        result = simulate(a, n, SKIP, floats=floats, cull=bits, seed=15)
        _assert_ok(result, SKIP_VECTORS)
        skipped = (result.flags & int(Flag.SKIP)) != 0
        gaps = np.diff(result.accepted_at)
        # A vector follows a skipped one after 2 cycles, any other after 4 (the II).
        np.testing.assert_array_equal(gaps, np.where(skipped[:-1], 2, 4))
        spacing[name] = gaps.mean()
    assert spacing["none"] == 4.0 and spacing["skip"] < 3.6 and spacing["all"] < 3.1


def _planted(monkeypatch, fault):
    """The unit of :data:`SKIP` built with one fault in its run-time skip."""
    import tangent_unit.rtl.tangent_unit as tu

    if fault == "soft-as-hard":         # never lets a vector in sooner: a throughput loss
        monkeypatch.setattr(tu._Builder, "_blocked", lambda self: tu.Cat(
            self.valid[d] for d in sorted(self.plan.schedule.forbidden)).any())
    elif fault == "soft-ignored":       # lets one in after a vector that did not skip
        monkeypatch.setattr(tu._Builder, "_blocked", lambda self: tu.Cat(
            self.valid[d] for d in sorted(self.plan.skip.hard)).any())
    elif fault == "mux-ignores-skip":   # a skipped vector's slots keep MUL5's operands
        real = tu._Builder._op_mul

        def op_mul(self, node):
            skip, self.plan = self.plan.skip, _without_skip(self.plan)
            try:
                real(self, node)
            finally:
                self.plan = _with_skip(self.plan, skip)
        monkeypatch.setattr(tu._Builder, "_op_mul", op_mul)
    return tu.TangentUnit(SKIP)


def _without_skip(plan):
    from dataclasses import replace
    return replace(plan, skip=None)


def _with_skip(plan, skip):
    from dataclasses import replace
    return replace(plan, skip=skip)


@pytest.mark.parametrize("fault, kind", [("soft-as-hard", "timing"),
                                         ("soft-ignored", "timing"),
                                         ("mux-ignores-skip", "bits")])
def test_skip_faults_are_caught(monkeypatch, fault, kind):
    a, n, floats, cull = _skip_stream(400, 16)
    result = simulate(a, n, SKIP, unit=_planted(monkeypatch, fault), floats=floats, cull=cull,
                      seed=17)
    assert not result.ok
    assert kind in {m.kind for m in result.mismatches}, result.summary()
