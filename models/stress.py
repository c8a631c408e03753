"""The stress suite for numerical stability: the vectors that find a unit's weak spots.

:func:`stress_cases` builds the cases for a configuration (deterministic, seeded per case), so
the bit-exact model, the RTL simulation and the tests all run the same vectors.
:func:`run_stress` runs them through the bit-exact model and measures each against the float64
reference :func:`~models.reference.polar_rotation` of the intended A and the normalized
intended N (equal to formula (9) to 1e-12 where that is defined, and defined at the pole too,
where it is taken to be the frame of azimuth 0).
"""

import numpy as np

from ._stress_cases import (CASE_NAMES, DEFAULT_COUNT, UNIT_INPUT_TOLERANCE, StressCase,
                            stress_cases)
from .budget import NoBound, error_bound
from .fixed_model import transform_codes
from .flags import Flag
from .reference import polar_rotation

__all__ = ["StressCase", "CASE_NAMES", "DEFAULT_COUNT", "OFF_POLE_NY", "LENGTH_TOLERANCE",
           "POLE_EXAMPLE_A", "REFERENCE", "UNIT_INPUT_TOLERANCE", "stress_cases", "run_case",
           "run_stress", "format_report", "verdict"]

#: "Away from the pole" means |Ny| <= this (of the normalized intended N). The scenes we know
#: stay below it (the barrel's normals have |Ny| <= 0.88).
OFF_POLE_NY = 0.9
#: The output "stayed unit length" when | |out| - |A| | is at most this: half a step of an
#: 8-bit display (1/512), what a lit 8-bit pixel can show.
LENGTH_TOLERANCE = 2.0 ** -9
#: The A of the report's example outputs at N = (0, +-1, 0): a unit vector with no zero
#: component, so every output component shows what the pole policy did.
POLE_EXAMPLE_A = (0.48, 0.6, 0.64)
#: What the errors are measured against.
REFERENCE = "polar_rotation(a_float, normalize(n_float))"


def _flag_names(value):
    return [flag.name for flag in Flag if int(value) & flag]


def _reference(a_float, n_float):
    """polar_rotation of the intended A and normalized N; NaN rows where N = 0.

    Adding 0.0 turns -0.0 into +0.0, so that at |Ny| = 1 (where the frame is not defined)
    the reference always takes azimuth atan2(+0, +0) = 0, the frame of the "axis" policy.
    """
    norm = np.linalg.norm(n_float, axis=1, keepdims=True)
    with np.errstate(invalid="ignore", divide="ignore"):
        unit_n = n_float / norm + 0.0
    ref = polar_rotation(a_float, np.where(norm > 0, unit_n, 0.0))
    ref[norm[:, 0] == 0] = np.nan
    return ref, np.where(norm > 0, unit_n, np.nan)


def run_case(case, config):
    """Run one :class:`StressCase` through the bit-exact model.

    Returns
    -------
    out : (k, 3) float64, decoded outputs
    codes : (k, 3) int64
    flags : (k,) int64, with :data:`~models.flags.Flag.CLIP` where encoding clipped
    """
    result = transform_codes(case.a, case.n, config)
    flags = result.flags | np.where(case.clipped, int(Flag.CLIP), 0)
    return config.out_format.decode(result.codes), result.codes, flags


def _worst(err, mask):
    if not mask.any():
        return None, None
    masked = np.where(mask, err, -1.0)
    k = int(np.argmax(masked))
    return float(masked[k]), k


def _is_unit(v):
    return bool(np.all(np.abs(np.linalg.norm(v, axis=1) - 1.0) <= UNIT_INPUT_TOLERANCE))


