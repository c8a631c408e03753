"""The bit-exact fixed-point model: the contract the RTL matches bit for bit.

Integer codes in, integer codes and flags out, with exactly the arithmetic of the
configuration's datapath graph (:mod:`models.datapaths`: every product exact, every dropped
bit rounded as configured, every quantization point saturating), run by the evaluator of
:mod:`models.evaluate`: columns, in-place operations and chunks that stay in cache.
"""

from dataclasses import dataclass

import numpy as np

from .datapaths import datapath
from .evaluate import compile_graph
from .flags import Flag, has_skip, in_asset_frame

__all__ = ["FixedResult", "as_codes", "transform_columns", "transform_codes", "run_vectors",
           "transform_floats", "encode_inputs", "encode_frame", "cull_bits", "cull_column",
           "frame_codes", "extra_columns", "decode_frame", "CHUNK"]

#: Vectors per chunk: the dozen int64 columns of one chunk stay in a 2 MiB cache
#: (measured fastest on this machine among 1024..16384).
CHUNK = 16384


@dataclass(frozen=True)
class FixedResult:
    """Output of the model.

    Attributes
    ----------
    codes : (n, 3) int64, ``config.out_format``
    flags : (n,) int64, :class:`~models.flags.Flag` bits
    """

    codes: np.ndarray
    flags: np.ndarray


def as_codes(array, name):
    """``array`` as (n, 3) int64 codes, or a ValueError naming ``name``."""
    array = np.asarray(array)
    if array.ndim != 2 or array.shape[1] != 3:
        raise ValueError(f"`{name}` must have shape (n, 3), not {array.shape}")
    if not np.issubdtype(array.dtype, np.integer):
        raise ValueError(f"`{name}` must hold integer codes, not {array.dtype}")
    return array.astype(np.int64, copy=False)


def _program(config):
    return compile_graph(datapath(config))


def transform_columns(columns, config, *, chunk=CHUNK):
    """The model's core on six contiguous int64 columns ax, ay, az, nx, ny, nz (and after
    them ``cull`` for a unit with run-time skip, fc, fs, fw for a unit in the asset's frame:
    nothing skipped and the identity rotation where they are left out).

    Parameters
    ----------
    columns : (6, n) int64, codes of ``config.in_format`` (not checked: see
        :func:`transform_codes` for arbitrary integers)

    Returns
    -------
    codes : (3, n) int64, out_x, out_y, out_z
    flags : (n,) int64
    """
    columns = np.ascontiguousarray(columns, dtype=np.int64)
    if len(columns) == 6 and len(datapath(config).inputs) > 6:
        # A unit with run-time skip has a port cull (0: nothing skipped), one in the asset's
        # frame fc, fs, fw (the identity rotation).
        columns = np.concatenate([columns, np.stack(extra_columns(columns.shape[1], config))])
    program = _program(config)
    count = columns.shape[1]
    flags = np.zeros(count, dtype=np.int64)
    out = np.empty((3, count), dtype=np.int64)
    work = np.empty((program.columns, min(chunk, count)), dtype=np.int64)
    for start in range(0, count, chunk):
        stop = min(start + chunk, count)
        program.run(columns[:, start:stop], out[:, start:stop], flags[start:stop],
                    work[:, :stop - start])
    return out, flags


def transform_codes(a, n, config, *, cull=None, frame=None, chunk=CHUNK):
    """Run the unit on integer codes.

    Parameters
    ----------
    a, n : (n, 3) integer, codes of ``config.in_format``. Codes outside the format are clipped
        to it and flagged :data:`~models.flags.Flag.CLIP` (the RTL's ports cannot carry them).
    config : Config
    cull : (n,) of 0 and 1, the ``cull`` input of a unit with run-time skip
        (``config.skip``; :func:`cull_bits`); None: 0 for every vector (nothing skipped)
    frame : (n, 3) integer, the ``fc``, ``fs`` codes (``config.frame_format``) and the ``fw``
        bit of a unit in the asset's frame (``config.frame = "asset"``; :func:`frame_codes`);
        None: the identity rotation for every vector (fc = 1, fs = 0, fw = 0)

    Returns
    -------
    FixedResult
    """
    a = as_codes(a, "a")
    n = as_codes(n, "n")
    if a.shape != n.shape:
        raise ValueError(f"`a` and `n` must have the same shape, not {a.shape} and {n.shape}")
    return run_vectors([a, n, *extra_columns(len(a), config, cull=cull, frame=frame)], config,
                       chunk=chunk)


