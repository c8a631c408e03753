"""The benchmark's tables, as text (Markdown), from :func:`bench.run.run_bench`'s result."""

from tangent_unit.scenes.cost import cost_table

__all__ = ["format_report", "error_table", "hardware_table", "software_table", "render_doc",
           "growth_tables", "GOALS", "GOAL_BAND", "claim_rows", "claim_table", "DSP_BAR",
           "headline_table", "claim_summary", "real_asset_section"]


def _e(value):
    return "-" if value is None else f"{value:.2e}"


def _n(value, digits=1):
    return "-" if value is None else f"{value:.{digits}f}"


def _line(cells):
    return "| " + " | ".join(cells) + " |"


def _header(cells):
    return [_line(cells), "|" + "---|" * len(cells)]


def error_table(result):
    """Worst error (and 99.9th percentile) per band for each preset, the floors and float32."""
    bands = result["bands"]
    lines = _header(["", *(f"\\|Ny\\| <= {b}: worst (p99.9)" for b in bands)])

    def cell(stats):
        text = f"{_e(stats['worst'])} ({_e(stats['p999'])})"
        if stats.get("nonfinite"):
            text += f", {stats['nonfinite']} not finite"
        return text

    def row(name, per_band):
        return _line([name, *(cell(per_band[b]) for b in bands)])
    seen = set()
    for entry in result["configs"]:
        if entry["preset"] in seen:
            continue
        seen.add(entry["preset"])
        lines.append(row(f"`{entry['preset']}`", entry["error"]))
    for fmt, kinds in result["floor"].items():
        lines.append(row(f"floor, {fmt} inputs (exact, N renormalized)", kinds["floor"]))
        lines.append(row(f"formula (9) exact on {fmt} inputs", kinds["formula9"]))
    lines.append(row("float32 NumPy formula (9)", result["software"]["float32_error"]))
    return lines


def hardware_table(result):
    """Per configuration and target: DSPs, LUTs, FFs, Fmax, II, latency, ns/vector, units and
    Mvectors/s per chip."""
    lines = _header(["configuration", "target", "ROM bits", "DSP", "LUT4", "FF", "Fmax MHz",
                     "ratio", "II", "latency", "ns/vector", "units/chip", "Mvec/s/chip"])
    for entry in result["configs"]:
        for t in result["targets"]:
            if not entry["fits"][t]:
                lines.append(_line([f"`{entry['name']}`", t, str(entry["rom_bits"]),
                                    str(entry["dsp"][t]), str(entry["lut"][t]),
                                    str(entry["ff"][t]),
                                    f"does not fit: {entry['overflow'][t]}", "-",
                                    str(entry["ii"][t]), str(entry["latency"][t]), "-", "0",
                                    "0"]))
                continue
            lines.append(_line([
                f"`{entry['name']}`", t, str(entry["rom_bits"]), str(entry["dsp"][t]),
                str(entry["lut"][t]), str(entry["ff"][t]), _n(entry["fmax_mhz"][t]),
                _n(entry["ratio"][t], 2), str(entry["ii"][t]), str(entry["latency"][t]),
                _n(entry["ns_per_vector"][t], 2), str(entry["units_per_chip"][t]),
                _n(entry["mvec_per_s_chip"][t])]))
    return lines


def software_table(result):
    """Speeds of the float references, the bit-exact models and the simulators."""
    sw = result["software"]
    lines = _header(["what", "speed"])
    lines.append(_line(["float64 reference (`closed_form`)",
                        f"{sw['float64_reference'] / 1e6:.1f} M vectors/s"]))
    lines.append(_line(["float32 NumPy formula (9)",
                        f"{sw['float32_numpy'] / 1e6:.1f} M vectors/s"]))
    seen = set()
    for entry in result["configs"]:
        if entry["preset"] not in seen:
            seen.add(entry["preset"])
            lines.append(_line([f"bit-exact model, `{entry['preset']}`",
                                f"{entry['model_vectors_per_s'] / 1e6:.1f} M vectors/s"]))
    for entry in result["configs"]:
        for sim in ("amaranth", "verilator"):
            run = entry.get(sim)
            if not run:
                continue
            note = "" if run["ok"] else ", MISMATCHES"
            build = f", build {run['build_s']:.0f} s" if "build_s" in run else ""
            lines.append(_line([f"{sim.capitalize()} simulation, `{entry['name']}`",
                                f"{run['cycles_per_s'] / 1e3:.1f} k cycles/s ({run['vectors']:,} "
                                f"vectors{build}{note})"]))
    return lines


