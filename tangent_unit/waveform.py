"""A waveform picture from a VCD file: the handshake, the pipeline's valid bits and each
multiplier's operands, cycle by cycle (read with pyvcd's tokenizer, drawn with matplotlib).

Amaranth's simulator writes the VCD (:func:`sim.harness.simulate` with ``vcd=``); the
signals are picked by their names in the unit's scope (``bench.top.unit``).
"""

import re

from vcd.reader import TokenKind, tokenize

__all__ = ["read_vcd", "unit_signals", "plot_waveform"]


def read_vcd(path, scope_prefix="bench.top.unit."):
    """``({name: [(time, value)]}, widths, clock period)`` of the signals whose full name
    starts with ``scope_prefix`` (the prefix removed); memories (``name[k]``) are left out.

    Raises
    ------
    OSError
        The file cannot be read.
    vcd.reader.VCDParseError
        It is not a VCD file.
    """
    ids, widths, changes = {}, {}, {}
    scope = []
    with open(path, "rb") as file:
        for token in tokenize(file):
            kind = token.kind
            if kind is TokenKind.SCOPE:
                scope.append(token.scope.ident)
            elif kind is TokenKind.UPSCOPE:
                scope.pop()
            elif kind is TokenKind.VAR:
                full = ".".join([*scope, token.var.reference])
                if full.startswith(scope_prefix) and "[" not in full:
                    name = full[len(scope_prefix):]
                    ids.setdefault(token.var.id_code, []).append(name)
                    widths[name] = token.var.size
                    changes[name] = []
            elif kind is TokenKind.CHANGE_TIME:
                now = token.time_change
            elif kind in (TokenKind.CHANGE_SCALAR, TokenKind.CHANGE_VECTOR):
                data = token.scalar_change if kind is TokenKind.CHANGE_SCALAR else \
                    token.vector_change
                for name in ids.get(data.id_code, ()):
                    value = data.value
                    if isinstance(value, str):
                        value = int(value) if value in "01" else 0
                    changes[name].append((now, int(value)))
    clock = changes.get("clk", [])
    rises = [t for t, v in clock if v == 1]
    period = rises[1] - rises[0] if len(rises) > 1 else 1
    return changes, widths, period


def unit_signals(widths):
    """The signals worth a row, in order: the handshake, the valid bits, the operands."""
    valid = sorted((n for n in widths if re.fullmatch(r"valid_\d+", n)),
                   key=lambda n: int(n.split("_")[1]))
    operands = sorted((n for n in widths if re.fullmatch(r"mul\d+_[ab]", n)),
                      key=lambda n: (int(n[3:].split("_")[0]), n[-1]))
    head = [n for n in ("i__valid", "i__ready", "o__valid", "o__ready") if n in widths]
    return head + valid + operands


def _value_at(history, time):
    value = 0
    for t, v in history:
        if t > time:
            break
        value = v
    return value


def plot_waveform(path_vcd, path_png, *, cycles=40, title="waveform"):
    """Draw the first ``cycles`` clock cycles of :func:`unit_signals` into ``path_png``: one
    row per signal, sampled just before each rising edge (what the registers take); a bus
    shows its value in hex where it changes."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from tangent_unit.models.files import atomic_output

    changes, widths, period = read_vcd(path_vcd)
    names = unit_signals(widths)
    rises = [t for t, v in changes["clk"] if v == 1][:cycles + 1]
    fig, ax = plt.subplots(figsize=(max(10, 0.32 * len(rises)), 0.36 * len(names) + 1.2))
    for row, name in enumerate(reversed(names)):
        samples = [_value_at(changes[name], t - 1) for t in rises]
        y = row
        if widths[name] == 1:
            xs, ys = [], []
            for k, v in enumerate(samples):
                xs += [k, k + 1]
                ys += [y + 0.7 * v, y + 0.7 * v]
            ax.plot(xs, ys, color="tab:blue", linewidth=1.2)
        else:
            start = 0
            for k in range(1, len(samples) + 1):
                if k == len(samples) or samples[k] != samples[start]:
                    ax.fill_between([start + 0.08, k - 0.08], y, y + 0.7, color="tab:green",
                                    alpha=0.25, linewidth=0)
                    if k - start >= 2 or len(f"{samples[start]:x}") <= 2:
                        ax.text((start + k) / 2, y + 0.35, f"{samples[start]:x}", fontsize=5,
                                ha="center", va="center")
                    start = k
        ax.text(-0.5, y + 0.35, name.replace("i__", "in_").replace("o__", "out_"),
                fontsize=7, ha="right", va="center")
    ax.set_xlim(-0.2, len(rises))
    ax.set_ylim(-0.3, len(names))
    ax.set_yticks([])
    ax.set_xlabel("clock cycle")
    ax.set_xticks(range(0, len(rises), 5))
    ax.grid(True, axis="x", linewidth=0.3)
    ax.set_title(title, fontsize=9)
    fig.tight_layout()
    with atomic_output(path_png, suffix=".png") as tmp:
        fig.savefig(tmp, dpi=120)
    plt.close(fig)
    return names
