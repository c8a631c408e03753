"""The error budget's driver: the bound of a band (:func:`bound_terms`, :func:`error_bound`)
and the table of bounds beside measured errors (:func:`budget_table`), for any
configuration: the analytic bound and the vectors it is measured on are its family's
(:meth:`models.families.DatapathFamily.bound_terms`; formula (9)'s derivation is in
:mod:`models.families.formula9.budget`); here the band is checked, the asset frame's
rotation added, and every bound refused where a format could saturate.

The error is the largest absolute error of any output component of
:func:`models.fixed_model.transform_codes`, run on float64 unit vectors A, N rounded to
``config.in_format`` (to nearest), against the float64 reference of the unrounded A, N, over
all inputs with true |Ny| <= ``ny_max`` whose quantized |Ny| is not in the pole.
"""

import math

from . import adversary
from .bounds import Bound, NoBound, band_row, check_no_saturation, check_ny_max
from .datapaths import datapath
from .families import family_of
from .flags import in_asset_frame
from .graph import rounding_error

__all__ = ["BANDS", "Bound", "NoBound", "bound_terms", "error_bound", "rounding_error",
           "budget_table", "band_row", "TIGHTNESS", "FRAME_TERM"]

#: The budget's promise besides holding: in every band the measured worst case is at least
#: this fraction of the bound (issue 2: "tight: at least half the bound").
TIGHTNESS = 0.5

#: The |Ny| bands of the table (each band is |Ny| <= ny_max).
BANDS = (0.5, 0.9, 0.99, 0.999)


def bound_terms(config, ny_max):
    """The bound of the band |Ny| <= ``ny_max`` with its terms.

    Parameters
    ----------
    config : Config
    ny_max : float in [0, 1)

    Returns
    -------
    Bound

    Raises
    ------
    NoBound
        A format of ``config`` could saturate for a band vector.
    """
    ny_max = check_ny_max(ny_max)
    if in_asset_frame(config):
        return _asset_frame_bound(config, ny_max)
    family = family_of(config)
    bound = family.bound_terms(config, ny_max)
    check_no_saturation(config, bound.bound, family.bounded_formats)
    return bound


#: The term of the asset frame's rotation: its rounding to out_format.
FRAME_TERM = "round_frame"


def _asset_frame_bound(config, ny_max):
    """The bound of a unit in the asset's frame against float64 formula (9) rotated by the
    decoded fc, fs (and mirrored by fw): the unit frame's bound, each term times the
    rotation's gain, plus the rotation's rounding. x' = fc x + fs y errs by at most
    |(fc, fs)| |(ex, ey)| <= |(fc, fs)| sqrt(2) b, and |(fc, fs)| of a unit angle rounded to
    nearest in frame_format is at most 1 + 2^-(F+1) sqrt(2)."""
    unit = bound_terms(config.replace(frame="unit"), ny_max)
    f = config.frame_format.frac_bits
    gain = math.sqrt(2.0) * (1.0 + math.sqrt(2.0) * 2.0 ** -(f + 1))
    terms = {name: value * gain for name, value in unit.terms.items()}
    terms[FRAME_TERM] = datapath(config).rounding_error("xf.q")
    total = sum(terms.values())
    check_no_saturation(config, total)
    return Bound(bound=total, terms=terms, component=unit.component, cell=unit.cell)


def error_bound(config, ny_max):
    """Largest absolute error of any output component for unit inputs with |Ny| <= ny_max.

    >>> from tangent_unit.models.config import preset
    >>> 0.004 < error_bound(preset("paper"), 0.9) < 0.006
    True
    """
    return bound_terms(config, ny_max).bound


def budget_table(config, bands=BANDS, *, random=1_000_000, seed=0, per_point=64, search=16):
    """The bound of each band beside the model's measured worst error.

    Parameters
    ----------
    config : Config
    bands : sequence of float in [0, 1), the bands |Ny| <= ny_max
    random : int, random unit vector pairs to measure (seeded by ``seed``)
    per_point : int, adversarial vectors at each cell end (see
        :func:`models.adversary.adversarial_inputs`)
    search : int, worst adversarial vectors of each band that the local search turns further
        (0: none)

    Returns
    -------
    rows : list of dict, one per band: ``ny_max``, ``bound``, ``terms``, ``component``,
        ``cell``, ``measured`` (the larger of ``measured_cells`` and ``measured_random``),
        ``ratio`` (measured / bound), the same in output ulps (``*_ulps``), the vectors
        measured (``vectors_cells``, ``vectors_random``) and the worst vector (``worst_a``,
        ``worst_n``)
    pole : dict, ``cells`` and ``random``: vectors whose quantized |Ny| is in the pole
    """
    # The bands are on N's component along the reference axis: the adversarial vectors are
    # built in the unit's frame, and the axis is wiring (models.axes), so the y-axis twin of
    # the configuration gives the same outputs on them.
    config = config.replace(axis="y")
    bands = tuple(check_ny_max(b) for b in bands)
    if not bands:
        raise ValueError("`bands` must name at least one band, not ()")
    for name, value in (("random", random), ("per_point", per_point), ("search", search)):
        if isinstance(value, bool) or not isinstance(value, int) or value < 0:
            raise ValueError(f"`{name}` must be a non-negative integer, not {value!r}")
    return family_of(config).budget_table(config, bands, random=random, seed=seed,
                                          per_point=per_point, search=search,
                                          adversary=adversary, bound=bound_terms)