def format_report(result):
    """The whole report: the three tables with their headings."""
    m = result["machine"]
    lines = [f"Benchmark ({'quick' if result['quick'] else 'full'}): "
             f"{result['vectors']['random']:,} random unit vector pairs (seed "
             f"{result['seed']}) plus each preset's unit stress cases; {m['cpu']}, "
             f"{m['cores']} cores, Python {m['python']}, NumPy {m['numpy']}; tools "
             + ", ".join(f"{k} {v}" for k, v in sorted(result["tools"].items())) + ".",
             "", "Error against float64 (largest component error):", ""]
    lines += error_table(result)
    lines += ["", "Hardware (place and route, seed 1; both timing forms compute the same bits):",
              ""]
    lines += hardware_table(result)
    if any(e.get("kind") == "baseline" for e in result["configs"]):
        lines += ["", "The paper's claim against the classic baseline (`classic-closed`, the "
                  "timing-closed TBN unit), at equal throughput: at most "
                  f"{DSP_BAR:.0%} of its DSPs, no more LUT4s, no lower Fmax, no larger "
                  "error in any band below 1:", ""]
        lines += claim_table(result)
    lines += ["", "Software (this machine, same run):", ""]
    lines += software_table(result)
    if result.get("growth"):
        lines += ["", "Growth with the work (`bench/growth.py`: each family's arithmetic at "
                  "input widths of 10-24 bits and ROMs of 256-4096 words; hardware "
                  "timing-closed, seed 1):", ""]
        lines += growth_tables(result)
    return "\n".join(lines) + "\n"


def render_doc(result, *, plot=None, growth_plot=None):
    """``docs/bench.md``: how the benchmark measures, then :func:`format_report`'s tables;
    ``plot`` is the picture's path relative to the doc, or None."""
    lines = [
        "# Run time against error: the benchmark",
        "",
        "Generated by `tangent-unit bench --markdown docs/bench.md --json docs/bench.json "
        "--plot docs/bench.png --growth-plot docs/growth.png` (`tests/bench/test_doc.py` checks that its error table is the "
        "one the code computes now).",
        "",
        "- **Error**: the largest component error of each preset's bit-exact model against "
        "float64 (`polar_rotation(A, normalize(N))`, at |Ny| = 1 the frame of azimuth 0), "
        "per band |Ny| <= b of the true Ny, worst and 99.9th percentile, on the same vectors "
        "for all: unit A, N with |Ny| drawn uniform on the sphere, uniform in |Ny|, and "
        "log-uniform in 1 - |Ny| down to 2^-20, plus N = (0, +-1, 0), and each preset's stress "
        "cases whose inputs are unit vectors (`bench/accuracy.py`).",
        "- **Floor**: float64 exact arithmetic on the same vectors rounded to the input format, "
        "the rounded N renormalized: what the input format alone costs. Beside it formula (9) "
        "exact on the rounded inputs (trusting |N| = 1).",
        "- **Hardware**: `tangent-unit synth` (seed 1) of each preset as drawn and "
        "timing-closed (`NAME-closed`; the same bits, so the same error); docs/fpga.md has the "
        "spread over seeds and the critical paths.",
        "- **Software**: this machine, in the same run; the simulators' runs are checked bit "
        "for bit against the model.",
        "",
    ]
    if plot:
        lines += [f"![error against cost]({plot})", ""]
    if growth_plot:
        lines += [f"![growth with the work]({growth_plot})", ""]
    lines += [*real_asset_section(), "", "## The benchmark", "", ""]
    return "\n".join(lines) + format_report(result)


def real_asset_section():
    """What the unit saves against TBN on a real asset, per vertex and per pixel, beside the
    cotangent frame (the counts of :func:`scenes.cost.cost_table`; the pictures are
    docs/assets.md's)."""
    return ["## On a real asset", "",
            "The unit in the asset's frame (`paper-asset`: the asset's own map, mirrored and "
            "shared UVs served) against the classic TBN path and against the cotangent frame "
            "of renderers that store no tangents, per vertex and per pixel with two lights "
            "and the view (counted from the code, `scenes/cost.py`); their pictures against "
            "the classic one on every asset are in [assets.md](assets.md).", "",
            *cost_table(3)]