def _measure(case, config, bound):
    out, codes, flags = run_case(case, config)
    ref, unit_n = _reference(case.a_float, case.n_float)
    has_ref = np.isfinite(ref).all(axis=1)
    off_pole = has_ref & (np.abs(unit_n[:, 1]) <= OFF_POLE_NY)
    err = np.where(has_ref, np.abs(out - np.where(has_ref[:, None], ref, 0.0)).max(axis=1),
                   0.0)
    length = np.abs(np.linalg.norm(out, axis=1) - np.linalg.norm(case.a_float, axis=1))
    worst, k = _worst(err, has_ref)
    worst_off, _ = _worst(err, off_pole)
    worst_unflagged, _ = _worst(err, has_ref & (flags == 0))
    length_all, _ = _worst(length, has_ref)
    length_off, _ = _worst(length, off_pole)
    ulp = config.out_format.ulp
    unit = _is_unit(case.a_float) and _is_unit(case.n_float)
    within_bound = (None if not unit or worst_off is None or bound is None
                    else worst_off <= bound)
    entry = {
        "name": case.name,
        "description": case.description,
        "vectors": len(case),
        "unit_inputs": unit,
        "no_reference": int(np.count_nonzero(~has_ref)),
        "off_pole_vectors": int(np.count_nonzero(off_pole)),
        "error": {
            "max": worst,
            "max_ulps": None if worst is None else worst / ulp,
            "off_pole_max": worst_off,
            "off_pole_max_ulps": None if worst_off is None else worst_off / ulp,
            "unflagged_max": worst_unflagged,
            "off_pole_within_bound": within_bound,
            "at": None if k is None else {
                "a": case.a_float[k].tolist(), "n": case.n_float[k].tolist(),
                "out": out[k].tolist(), "reference": ref[k].tolist(),
                "flags": _flag_names(flags[k])},
        },
        "length": {
            "max": length_all,
            "off_pole_max": length_off,
            "within": None if length_all is None else length_all <= LENGTH_TOLERANCE,
            "off_pole_within": None if length_off is None else length_off <= LENGTH_TOLERANCE,
        },
        "flags": {name: int(np.count_nonzero(flags & flag))
                  for name, flag in (("POLE", Flag.POLE), ("SAT", Flag.SAT),
                                     ("CLIP", Flag.CLIP))},
    }
    return entry


def _pole_examples(config):
    a = np.array([POLE_EXAMPLE_A, POLE_EXAMPLE_A])
    n = np.array([[0.0, 1.0, 0.0], [0.0, -1.0, 0.0]])
    a_codes = config.in_format.encode(a)[0]
    n_codes = config.in_format.encode(n)[0]
    result = transform_codes(a_codes, n_codes, config)
    out = config.out_format.decode(result.codes)
    ref = polar_rotation(a, n)
    return [{"a": a[k].tolist(), "n": n[k].tolist(), "out": out[k].tolist(),
             "codes": result.codes[k].tolist(), "flags": _flag_names(result.flags[k]),
             "reference": np.round(ref[k], 15).tolist()} for k in range(2)]


def run_stress(config, *, count=DEFAULT_COUNT):
    """Run every stress case through the bit-exact model and measure it.

    Parameters
    ----------
    config : Config
    count : int
        Random vectors per randomly drawn case (see :func:`stress_cases`).

    Returns
    -------
    dict
        JSON-able: ``config``, ``reference`` (:data:`REFERENCE`), ``off_pole_ny``,
        ``length_tolerance``, ``out_ulp``, ``off_pole_bound`` (the error budget's
        :func:`~models.budget.error_bound` for unit inputs with |Ny| <= ``off_pole_ny``; None
        where the budget cannot bound the configuration), ``cases`` (per case: ``vectors``,
        ``unit_inputs`` (every intended A and N a unit vector), ``error``
        (``max``, ``off_pole_max`` and ``unflagged_max`` (over the vectors with no flag): the
        absolute error of any output component, also in output ulps, with the worst vector;
        ``off_pole_within_bound`` for unit-input cases), ``length`` (max | |out| - |A| |, all
        and off the pole, and whether within ``length_tolerance``), ``flags`` (vectors flagged POLE, SAT,
        CLIP)), and ``pole_policy`` (the policy and the outputs at N = (0, +-1, 0) for
        A = :data:`POLE_EXAMPLE_A`). Vectors with N = 0 have no reference and are left out
        of the error and length.
    """
    # The cases are built in the unit's frame (Ny is N's component along the reference
    # axis); the axis is wiring, so the y-axis twin gives the same outputs on them.
    config = config.replace(axis="y")
    cases = stress_cases(config, count=count)
    try:
        bound = error_bound(config, OFF_POLE_NY)
    except NoBound:
        bound = None
    measured = [_measure(case, config, bound) for case in cases]
    return {
        "config": config.to_dict(),
        "reference": REFERENCE,
        "off_pole_ny": OFF_POLE_NY,
        "length_tolerance": LENGTH_TOLERANCE,
        "out_ulp": config.out_format.ulp,
        "off_pole_bound": bound,
        "cases": measured,
        "pole_policy": {"policy": config.pole_policy, "examples": _pole_examples(config)},
        "verdict": verdict(measured, bound),
    }


