"""The design choices of the classic baseline, measured side by side: the rsqrt unit (table
alone, a bigger table, linear interpolation with fewer cells or fraction bits), the width of
x, y, z and where rounding to nearest pays. ``docs/baseline.md`` prints :func:`choice_table`.
"""

import numpy as np

from .bound import classic_bound
from .config import CLASSIC_PRESETS, ClassicConfig
from .datapath import rsqrt_words
from .model import classic_errors_of, frame_inputs

__all__ = ["CHOICES", "choice_rows", "choice_table"]

#: (what changes, configuration): the preset first, then one change each.
CHOICES = (
    ("the preset `classic`", CLASSIC_PRESETS["classic"]),
    ("linear, 256 cells", ClassicConfig(name="linear-256", rsqrt_entries=256)),
    ("linear, 6 fraction bits", ClassicConfig(name="linear-w6", rsqrt_fraction_bits=6)),
    ("table alone, 1024 cells (`classic-table`)", CLASSIC_PRESETS["classic-table"]),
    ("table alone, 8192 cells", ClassicConfig(name="table-8192", rsqrt_method="table",
                                              rsqrt_entries=8192)),
    ("x, y, z s1.14 (16 bits)", ClassicConfig(name="dot-s1.14", dot_format="s1.14")),
    ("x, y, z s1.16 (18 bits)", ClassicConfig(name="dot-s1.16", dot_format="s1.16")),
    ("x, y, z truncated", ClassicConfig(name="dot-truncate", dot_rounding="truncate")),
    ("output truncated", ClassicConfig(name="out-truncate", out_rounding="truncate")),
)


def choice_rows(*, random=200_000, seed=0):
    """Each choice's multipliers, table shape, bound and measured error on ``random``
    interpolated frames (the same frames for all)."""
    frames = frame_inputs(random, seed=seed)
    rows = []
    for what, config in CHOICES:
        error, _ = classic_errors_of(*frames, config)
        _, width, _ = rsqrt_words(config)
        rows.append({"what": what, "config": config.name, "multipliers": config.multipliers,
                     "table": f"{config.rsqrt_entries} x {width}",
                     "bound": classic_bound(config).bound, "worst": float(error.max()),
                     "mean": float(error.mean()),
                     "p99": float(np.percentile(error, 99))})
    return rows


def choice_table(*, random=200_000, seed=0):
    """:func:`choice_rows` as a Markdown table."""
    lines = ["| choice | multipliers | table (words x bits) | bound | worst | 99th percentile "
             "| mean |", "|---|---|---|---|---|---|---|"]
    for r in choice_rows(random=random, seed=seed):
        lines.append(f"| {r['what']} | {r['multipliers']} | {r['table']} | {r['bound']:.3g} | "
                     f"{r['worst']:.3g} | {r['p99']:.3g} | {r['mean']:.3g} |")
    return "\n".join(lines) + "\n"