#: The error goals of the "right choice" table, at |Ny| <= GOAL_BAND.
GOALS = (3e-2, 1e-2, 3e-3, 1e-3, 3e-4)
GOAL_BAND = "0.99"


def growth_tables(result):
    """The growth section: error per family, width and ROM size beside the floor of each
    width; the hardware of the measured ones; the cheapest choice for each error goal."""
    from .growth import right_choice

    grown = result["growth"]
    t = grown["target"]
    lines = _header(["family", "width", "ROM words", "ROM bits", "worst \\|Ny\\| <= 0.9",
                     "worst 0.99", "worst 0.999", "floor 0.99", f"DSP ({t})", "LUT4",
                     "Fmax MHz", "ns/vector"])
    for row in grown["rows"]:
        hw = row.get("hardware")
        floor = grown["floor"][str(row["width"])]["0.99"]["worst"]
        cost = (["-"] * 4 if hw is None else
                [str(hw["dsp"]), str(hw["lut"]), _n(hw["fmax_mhz"]),
                 _n(hw["ns_per_vector"], 2)] if hw["fits"] else
                [str(hw["dsp"]), str(hw["lut"]), "does not fit", "-"])
        lines.append(_line([row["family"], str(row["width"]), str(row["words"]),
                            str(row["rom_bits"]), _e(row["error"]["0.9"]["worst"]),
                            _e(row["error"]["0.99"]["worst"]),
                            _e(row["error"]["0.999"]["worst"]), _e(floor), *cost]))
    for item in grown["impossible"]:
        lines.append(_line([item["name"], "-", "-", "-", item["reason"], *["-"] * 7]))
    rows = [{"name": r["name"], "error": r["error"],
             "dsp": r["hardware"]["dsp"] if r.get("hardware") and r["hardware"]["fits"]
             else None,
             "lut": r["hardware"]["lut"] if r.get("hardware") else None} for r in grown["rows"]]
    lines += ["", f"The right choice: the fewest {t} DSPs (then LUT4s) among the measured "
              f"configurations whose worst error at \\|Ny\\| <= {GOAL_BAND} is at most the goal:",
              ""]
    lines += _header(["error goal", "configuration", "DSP", "LUT4", "worst error"])
    for goal, row in right_choice(rows, GOAL_BAND, GOALS):
        if row is None:
            lines.append(_line([f"{goal:.0e}", "none measured", "-", "-", "-"]))
        else:
            lines.append(_line([f"{goal:.0e}", f"`{row['name']}`", str(row["dsp"]),
                                str(row["lut"]), _e(row["error"][GOAL_BAND]["worst"])]))
    return lines


#: The claim's bar: the preset's DSPs at equal throughput, as a fraction of the baseline's.
DSP_BAR = 0.55


def claim_rows(result, baseline="classic-closed"):
    """The paper's claim against the baseline, per target and preset form: the units it takes
    to match the baseline's vectors per second (k = ceil(baseline Fmax/II over the preset's)),
    their DSPs and LUT4s against the baseline's, Fmax, and the bands where its error is
    larger. A row meets the claim where k DSPs <= :data:`DSP_BAR` of the baseline's, k LUT4s
    <= the baseline's, Fmax >= the baseline's and no band is worse."""
    import math

    base = next((e for e in result["configs"] if e["name"] == baseline), None)
    if base is None:
        return []
    rows = []
    for t in result["targets"]:
        if not base["fits"][t]:
            continue
        rate = base["fmax_mhz"][t] / base["ii"][t]
        for entry in result["configs"]:
            if entry.get("kind") == "baseline" or not entry["fits"][t]:
                continue
            k = math.ceil(rate / (entry["fmax_mhz"][t] / entry["ii"][t]) - 1e-9)
            worse = [b for b in result["bands"] if b != "1"
                     and entry["error"][b]["worst"] > base["error"][b]["worst"]]
            dsp, lut = k * entry["dsp"][t], k * entry["lut"][t]
            meets = (dsp <= DSP_BAR * base["dsp"][t] and lut <= base["lut"][t]
                     and entry["fmax_mhz"][t] >= base["fmax_mhz"][t] and not worse)
            rows.append({"target": t, "config": entry["name"], "units": k, "dsp": dsp,
                         "dsp_ratio": dsp / base["dsp"][t], "lut": lut,
                         "lut_baseline": base["lut"][t], "fmax_mhz": entry["fmax_mhz"][t],
                         "fmax_baseline": base["fmax_mhz"][t], "worse_bands": worse,
                         "meets": meets})
    return rows


