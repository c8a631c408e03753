"""Operation counts per vector: from the datapath graph, checked by an instrumented run.

The count of a configuration is its graph's (:meth:`models.graph.Graph.op_count`). The
model's own compiled chunk function (the code that :func:`~models.fixed_model.transform_codes`
runs) and the classic transform (:func:`models.classic.classic_transform`) are also run on
arrays of :class:`CountedArray`, an ``ndarray`` subclass that records every NumPy ufunc and
array function called on it (``__array_ufunc__``, ``__array_function__``), with its element
count and the function that issued it, and then computes as usual: the model's counts must
be the graph's.

What counts as what:

- a multiplication is an elementwise ``multiply``; an addition is an elementwise ``add`` or
  ``subtract`` of the datapath, and the rounding adder of a ``"nearest"`` rounding (the half
  ulp added before the shift: an ``add`` of a constant) is an addition too;
- shifts by constants are free wiring (``right_shift``, ``left_shift``);
- a ROM read is a ``take`` from the ROM;
- the ROM index (|Ny| and, for a segmented index, the leading-one position and mantissa
  of 1 - |Ny|) is reported apart, as is the saturation logic (the model checks a whole chunk
  with min/max reductions; the hardware compares each value's top bits);
- the classic transform's ``sqrt`` and ``divide`` are its square root and division.
"""

import sys

import numpy as np

from . import fixed_model
from .datapaths import datapath
from .evaluate import compile_graph
from .flags import in_asset_frame
from .reference import implicit_frame, normalize, random_frames, random_unit_pairs
from .classic import classic_transform

__all__ = ["CountedArray", "OpCounter", "count_model_ops", "count_classic_ops"]

#: The classic transform counted here must equal models.reference.tbn_transform to this.
CLASSIC_MATCH = 1e-12

_ADD = ("add", "subtract")
_SHIFT = ("left_shift", "right_shift")


class OpCounter:
    """A log of (operation, model function, elements) for one instrumented run."""

    def __init__(self):
        self.calls = []
        self.constant = []      # per call: an operand was a Python or NumPy scalar

    def record(self, op, method, site, elements, constant=False):
        self.calls.append((op, method, site, int(elements)))
        self.constant.append(bool(constant))

    def wrap(self, array):
        """``array`` as a :class:`CountedArray` that reports to this counter."""
        out = np.asarray(array).view(CountedArray)
        out._counter = self
        return out


def _site():
    """The model function that issued the call being intercepted (NumPy's own frames, such
    as the ``_amin`` behind ``ndarray.min``, are skipped)."""
    frame = sys._getframe(2)
    while frame is not None and frame.f_globals.get("__name__", "").startswith("numpy"):
        frame = frame.f_back
    return frame.f_code.co_name if frame is not None else "?"


def _plain(x):
    if isinstance(x, CountedArray):
        return x.view(np.ndarray)
    if isinstance(x, (list, tuple)):
        return type(x)(_plain(v) for v in x)
    return x


def _counter_of(values):
    for v in values:
        if isinstance(v, CountedArray) and v._counter is not None:
            return v._counter
        if isinstance(v, (list, tuple)):
            found = _counter_of(v)
            if found is not None:
                return found
    return None


def _elements(values):
    sizes = [v.size for v in values if isinstance(v, np.ndarray)]
    for v in values:
        if isinstance(v, (list, tuple)):
            sizes.append(_elements(v))
    return max(sizes, default=1)


class CountedArray(np.ndarray):
    """An ``ndarray`` that reports each ufunc and array function called on it to its
    :class:`OpCounter`; results stay counted."""

    _counter = None

    def __array_finalize__(self, obj):
        self._counter = getattr(obj, "_counter", None)

    def _rewrap(self, result, counter):
        if isinstance(result, tuple):
            return tuple(self._rewrap(r, counter) for r in result)
        if isinstance(result, np.ndarray) and not isinstance(result, CountedArray):
            result = result.view(CountedArray)
            result._counter = counter
        return result

    def __array_ufunc__(self, ufunc, method, *inputs, out=None, **kwargs):
        counter = _counter_of(inputs + (out or ()))
        site = _site()
        if counter is not None:
            constant = any(isinstance(x, (int, np.integer)) for x in inputs)
            counter.record(ufunc.__name__, method, site, _elements(inputs), constant)
        if out is not None:
            kwargs["out"] = tuple(_plain(o) for o in out)
        result = getattr(ufunc, method)(*_plain(inputs), **kwargs)
        if out is not None:
            return out[0] if len(out) == 1 else out
        return self._rewrap(result, counter)

    def __array_function__(self, func, types, args, kwargs):
        counter = _counter_of(args) or _counter_of(tuple(kwargs.values()))
        site = _site()
        if counter is not None:
            # take(table, indices): one read per index, whatever the table's size.
            counted = args[1:2] if func.__name__ == "take" else args
            counter.record(func.__name__, "function", site, _elements(counted))
        out = kwargs.get("out")
        plain_kwargs = {k: _plain(v) for k, v in kwargs.items()}
        result = func(*_plain(args), **plain_kwargs)
        if isinstance(out, CountedArray):
            return out
        return self._rewrap(result, counter)


def _per_vector(counter, count, keep):
    total, detail = {}, {}
    for (op, method, site, elements), constant in zip(counter.calls, counter.constant):
        name = keep(op, method, site, constant)
        if name is not None:
            total[name] = total.get(name, 0) + elements / count
            key = f"{site}: {op}" + ("" if method in ("__call__", "function") else f".{method}")
            detail[key] = detail.get(key, 0) + elements / count
    return total, detail


