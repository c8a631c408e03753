"""The bit-exact fixed-point model: the contract the RTL matches bit for bit.

Integer codes in, integer codes and flags out, with exactly the arithmetic of the
configuration's datapath graph (:mod:`models.datapaths`: every product exact, every dropped
bit rounded as configured, every quantization point saturating), run by the evaluator of
:mod:`models.evaluate`: columns, in-place operations and chunks that stay in cache (the
reference, ``engine="numpy"``), or by the fused loop of :mod:`models.compiled` compiled from
the same graph with numba (``engine="compiled"``: bit for bit the same, some 10 to 20 times
faster; the NumPy evaluator where numba is missing, said in one line). Besides the (n, 3)
code arrays, :func:`transform_narrow` takes the unit's ports as int16 columns (int32 for
formats wider than 16 bits) and writes int16 outputs and uint8 flags, and
:func:`transform_stream` runs a stream of such chunks in bounded memory.
"""

from dataclasses import dataclass

import numpy as np

from .datapaths import datapath
from .evaluate import compile_graph
from .families import family_of
from .flags import Flag, has_skip, in_asset_frame

__all__ = ["FixedResult", "as_codes", "transform_columns", "transform_codes", "run_vectors",
           "transform_floats", "encode_inputs", "encode_frame", "cull_bits", "cull_column",
           "frame_codes", "extra_columns", "decode_frame", "CHUNK", "ENGINES", "code_dtype",
           "transform_narrow", "transform_stream", "STREAM_CHUNK"]

#: Vectors per chunk: the dozen int64 columns of one chunk stay in a 2 MiB cache
#: (measured fastest on this machine among 1024..16384).
CHUNK = 16384

#: The engines that run the model: the NumPy evaluator (the reference) and the fused loop
#: compiled with numba (:mod:`models.compiled`).
ENGINES = ("numpy", "compiled")

#: Vectors per chunk of :func:`transform_stream` where the caller's chunks are not given.
STREAM_CHUNK = 1 << 20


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


def _loop(config, engine):
    """The fused loop of ``config`` for ``engine`` ``"compiled"`` (None for ``"numpy"``, and
    where numba is missing: :func:`models.compiled.loop_for` says so)."""
    if engine not in ENGINES:
        raise ValueError(f"`engine` must be one of {', '.join(ENGINES)}, not {engine!r}")
    if engine == "numpy":
        return None
    from .compiled import loop_for
    return loop_for(config)


def transform_columns(columns, config, *, chunk=CHUNK, engine="numpy", threads=1):
    """The model's core on six contiguous int64 columns ax, ay, az, nx, ny, nz (and after
    them ``cull`` for a unit with run-time skip, fc, fs, fw for a unit in the asset's frame:
    nothing skipped and the identity rotation where they are left out).

    Parameters
    ----------
    columns : (6, n) int64, codes of ``config.in_format`` (not checked: see
        :func:`transform_codes` for arbitrary integers)
    engine : str, one of :data:`ENGINES`
    threads : int or None, worker threads of the compiled engine (None: every core)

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
    count = columns.shape[1]
    loop = _loop(config, engine)
    if loop is not None:
        out = np.empty((3, count), dtype=np.int64)
        flags = np.empty(count, dtype=np.int64)
        if loop.run(list(columns), list(out), flags, threads=threads):
            return out, flags
    program = _program(config)
    flags = np.zeros(count, dtype=np.int64)
    out = np.empty((3, count), dtype=np.int64)
    work = np.empty((program.columns, min(chunk, count)), dtype=np.int64)
    for start in range(0, count, chunk):
        stop = min(start + chunk, count)
        program.run(columns[:, start:stop], out[:, start:stop], flags[start:stop],
                    work[:, :stop - start])
    return out, flags


def transform_codes(a, n, config, *, cull=None, frame=None, chunk=CHUNK, engine="numpy",
                    threads=1):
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
    engine : str, one of :data:`ENGINES`: ``"numpy"``, the NumPy evaluator (the reference);
        ``"compiled"``, the fused loop (:mod:`models.compiled`), bit for bit the same
    threads : int or None, worker threads of the compiled engine (None: every core)

    Returns
    -------
    FixedResult
    """
    a = as_codes(a, "a")
    n = as_codes(n, "n")
    if a.shape != n.shape:
        raise ValueError(f"`a` and `n` must have the same shape, not {a.shape} and {n.shape}")
    return run_vectors([a, n, *extra_columns(len(a), config, cull=cull, frame=frame)], config,
                       chunk=chunk, engine=engine, threads=threads)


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


