"""The Verilator and Icarus table of ``docs/verification.md`` section 2, from the very streams
the default test run simulates (``tests/sim/test_external.py``): ``python -m
docs.generators.external --write`` rewrites it (about two minutes). The vectors and cycles are
exact functions of the streams' seeds, so the tests check them against the doc; the speeds
are this machine's."""

import sys
import tempfile
from pathlib import Path

from tangent_unit.models.config import PRESETS, preset
from tangent_unit.models.files import atomic_write
from tangent_unit.models.fixed_model import encode_frame
from tangent_unit.models.flags import in_asset_frame
from tangent_unit.models.reference import random_frames
from tangent_unit.sim import icarus, verilator
from tangent_unit.sim.external import run_external
from . import replace_table

DOC = Path(__file__).resolve().parents[1] / "verification.md"
HEADER = ("| preset | Verilator vectors | cycles | cycles/s | Icarus vectors | cycles | "
          "cycles/s |")


def run_stream(simulator, name, directory):
    """The default run's stream of ``name`` under ``simulator`` (its seeds and stalls)."""
    from tests.sim import _external as t
    config = preset(name)
    if simulator is verilator:
        a, n = t.stream(config, t.VERILATOR_VECTORS, sweep=True)
        seed = 25
    else:
        a, n = t.stream(config, t.ICARUS_VECTORS, sweep=False)
        seed = 26
    return run_external(simulator, a, n, config, directory, p_in=t.P_IN, p_out=t.P_OUT,
                        mean_stall=t.MEAN_STALL, seed=seed, frame=stream_frames(config, len(a)))


def stream_frames(config, count):
    """Random asset-frame inputs (fc, fs codes of a random angle, a random fw) for a unit in
    the asset's frame; None (no such ports) for the others."""
    if not in_asset_frame(config):
        return None
    return encode_frame(random_frames(count, seed=24), config)


def _rate(value):
    return f"{value / 1e6:.1f} M" if value >= 1e6 else f"{value:,.0f}"


def table(rows):
    """The table's lines from ``{name: (verilator run, icarus run)}``."""
    lines = [HEADER, "| --- | --- | --- | --- | --- | --- | --- |"]
    for name, (v, i) in rows.items():
        lines.append(f"| {name} | {len(v.result.codes):,} | {v.result.cycles:,} | "
                     f"{_rate(v.result.cycles_per_s)} | {len(i.result.codes):,} | "
                     f"{i.result.cycles:,} | {_rate(i.result.cycles_per_s)} |")
    return lines


def doc_row(name, text=None):
    """``(verilator vectors, cycles, icarus vectors, cycles)`` of ``name`` in the doc."""
    text = DOC.read_text(encoding="utf-8") if text is None else text
    for line in text.splitlines():
        cells = [c.strip() for c in line.strip("|").split("|")]
        if cells and cells[0] == name and len(cells) == 7:
            return tuple(int(cells[k].replace(",", "")) for k in (1, 2, 4, 5))
    return None


def main(argv):
    rows = {}
    for name in PRESETS:
        with tempfile.TemporaryDirectory() as d1, tempfile.TemporaryDirectory() as d2:
            rows[name] = (run_stream(verilator, name, d1), run_stream(icarus, name, d2))
        print(f"{name}: done", file=sys.stderr)
    body = "\n".join(table(rows))
    if "--write" in argv:
        atomic_write(str(DOC), replace_table(DOC.read_text(encoding="utf-8"), HEADER, body))
    else:
        print(body)


if __name__ == "__main__":
    main(sys.argv[1:])
