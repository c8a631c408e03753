"""The benchmark's Pareto pictures (matplotlib, no display needed).

One figure, one row per target: the worst error at |Ny| <= 0.999 against ns per vector, DSP
blocks and LUTs. Every configuration that fits is a point; the Pareto front (no other point
is better on both axes) is joined; ``paper`` and the floor of the s1.14 inputs are marked.
"""

from tangent_unit.models.files import atomic_output

__all__ = ["PLOT_BAND", "pareto_front", "plot_pareto", "plot_growth", "place_labels"]

#: The band whose worst error the pictures show.
PLOT_BAND = "0.999"

_AXES = (("ns_per_vector", "ns per vector (II / Fmax)"), ("dsp", "DSP blocks"),
         ("lut", "LUT4s"))


def pareto_front(points):
    """The points (cost, error) that no other point beats on both, sorted by cost."""
    front = []
    for cost, error in sorted(points):
        if not front or error < front[-1][1]:
            front.append((cost, error))
    return front


def plot_pareto(result, path):
    """Draw the pictures into ``path`` (PNG), through a temporary file and a rename."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    targets = result["targets"]
    fig, axes = plt.subplots(len(targets), len(_AXES), figsize=(15, 4.2 * len(targets)),
                             squeeze=False)
    floor = result["floor"].get("s1.14", {}).get("floor", {}).get(PLOT_BAND, {}).get("worst")
    labels = []
    for row, t in enumerate(targets):
        for col, (key, label) in enumerate(_AXES):
            ax = axes[row][col]
            points = []
            for entry in result["configs"]:
                if not entry["fits"][t] or entry[key][t] is None:
                    continue
                cost, error = entry[key][t], entry["error"][PLOT_BAND]["worst"]
                points.append((cost, error))
                marker = "s" if entry["preset"] == "paper" else (
                    "D" if entry.get("kind") == "baseline" else "o")
                ax.scatter([cost], [error], marker=marker, s=36,
                           color="tab:red" if entry["preset"] == "paper" else (
                               "tab:green" if entry.get("kind") == "baseline" else "tab:blue"))
                labels.append((ax, cost, error, entry["name"]))
            front = pareto_front(points)
            if len(front) > 1:
                ax.plot(*zip(*front), color="tab:gray", linewidth=1, zorder=0)
            if floor:
                ax.axhline(floor, color="black", linestyle="--", linewidth=1)
                ax.annotate("floor (s1.14, exact, N renormalized)", (0.01, floor),
                            xycoords=("axes fraction", "data"), fontsize=7,
                            xytext=(0, 3), textcoords="offset points")
            ax.set_yscale("log")
            if points:      # room above the highest points for their labels
                low, high = ax.get_ylim()
                ax.set_ylim(low, high * 2.5)
            ax.set_xlabel(f"{label}, {t}")
            ax.set_ylabel(f"worst error, |Ny| <= {PLOT_BAND}")
            ax.grid(True, which="both", linewidth=0.3)
    fig.suptitle("Error against cost (red square: paper; green diamond: classic baseline; "
                 "line: Pareto front)")
    fig.tight_layout()
    place_labels(fig, labels)
    _save(fig, path, plt)


def plot_growth(result, path):
    """Draw the growth pictures into ``path`` (PNG): the worst error at |Ny| <= 0.99 against
    the input width for each family and ROM size, beside the floor of each width; DSPs and
    LUT4s, and ns per vector, against the width, where measured."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    grown = result["growth"]
    fig, axes = plt.subplots(1, 3, figsize=(16, 4.6))
    styles = {256: ":", 1024: "-", 4096: "--"}
    colors = {"paper": "tab:red", "cheap": "tab:blue", "accurate": "tab:purple"}
    for family in colors:
        for words, style in styles.items():
            rows = [r for r in grown["rows"] if r["family"] == family and r["words"] == words]
            if rows:
                axes[0].plot([r["width"] for r in rows],
                             [r["error"]["0.99"]["worst"] for r in rows], style, marker="o",
                             markersize=3, color=colors[family], label=f"{family}, {words} words")
    widths = sorted(int(w) for w in grown["floor"])
    axes[0].plot(widths, [grown["floor"][str(w)]["0.99"]["worst"] for w in widths], "k-",
                 linewidth=2, label="floor (exact, N renormalized)")
    axes[0].set_yscale("log")
    axes[0].set_xlabel("input width, bits")
    axes[0].set_ylabel("worst error, |Ny| <= 0.99")
    axes[0].legend(fontsize=7)
    t = grown["target"]
    for family in ("paper", "cheap"):
        rows = [r for r in grown["rows"] if r["family"] == family and r["words"] == 1024
                and r.get("hardware") and r["hardware"]["fits"]]
        xs = [r["width"] for r in rows]
        axes[1].plot(xs, [r["hardware"]["lut"] for r in rows], "-", marker="o",
                     color=colors[family], label=f"{family} LUT4")
        axes[1].plot(xs, [100 * r["hardware"]["dsp"] for r in rows], "--", marker="s",
                     color=colors[family], label=f"{family} DSP x 100")
        axes[2].plot(xs, [r["hardware"]["ns_per_vector"] for r in rows], "-", marker="o",
                     color=colors[family], label=family)
    axes[1].set_xlabel(f"input width, bits ({t}, 1024 words, timing-closed)")
    axes[1].set_ylabel("LUT4s; DSP blocks x 100")
    axes[1].legend(fontsize=7)
    axes[2].set_xlabel(f"input width, bits ({t})")
    axes[2].set_ylabel("ns per vector")
    axes[2].legend(fontsize=7)
    for ax in axes:
        ax.grid(True, which="both", linewidth=0.3)
    fig.suptitle("Growth with the work: error, cost and run time against the input width")
    fig.tight_layout()
    _save(fig, path, plt)


