"""The benchmark's Pareto pictures (matplotlib, no display needed).

One figure, one row per target: the worst error at |Ny| <= 0.999 against ns per vector, DSP
blocks and LUTs. Every configuration that fits is a point; the Pareto front (no other point
is better on both axes) is joined; ``paper`` and the floor of the s1.14 inputs are marked.
"""

from tangent_unit.models.files import atomic_output

__all__ = ["PLOT_BAND", "pareto_front", "plot_pareto", "plot_growth"]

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
                ax.annotate(entry["name"], (cost, error), fontsize=7,
                            xytext=(4, 3), textcoords="offset points")
            front = pareto_front(points)
            if len(front) > 1:
                ax.plot(*zip(*front), color="tab:gray", linewidth=1, zorder=0)
            if floor:
                ax.axhline(floor, color="black", linestyle="--", linewidth=1)
                ax.annotate("floor (s1.14, exact, N renormalized)", (0.01, floor),
                            xycoords=("axes fraction", "data"), fontsize=7,
                            xytext=(0, 3), textcoords="offset points")
            ax.set_yscale("log")
            ax.set_xlabel(f"{label}, {t}")
            ax.set_ylabel(f"worst error, |Ny| <= {PLOT_BAND}")
            ax.grid(True, which="both", linewidth=0.3)
    fig.suptitle("Error against cost (red square: paper; green diamond: classic baseline; "
                 "line: Pareto front)")
    fig.tight_layout()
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


def _save(fig, path, plt):
    try:
        with atomic_output(path, suffix=".png") as tmp:
            fig.savefig(tmp, dpi=110)
    finally:
        plt.close(fig)