def claim_table(result, baseline="classic-closed"):
    """:func:`claim_rows` as a table."""
    lines = _header(["target", "configuration", "units for equal throughput",
                     "DSP (baseline's)", "DSP ratio", "LUT4 (baseline's)",
                     "Fmax MHz (baseline's)", "bands with larger error", "meets the claim"])
    for r in claim_rows(result, baseline):
        lines.append(_line([r["target"], f"`{r['config']}`", str(r["units"]),
                            f"{r['dsp']} ({round(r['dsp'] / r['dsp_ratio'])})",
                            f"{r['dsp_ratio']:.2f}", f"{r['lut']} ({r['lut_baseline']})",
                            f"{r['fmax_mhz']:.1f} ({r['fmax_baseline']:.1f})",
                            ", ".join(r["worse_bands"]) or "none",
                            "yes" if r["meets"] else "no"]))
    return lines


def headline_table(result):
    """The README's table: each preset's and the baseline's timing-closed form, worst error
    at |Ny| <= 0.9 and 0.999, and per target DSPs, LUT4s, Fmax and ns per vector."""
    targets = result["targets"]
    head = ["configuration", "worst error \\|Ny\\| <= 0.9", "<= 0.999"]
    for t in targets:
        head += [f"{t} DSP", "LUT4", "MHz", "ns/vector"]
    lines = _header(head)
    for entry in result["configs"]:
        if entry["timing"] != "closed":
            continue
        cells = [f"`{entry['name']}`", _e(entry["error"]["0.9"]["worst"]),
                 _e(entry["error"]["0.999"]["worst"])]
        for t in targets:
            if entry["fits"][t]:
                cells += [str(entry["dsp"][t]), str(entry["lut"][t]),
                          _n(entry["fmax_mhz"][t]), _n(entry["ns_per_vector"][t])]
            else:
                cells += [f"{entry['dsp'][t]}: does not fit", "-", "-", "-"]
        lines.append(_line(cells))
    return lines


def claim_summary(result, *, preset="paper-pipelined-closed", target="ecp5-25k",
                  baseline="classic-closed"):
    """The README's paragraph on the paper's claim, from the run's numbers."""
    rows = {(r["target"], r["config"]): r for r in claim_rows(result, baseline)}
    r = rows[(target, preset)]
    floor = result["floor"]["s1.14"]["floor"]
    base = next(e for e in result["configs"] if e["name"] == baseline)
    worse = ("every band" if len(r["worse_bands"]) == 4 else
             "the bands " + ", ".join(r["worse_bands"])) if r["worse_bands"] else "no band"
    return (f"What the benchmark says about the paper's claim: at equal throughput on the "
            f"{target}, `{preset}` takes {r['dsp_ratio']:.2f} of the baseline's DSPs "
            f"({r['dsp']} of {base['dsp'][target]}), {r['lut']} LUT4s against "
            f"{r['lut_baseline']} and {r['fmax_mhz']:.1f} MHz against "
            f"{r['fmax_baseline']:.1f}, but its error is larger in {worse}, and no datapath "
            f"that sees only the rounded N can close that: with s1.14 inputs, exact "
            f"arithmetic on the rounded A and N, N renormalized, is already at "
            f"{floor['0.99']['worst']:.1e} for \\|Ny\\| <= 0.99 and "
            f"{floor['0.999']['worst']:.1e} for 0.999, against the baseline's "
            f"{base['error']['0.999']['worst']:.1e} (it is handed the interpolated tangent "
            f"frame, nine more inputs). The unit wins on cost; on accuracy near the pole it "
            f"cannot, at equal input format.")
