"""A small stream testbench for the unit's own smoke tests (the full harness is ``sim/``)."""

import numpy as np
from amaranth.sim import Simulator

from models.reference import normalize, unit_normal
from rtl.tangent_unit import TangentUnit

__all__ = ["run_unit", "mixed_inputs"]


def mixed_inputs(config, count, rng):
    """``count`` (a, n) code pairs: unit vectors, poles, near-pole normals, extreme codes."""
    fmt = config.in_format
    one = 1 << fmt.frac_bits

    a = fmt.encode(normalize(rng.normal(size=(count, 3))))[0]
    n = normalize(rng.normal(size=(count, 3)))
    quarter = count // 4
    # Near the pole: |ny| in [0.99, 1], both signs.
    ny = rng.uniform(0.99, 1.0, quarter) * rng.choice([-1, 1], quarter)
    n[:quarter] = unit_normal(ny, rng.uniform(0, 2 * np.pi, quarter))
    n = fmt.encode(n)[0]
    n[:8, 1] = [one, -one, fmt.max_code, fmt.min_code, one - 1, -(one - 1), 0, one // 2]
    n[:8, [0, 2]] = 0
    # Arbitrary codes (not unit vectors) saturate the intermediates.
    wild = slice(quarter, quarter + count // 8)
    shape = a[wild].shape
    a[wild] = rng.integers(fmt.min_code, fmt.max_code + 1, shape)
    n[wild] = rng.integers(fmt.min_code, fmt.max_code + 1, shape)
    return a, n


def run_unit(config, a, n, *, rng, stall_in=0.0, stall_out=0.0):
    """Stream (a, n) through the unit with random stalls.

    Returns
    -------
    codes : (k, 3) int64 and flags : (k,) int64, the outputs in order
    accepted, delivered : cycles of the input and output transfers
    holds : True when every stalled output kept its payload and valid
    """
    unit = TangentUnit(config)
    sim = Simulator(unit)
    sim.add_clock(1e-6)
    count = len(a)
    out = {"codes": [], "flags": [], "accepted": [], "delivered": [], "holds": True}
    names = ("ax", "ay", "az", "nx", "ny", "nz")

    async def bench(ctx):
        k = cycle = 0
        offered = False
        stalled = None
        while len(out["codes"]) < count:
            if not offered and k < count and rng.random() >= stall_in:
                offered = True
                values = [*a[k], *n[k]]
                ctx.set(unit.i.payload, {name: int(v) for name, v in zip(names, values)})
            ctx.set(unit.i.valid, offered)
            ready = bool(rng.random() >= stall_out)
            ctx.set(unit.o.ready, ready)
            _, _, i_ready, o_valid, payload = await ctx.tick().sample(
                unit.i.ready, unit.o.valid, unit.o.payload)
            got = (int(payload.x), int(payload.y), int(payload.z), int(payload.flags))
            if stalled is not None and (not o_valid or got != stalled):
                out["holds"] = False
            stalled = got if o_valid and not ready else None
            if offered and i_ready:
                out["accepted"].append(cycle)
                offered = False
                k += 1
            if o_valid and ready:
                out["delivered"].append(cycle)
                out["codes"].append(got[:3])
                out["flags"].append(got[3])
            cycle += 1
            if cycle > 64 * (count + 8) * max(unit.ii, 1):
                raise RuntimeError(f"the unit stopped after {len(out['codes'])} outputs")

    sim.add_testbench(bench)
    sim.run()
    return (np.array(out["codes"], dtype=np.int64).reshape(-1, 3),
            np.array(out["flags"], dtype=np.int64), out["accepted"], out["delivered"],
            out["holds"])