def _classify_model(op, method, site, constant):
    if op == "take":
        return "rom_reads"
    # The ROM index: the table module's rom_address and its key's address (models.families).
    if site in ("rom_address", "address", "segmented_address") or op == "absolute":
        return "index"
    if method == "reduce" or op in ("clip", "less", "greater", "bitwise_or"):
        return "saturation_checks"
    if op in _SHIFT:
        return "shifts"
    if op == "multiply":
        return "multiplications"
    if op in _ADD:
        return "rounding_additions" if constant else "additions"
    return "other"


def _unit_pairs(count, seed):
    a, n = random_unit_pairs(count, seed=seed)
    n[:, 1] = np.clip(n[:, 1], -0.99, 0.99)          # keep clear of the pole branch
    return a, normalize(n)


def count_model_ops(config, *, count=256, seed=0):
    """Operations per vector of the bit-exact model for ``config``, counted on ``count``
    random unit vector pairs.

    Returns
    -------
    ops : dict with ``multiplications``, ``additions`` (rounding adders included),
        ``rounding_additions``, ``rom_reads``, ``shifts`` (free wiring), ``index``
        (operations of the ROM index), ``saturation_checks`` (per-chunk reductions, per
        vector), ``other``, all per vector and measured on the instrumented run, ``detail``
        (per vector, by function and operation), ``graph`` (the graph's own count,
        :meth:`models.graph.Graph.op_count`) and ``matches_model`` (the instrumented run gave
        the model's codes, and the graph's multiplications, additions and ROM reads)
    """
    if isinstance(count, bool) or not isinstance(count, int) or count < 1:
        raise ValueError(f"`count` must be a positive integer, not {count!r}")
    a, n = _unit_pairs(count, seed)
    a_codes, n_codes = config.in_format.encode(a)[0], config.in_format.encode(n)[0]
    program = compile_graph(datapath(config))
    counter = OpCounter()
    # The ports beyond A and N: nothing culled, and for a unit in the asset's frame random
    # angles and handedness signs.
    frame = None
    if in_asset_frame(config):
        frame = fixed_model.encode_frame(random_frames(count, seed=seed + 1), config)
    extra = fixed_model.extra_columns(count, config, frame=frame)
    columns = [counter.wrap(np.ascontiguousarray(col)) for col in
               [*np.concatenate([a_codes, n_codes], axis=1).T, *extra]]
    outs = [counter.wrap(np.empty(count, dtype=np.int64)) for _ in range(3)]
    work = [counter.wrap(np.empty(count, dtype=np.int64)) for _ in range(program.columns)]
    flags = np.zeros(count, dtype=np.int64)
    program.run(columns, outs, flags, work)
    ops = dict.fromkeys(("multiplications", "additions", "rounding_additions", "rom_reads",
                         "shifts", "index", "saturation_checks", "other"), 0.0)
    total, detail = _per_vector(counter, count, _classify_model)
    ops.update(total)
    ops["additions"] += ops["rounding_additions"]
    ops["detail"] = detail
    graph = datapath(config).op_count()
    ops["graph"] = graph
    expected = fixed_model.transform_codes(a_codes, n_codes, config, frame=frame)
    got = np.stack([o.view(np.ndarray) for o in outs], axis=1)
    ops["matches_model"] = bool(
        np.array_equal(got, expected.codes) and np.array_equal(flags, expected.flags)
        and all(ops[k] == graph[k] for k in ("multiplications", "additions",
                                             "rounding_additions", "rom_reads")))
    return ops


def _classify_classic(op, method, site, constant):
    names = {"multiply": "multiplications", "add": "additions", "subtract": "additions",
             "sqrt": "square_roots", "divide": "divisions"}
    if op == "stack":
        return None                                 # wiring: the three outputs side by side
    if method == "__call__" and op in names:
        part = "transform" if site == "_dot" else "normalization"
        return f"{part}.{names[op]}"
    return "other"


def count_classic_ops(*, count=256, seed=0):
    """Operations per vector of the classic T, B, N transform with normalization
    (:func:`models.classic.classic_transform`), counted on ``count`` random pairs.

    Returns
    -------
    ops : dict, per vector: ``transform`` (``multiplications``, ``additions``: the T, B, N
        rows), ``normalization`` (``multiplications``, ``additions``, ``square_roots``,
        ``divisions``), ``other``, ``detail`` and ``matches_reference`` (the result is
        :func:`models.reference.tbn_transform`'s)
    """
    if isinstance(count, bool) or not isinstance(count, int) or count < 1:
        raise ValueError(f"`count` must be a positive integer, not {count!r}")
    a, n = _unit_pairs(count, seed)
    t, b = implicit_frame(n)
    counter = OpCounter()
    out = classic_transform(*(counter.wrap(v) for v in (a, t, b, n)))
    total, detail = _per_vector(counter, count, _classify_classic)
    ops = {part: {name: total.get(f"{part}.{name}", 0.0) for name in names}
           for part, names in (("transform", ("multiplications", "additions")),
                               ("normalization", ("multiplications", "additions",
                                                  "square_roots", "divisions")))}
    ops["other"] = total.get("other", 0.0)
    ops["detail"] = detail
    from .reference import tbn_transform
    ops["matches_reference"] = bool(np.allclose(out.view(np.ndarray), tbn_transform(a, t, b, n),
                                                rtol=0, atol=CLASSIC_MATCH))
    return ops