#: Where a label may stand beside its point, in points (x, y) and its alignment, the first
#: that overlaps nothing is taken; then the same twice as far, with a leader line.
_OFFSETS = ((5, 3, "left", "bottom"), (5, -3, "left", "top"), (-5, 3, "right", "bottom"),
            (-5, -3, "right", "top"), (0, 7, "center", "bottom"), (0, -7, "center", "top"))
#: How far out the offsets are tried, in turn (beyond the first, with a leader line).
_SCALES = (1, 2.5, 4.5, 7)
#: Then labels stacked above and below the point, a line of text apart, with a leader line.
_STACKED = tuple((dx, sy * (3 + 10 * k), ha, "bottom" if sy > 0 else "top")
                 for k in range(1, 8) for sy in (1, -1)
                 for dx, ha in ((6, "left"), (-6, "right")))
#: Points closer than this on the screen (pixels) share one label.
_SAME_POINT_PX = 8


def _groups(ax, points):
    """``points`` (x, y, name) of one axes merged where they stand on the same spot: (x, y,
    names), in the order of their first point."""
    groups = []
    for x, y, name in points:
        here = ax.transData.transform((x, y))
        for group in groups:
            if abs(group[3][0] - here[0]) <= _SAME_POINT_PX and \
                    abs(group[3][1] - here[1]) <= _SAME_POINT_PX:
                group[2].append(name)
                break
        else:
            groups.append((x, y, [name], here))
    return [(x, y, names) for x, y, names, _ in groups]


def _label_text(names, width=28):
    """The names of one spot, wrapped into lines of about ``width`` characters."""
    lines, line = [], ""
    for name in names:
        piece = name if not line else f"{line}, {name}"
        if line and len(piece) > width:
            lines.append(line + ",")
            line = name
        else:
            line = piece
    return "\n".join(lines + [line])


def _overlap(a, b):
    return max(0.0, min(a.x1, b.x1) - max(a.x0, b.x0)) * max(0.0, min(a.y1, b.y1) - max(a.y0, b.y0))


def place_labels(fig, labels, *, fontsize=7):
    """Name each point of ``labels`` ((axes, x, y, name)) where its label overlaps no other
    label, no point and nothing outside its axes: points on one spot share a label, and each
    label takes the first free place of :data:`_OFFSETS` (then twice as far, with a leader
    line), or where it overlaps least. Call after the layout is final."""
    from matplotlib.text import Text
    from matplotlib.transforms import Bbox
    fig.canvas.draw()
    renderer = fig.canvas.get_renderer()
    by_axes = {}
    for ax, x, y, name in labels:
        by_axes.setdefault(ax, []).append((x, y, name))
    for ax, points in by_axes.items():
        frame = ax.get_window_extent(renderer)
        # The points and the axes' own texts (the floor's) are in the way too.
        taken = [Bbox.from_bounds(*(ax.transData.transform((x, y)) - 4), 8, 8)
                 for x, y, _ in points]
        taken += [text.get_window_extent(renderer).padded(1) for text in ax.texts]
        for x, y, names in sorted(_groups(ax, points), key=lambda g: -g[1]):
            best = None
            places = [(dx * s, dy * s, ha, va, s > 1) for s in _SCALES
                      for dx, dy, ha, va in _OFFSETS] + [(*p, True) for p in _STACKED]
            for dx, dy, ha, va, leader in places:
                arrow = {"arrowprops": {"arrowstyle": "-", "color": "gray", "lw": 0.5}} \
                    if leader else {}
                note = ax.annotate(_label_text(names), (x, y), fontsize=fontsize,
                                   xytext=(dx, dy), ha=ha, va=va, textcoords="offset points",
                                   **arrow)
                # The text's own box (an Annotation's includes its leader line, which
                # starts on the point's marker).
                note.update_positions(renderer)
                box = Text.get_window_extent(note, renderer).padded(1)
                clash = sum(_overlap(box, other) for other in taken)
                outside = box.width * box.height - _overlap(box, frame)
                cost = clash + 4 * outside
                if best is None or cost < best[0]:
                    if best is not None:
                        best[1].remove()
                    best = (cost, note, box)
                else:
                    note.remove()
                if cost == 0:
                    break
            taken.append(best[2])


def _save(fig, path, plt):
    try:
        with atomic_output(path, suffix=".png") as tmp:
            fig.savefig(tmp, dpi=110)
    finally:
        plt.close(fig)