def run_vectors(vectors, config, *, chunk=CHUNK, engine="numpy", threads=1):
    """The datapath of ``config`` on its input vectors as (m, 3) int64 code arrays of one
    length, in port order (A, N for formula (9); A, T, B, N for the classic baseline), and
    after them any one-bit port as an (m,) column of 0 and 1 (``cull``): chunk by chunk,
    out-of-format codes clipped and flagged :data:`~models.flags.Flag.CLIP` (``engine``,
    ``threads``: as :func:`transform_codes` takes them).

    Returns
    -------
    FixedResult
    """
    count = len(vectors[0])
    loop = _loop(config, engine)
    if loop is not None:
        codes = np.empty((count, 3), dtype=np.int64)
        flags = np.empty(count, dtype=np.int64)
        columns = [v[:, k] for v in vectors if v.ndim == 2 for k in range(3)]
        columns += [v for v in vectors if v.ndim == 1]
        if loop.run(columns, list(codes.T), flags, threads=threads):
            return FixedResult(codes=codes, flags=flags)
    program = _program(config)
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


def transform_floats(vectors, config, *, cull=None, frame=None, engine="numpy"):
    """Float (n, 6) in, like ``tangent-unit model``: encode, run, decode (``cull``: as
    :func:`transform_codes` takes it; ``frame``: float (n, 3) as :func:`encode_frame` takes
    it; ``engine``: one of :data:`ENGINES`).

    Returns
    -------
    out : (n, 3) float64, decoded outputs
    result : FixedResult (``flags`` include :data:`~models.flags.Flag.CLIP` from encoding)
    """
    a, n, clipped = encode_inputs(vectors, config)
    codes = None if frame is None else encode_frame(frame, config)
    result = transform_codes(a, n, config, cull=cull, frame=codes, engine=engine)
    flags = result.flags | np.where(clipped, int(Flag.CLIP), 0)
    result = FixedResult(codes=result.codes, flags=flags)
    return config.out_format.decode(result.codes), result


def code_dtype(config):
    """The integer type of ``config``'s port codes in :func:`transform_narrow`: int16 where
    the input and output formats (and the asset frame's) are at most 16 bits wide (every
    preset but ``wide``), else int32."""
    widths = [config.in_format.width, config.out_format.width]
    if in_asset_frame(config):
        widths.append(config.frame_format.width)
    return np.dtype(np.int16 if max(widths) <= 16 else np.int32)


def _port_columns(columns, config):
    """The unit's input columns from ``columns`` (:func:`transform_narrow`), checked, with
    the default cull and frame columns where they are left out."""
    ports = [node.name for node in datapath(config).inputs]
    base = len(family_of(config).inputs)
    arrays = [np.asarray(c) for c in columns]
    if len(arrays) not in (base, len(ports)):
        count = str(base) if base == len(ports) else f"{base} or {len(ports)}"
        raise ValueError(f"`columns` must hold {count} columns ({', '.join(ports)}), not "
                         f"{len(arrays)}")
    count = len(arrays[0]) if arrays[0].ndim == 1 else -1
    for name, column in zip(ports, arrays):
        if column.shape != (count,):
            raise ValueError(f"`columns` must be (n,) arrays of one length; {name} has shape "
                             f"{column.shape}")
        if not np.issubdtype(column.dtype, np.integer):
            raise ValueError(f"`columns` must hold integer codes; {name} holds {column.dtype}")
    defaults = [int(column[0]) for column in extra_columns(1, config)]
    if len(arrays) == base:
        # Nothing skipped, the identity rotation: columns of one value (no memory).
        return arrays + [np.broadcast_to(np.array(v, dtype=code_dtype(config)), (count,))
                         for v in defaults]
    fmt = getattr(config, "frame_format", None)
    for name, column in zip(ports[base:], arrays[base:]):
        lo, hi = (fmt.min_code, fmt.max_code) if name in ("fc", "fs") else (0, 1)
        if count and (column.min() < lo or column.max() > hi):
            bad = column[(column < lo) | (column > hi)][0]
            what = f"codes of {fmt} ({lo}..{hi})" if name in ("fc", "fs") else "0 or 1"
            raise ValueError(f"`columns` {name} must be {what}, not {int(bad)}")
    return arrays