def verdict(cases, bound):
    """``{"pass", "failures", "not_unit_length"}``: the budget's promise, checked: every case
    whose intended inputs are unit vectors stays, off the pole, within the error bound (each
    failure one sentence). ``not_unit_length`` names the unit-input cases whose output length
    is off by more than :data:`LENGTH_TOLERANCE` off the pole (not a failure: the bound allows
    a length error of up to sqrt(3) times itself)."""
    failures, long = [], []
    for case in cases:
        if not case["unit_inputs"]:
            continue
        e, n = case["error"], case["length"]
        if e["off_pole_within_bound"] is False:
            failures.append(f"{case['name']}: off-pole error {e['off_pole_max']:.3g} above "
                            f"the bound {bound:.3g}")
        if n["off_pole_within"] is False:
            long.append(case["name"])
    return {"pass": not failures, "failures": failures, "not_unit_length": long}


def _num(value, spec=".2e"):
    return "-" if value is None else format(value, spec)


def _yes(value):
    return "-" if value is None else ("yes" if value else "no")


def format_report(report):
    """The report of :func:`run_stress` as a text table (one row per case)."""
    off = report["off_pole_ny"]
    head = ("case", "vectors", "unit in", "max error", "ulps", f"|Ny|<={off}", "<=bound",
            "no flag",
            "max ||out|-|A||",
            "unit?", "unit? off-pole", "POLE", "SAT", "CLIP")
    rows = []
    for case in report["cases"]:
        e, n, f = case["error"], case["length"], case["flags"]
        rows.append((case["name"], str(case["vectors"]), _yes(case["unit_inputs"]),
                     _num(e["max"]), _num(e["max_ulps"], ".1f"), _num(e["off_pole_max"]),
                     _yes(e["off_pole_within_bound"]),
                     _num(e["unflagged_max"]), _num(n["max"]),
                     _yes(n["within"]), _yes(n["off_pole_within"]), str(f["POLE"]),
                     str(f["SAT"]), str(f["CLIP"])))
    widths = [max(len(row[i]) for row in rows + [head]) for i in range(len(head))]
    lines = [f"stress: {report['config']['name']}, errors against {report['reference']}, "
             f"unit length within {report['length_tolerance']:.3g}, error bound at "
             f"|Ny| <= {off}: {_num(report['off_pole_bound'])}",
             "  ".join(h.ljust(w) for h, w in zip(head, widths)).rstrip(),
             "  ".join("-" * w for w in widths)]
    lines += ["  ".join(c.ljust(w) for c, w in zip(row, widths)).rstrip() for row in rows]
    pole = report["pole_policy"]
    lines.append(f"pole policy {pole['policy']!r}:")
    for ex in pole["examples"]:
        out = ", ".join(f"{v:+.5f}" for v in ex["out"])
        ref = ", ".join(f"{v:+.5f}" for v in ex["reference"])
        lines.append(f"  A = {tuple(ex['a'])}, N = {tuple(ex['n'])} -> ({out}) "
                     f"flags {'|'.join(ex['flags']) or '-'}; frame of azimuth 0: ({ref})")
    result = report["verdict"]
    long = result["not_unit_length"]
    length = (f"; output length within {report['length_tolerance']:.3g} off the pole in every "
              f"unit-input case" if not long else
              f"; output length off by more than {report['length_tolerance']:.3g} off the pole "
              f"in {', '.join(long)} (within what the bound allows)")
    if report["off_pole_bound"] is None:
        lines.append(f"verdict: no error bound (a format could saturate), nothing to check"
                     f"{length}")
    elif result["pass"]:
        lines.append(f"verdict: PASS: every unit-input case within the error bound "
                     f"{report['off_pole_bound']:.3g} off the pole (|Ny| <= {off}){length}")
    else:
        lines.append("verdict: FAIL: " + "; ".join(result["failures"]) + length)
    return "\n".join(lines)