def cull_bits(cull, count):
    """``cull`` as (count,) int64 zeros and ones, or a ValueError that names it."""
    bits = np.asarray(cull)
    if bits.shape != (count,):
        raise ValueError(f"`cull` must have shape ({count},), one bit a vector, not {bits.shape}")
    if bits.dtype != bool and not np.issubdtype(bits.dtype, np.integer):
        raise ValueError(f"`cull` must hold 0 and 1, not {bits.dtype} values")
    if count and (bits.min() < 0 or bits.max() > 1):
        bad = bits[(bits < 0) | (bits > 1)][0]
        raise ValueError(f"`cull` must hold 0 and 1, not {int(bad)}")
    return bits.astype(np.int64)


def cull_column(cull, count, config):
    """The ``cull`` port's column for :func:`run_vectors`: ``[]`` for a unit without it
    (where ``cull`` must be None), else ``[bits]`` (zeros for None)."""
    if not has_skip(config):
        if cull is not None:
            raise ValueError(f"`cull` is an input only of a unit with run-time skip; "
                             f"configuration {config.name!r} has `skip` 'none'")
        return []
    return [np.zeros(count, dtype=np.int64) if cull is None else cull_bits(cull, count)]


def frame_codes(frame, count, config):
    """``frame`` as the three (count,) int64 columns fc, fs, fw of ``config``'s unit in the
    asset's frame, or a ValueError that names what is wrong (codes outside
    ``config.frame_format``, an ``fw`` other than 0 and 1). None: the identity rotation."""
    fmt = config.frame_format
    if frame is None:
        return [np.full(count, 1 << fmt.frac_bits, dtype=np.int64),
                np.zeros(count, dtype=np.int64), np.zeros(count, dtype=np.int64)]
    codes = np.asarray(frame)
    if codes.shape != (count, 3):
        raise ValueError(f"`frame` must have shape ({count}, 3) (fc, fs, fw a vector), not "
                         f"{codes.shape}")
    if not np.issubdtype(codes.dtype, np.integer):
        raise ValueError(f"`frame` must hold integer codes, not {codes.dtype}")
    codes = codes.astype(np.int64)
    cs = codes[:, :2]
    if count and (cs.min() < fmt.min_code or cs.max() > fmt.max_code):
        bad = cs[(cs < fmt.min_code) | (cs > fmt.max_code)][0]
        raise ValueError(f"`frame` fc and fs must be codes of {fmt} ({fmt.min_code}.."
                         f"{fmt.max_code}), not {int(bad)}")
    w = codes[:, 2]
    if count and (w.min() < 0 or w.max() > 1):
        bad = w[(w < 0) | (w > 1)][0]
        raise ValueError(f"`frame` fw must be 0 or 1, not {int(bad)}")
    return [np.ascontiguousarray(codes[:, k]) for k in range(3)]


def extra_columns(count, config, *, cull=None, frame=None):
    """The one-bit and frame ports' columns of ``config``'s unit for :func:`run_vectors`, in
    port order: ``cull`` (:func:`cull_column`), then fc, fs, fw (:func:`frame_codes`) where
    ``config.frame`` is ``"asset"`` (where it is not, ``frame`` must be None)."""
    columns = cull_column(cull, count, config)
    if not in_asset_frame(config):
        if frame is not None:
            raise ValueError(f"`frame` is an input only of a unit in the asset's frame; "
                             f"configuration {config.name!r} has `frame` 'unit'")
        return columns
    return columns + frame_codes(frame, count, config)


def encode_frame(frame, config):
    """Float (n, 3) cosine, sine and handedness (+-1) of the asset's frame to the codes
    :func:`frame_codes` takes: rounded to nearest and saturated to ``config.frame_format``,
    fw = 1 where the handedness is negative."""
    frame = np.asarray(frame, dtype=np.float64)
    if frame.ndim != 2 or frame.shape[1] != 3:
        raise ValueError(f"`frame` must have shape (n, 3) (cosine, sine, handedness), not "
                         f"{frame.shape}")
    if not np.isfinite(frame).all():
        row = int(np.flatnonzero(~np.isfinite(frame).all(axis=1))[0])
        raise ValueError(f"`frame` must hold finite numbers, not {frame[row].tolist()} "
                         f"(row {row})")
    codes, _ = config.frame_format.encode(frame[:, :2])
    return np.concatenate([codes, (frame[:, 2:] < 0).astype(np.int64)], axis=1)