def _narrow_numpy(arrays, config, out, flags, chunk=CHUNK):
    """:func:`transform_narrow` by the NumPy evaluator: chunk by chunk, as
    :func:`run_vectors` clips and flags the codes outside the input format."""
    program = _program(config)
    clip = len(family_of(config).inputs)
    fmt = config.in_format
    count = len(flags)
    size = max(1, min(chunk, count))
    cols = np.empty((len(arrays), size), dtype=np.int64)
    outs = np.empty((3, size), dtype=np.int64)
    word = np.empty(size, dtype=np.int64)
    work = np.empty((program.columns, size), dtype=np.int64)
    for start in range(0, count, chunk):
        stop = min(start + chunk, count)
        k = stop - start
        c, o, f = cols[:, :k], outs[:, :k], word[:k]
        for j, column in enumerate(arrays):
            c[j] = column[start:stop]
        f[:] = 0
        codes_of = c[:clip]
        if codes_of.min() < fmt.min_code or codes_of.max() > fmt.max_code:
            over = ((codes_of < fmt.min_code) | (codes_of > fmt.max_code)).any(axis=0)
            f[over] |= int(Flag.CLIP)
            np.clip(codes_of, fmt.min_code, fmt.max_code, out=codes_of)
        program.run(c, o, f, work[:, :k])
        out[:, start:stop] = o
        flags[start:stop] = f


def transform_narrow(columns, config, *, out=None, flags=None, engine="compiled", threads=1):
    """The unit on narrow integer columns, the way its ports carry them: no (n, 3) arrays,
    no int64 copies.

    Parameters
    ----------
    columns : sequence of (n,) integer arrays (int16 for every preset but ``wide``:
        :func:`code_dtype`; any strides), the unit's inputs in port order: ax, ay, az, nx,
        ny, nz (ax .. az, tx .. tz, bx .. bz, nx .. nz for the classic baseline), and after
        them ``cull`` (0 or 1) for a unit with run-time skip and fc, fs, fw for a unit in
        the asset's frame (left out: nothing skipped, the identity rotation). A, N codes
        outside ``config.in_format`` are clipped and flagged CLIP, as
        :func:`transform_codes` does.
    config : Config
    out : (3, n) array of :func:`code_dtype`, written (None: a new one)
    flags : (n,) uint8 array, written (None: a new one)
    engine : str, one of :data:`ENGINES` (here ``"compiled"`` by default)
    threads : int or None, worker threads of the compiled engine (None: every core)

    Returns
    -------
    out : (3, n) :func:`code_dtype`, out_x, out_y, out_z
    flags : (n,) uint8, :class:`~models.flags.Flag` bits
    """
    arrays = _port_columns(columns, config)
    count = len(arrays[0])
    dtype = code_dtype(config)
    if out is None:
        out = np.empty((3, count), dtype=dtype)
    elif out.shape != (3, count) or out.dtype != dtype:
        raise ValueError(f"`out` must be a (3, {count}) {dtype} array, not {out.shape} "
                         f"{out.dtype}")
    if flags is None:
        flags = np.empty(count, dtype=np.uint8)
    elif flags.shape != (count,) or flags.dtype != np.uint8:
        raise ValueError(f"`flags` must be a ({count},) uint8 array, not {flags.shape} "
                         f"{flags.dtype}")
    loop = _loop(config, engine)
    if loop is None or not loop.run(arrays, list(out), flags, threads=threads):
        _narrow_numpy(arrays, config, out, flags)
    return out, flags


def transform_stream(chunks, config, *, engine="compiled", threads=1):
    """Run the unit on a stream of chunks in bounded memory (1e8 vectors in two buffers).

    Parameters
    ----------
    chunks : iterable, each item the ``columns`` of one :func:`transform_narrow` call (a
        sequence of (k,) columns, or a (ports, k) array), of any length k
    config, engine, threads : as :func:`transform_narrow` takes them

    Yields
    ------
    out : (3, k) :func:`code_dtype`
    flags : (k,) uint8
        Views of two buffers reused from chunk to chunk (grown to the longest chunk): valid
        until the next chunk is asked for; copy what is kept.
    """
    out = flags = None
    for columns in chunks:
        count = len(columns[0])
        if out is None or out.shape[1] < count:
            out = np.empty((3, count), dtype=code_dtype(config))
            flags = np.empty(count, dtype=np.uint8)
        view = out[:, :count]
        transform_narrow(columns, config, out=view, flags=flags[:count], engine=engine,
                         threads=threads)
        yield view, flags[:count]