def decode_frame(codes, config):
    """The (n, 3) fc, fs, fw codes as the float (cosine, sine, handedness +-1) the unit
    rotates by: the inverse of :func:`encode_frame` up to its rounding."""
    codes = np.asarray(codes)
    return np.concatenate([config.frame_format.decode(codes[:, :2]),
                           1.0 - 2.0 * codes[:, 2:]], axis=1)


def run_vectors(vectors, config, *, chunk=CHUNK):
    """The datapath of ``config`` on its input vectors as (m, 3) int64 code arrays of one
    length, in port order (A, N for formula (9); A, T, B, N for the classic baseline), and
    after them any one-bit port as an (m,) column of 0 and 1 (``cull``): chunk by chunk,
    out-of-format codes clipped and flagged :data:`~models.flags.Flag.CLIP`.

    Returns
    -------
    FixedResult
    """
    program = _program(config)
    count = len(vectors[0])
    fmt = config.in_format
    flags = np.zeros(count, dtype=np.int64)
    codes = np.empty((count, 3), dtype=np.int64)
    size = min(chunk, count)
    triples = [v for v in vectors if v.ndim == 2]
    bits = [v for v in vectors if v.ndim == 1]
    cols = np.empty((3 * len(triples) + len(bits), size), dtype=np.int64)
    outs = np.empty((3, size), dtype=np.int64)
    work = np.empty((program.columns, size), dtype=np.int64)
    for start in range(0, count, chunk):
        stop = min(start + chunk, count)
        k = stop - start
        c, o, f = cols[:, :k], outs[:, :k], flags[start:stop]
        # Transposing a block that sits in cache is cheap; a strided pass over all of a
        # vector is not.
        for j, v in enumerate(triples):
            c[3 * j:3 * j + 3] = v[start:stop].T
        codes_of = c[:3 * len(triples)]
        if codes_of.min() < fmt.min_code or codes_of.max() > fmt.max_code:
            over = ((codes_of < fmt.min_code) | (codes_of > fmt.max_code)).any(axis=0)
            f[over] |= int(Flag.CLIP)
            np.clip(codes_of, fmt.min_code, fmt.max_code, out=codes_of)
        for j, v in enumerate(bits):
            c[3 * len(triples) + j] = v[start:stop]
        program.run(c, o, f, work[:, :k])
        codes[start:stop] = o.T
    return FixedResult(codes=codes, flags=flags)


def encode_inputs(vectors, config):
    """Float (n, 6) ax, ay, az, nx, ny, nz to codes: rounded to nearest, saturated.

    Returns
    -------
    a, n : (n, 3) int64 codes
    clipped : (n,) bool, True where any component was out of the format's range
    """
    vectors = np.asarray(vectors)
    if vectors.ndim != 2 or vectors.shape[1] != 6:
        raise ValueError(f"input vectors must have shape (n, 6) (ax, ay, az, nx, ny, nz), "
                         f"not {vectors.shape}")
    if not np.issubdtype(vectors.dtype, np.floating):
        raise ValueError(f"input vectors must be floating point, not {vectors.dtype}")
    codes, clipped = config.in_format.encode(vectors)
    return codes[:, :3], codes[:, 3:], clipped.any(axis=1)


def transform_floats(vectors, config, *, cull=None, frame=None):
    """Float (n, 6) in, like ``tangent-unit model``: encode, run, decode (``cull``: as
    :func:`transform_codes` takes it; ``frame``: float (n, 3) as :func:`encode_frame` takes
    it).

    Returns
    -------
    out : (n, 3) float64, decoded outputs
    result : FixedResult (``flags`` include :data:`~models.flags.Flag.CLIP` from encoding)
    """
    a, n, clipped = encode_inputs(vectors, config)
    codes = None if frame is None else encode_frame(frame, config)
    result = transform_codes(a, n, config, cull=cull, frame=codes)
    flags = result.flags | np.where(clipped, int(Flag.CLIP), 0)
    result = FixedResult(codes=result.codes, flags=flags)
    return config.out_format.decode(result.codes), result
