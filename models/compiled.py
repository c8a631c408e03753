"""The bit-exact model as one fused loop: a datapath graph compiled to one scalar loop.

The NumPy evaluator (:mod:`models.evaluate`) runs a graph as some 40 to 100 passes over a
chunk's columns; here the same graph, in the same node order, becomes the source of ONE
loop ``for i in range(start, stop):`` whose body is every node's scalar form
(:meth:`models.ops.Operation.emit_scalar`) on int64 scalars, compiled with numba
(``njit(nogil=True)``: a thread split over blocks of the vectors runs on every core). Each
vector's inputs are read once and its outputs and flags written once, so the loop runs
near the memory bound of the unit's own I/O.

The loop is checked bit for bit against the NumPy evaluator (the reference) on every
preset and family (``tests/models/test_compiled.py``). Where numba cannot be imported (or
cannot compile the loop) :func:`loop_for` says so in one line on stderr, once, and returns
None: the callers (:mod:`models.fixed_model`) run the NumPy evaluator instead.
"""

import os
import sys
from concurrent.futures import ThreadPoolExecutor

import numpy as np

from .datapaths import datapath
from .families import family_of
from .flags import Flag
from .ops import OPERATIONS

__all__ = ["LoopProgram", "loop_for", "loop_source", "key_table", "numba_version", "io_pass",
           "FALLBACK_LINE", "THREADS"]

#: The line said (once, on stderr) where numba is missing: what runs instead.
FALLBACK_LINE = ("tangent-unit: numba is not installed: the compiled model runs as the "
                 "NumPy evaluator (bit for bit the same, about 10 times slower)")

#: The largest table the loop reads as a constant: numba freezes a global array of up to
#: 10**6 bytes into the compiled code (a larger one is read through a pointer that a store
#: may alias, and the loop does not vectorize).
TABLE_BYTES = 10 ** 6

#: The largest key table :func:`key_table` makes (entries).
MAX_KEY_TABLE = 1 << 20

#: Worker threads of a run with ``threads=None``: the machine's cores.
THREADS = None

_said = set()


def _say(line):
    """``line`` on stderr, once a process."""
    if line not in _said:
        _said.add(line)
        print(line, file=sys.stderr)


def numba_version():
    """numba's version, or None where it cannot be imported."""
    try:
        import numba
    except ImportError:
        return None
    return numba.__version__


def key_table(graph, node):
    """The table a ``rom_index`` node's scalar form reads: ``(shift, base, table, magnitude)``,
    where ``table[(k >> shift) - base]`` is ``address << 1 | pole`` of the key (the family's
    :meth:`~models.families.DatapathFamily.rom_address`, which reads only ``key >> shift``:
    its :meth:`~models.families.DatapathFamily.rom_key_shift`) for every key code the
    graph's range allows, ``k`` the key or, where ``magnitude`` (the words of every key and
    of its negation are the same, checked on each: |Ny|'s index), its absolute value (half
    the table; numba freezes a table of up to 1 MB into the loop, where no store aliases
    it); int16 where the words fit, else int32.

    Raises
    ------
    ValueError
        The key's range needs more than :data:`MAX_KEY_TABLE` entries.
    """
    config = node.params["config"]
    family = family_of(config)
    shift = family.rom_key_shift(config)
    key = graph.values[node.inputs[0]]
    base, top = key.lo >> shift, key.hi >> shift
    if top - base + 1 > MAX_KEY_TABLE:
        raise ValueError(f"node {node.name!r} of {graph.name}: the key's table would have "
                         f"{top - base + 1} entries; at most {MAX_KEY_TABLE} are supported")
    keys = np.arange(base, top + 1, dtype=np.int64) << shift
    address, pole = family.rom_address(keys.copy(), config)
    words = (address.astype(np.int64) << 1) | (0 if pole is None else pole.astype(np.int64))
    magnitude = False
    if shift == 0 and base < 0 < top:
        # A table on |key| where it is the same: the words of -lo .. -1 equal those of
        # 1 .. |lo| (found by the family's index on |lo|, which may be past hi).
        side = np.arange(0, max(-base, top) + 1, dtype=np.int64)
        s_address, s_pole = family.rom_address(side.copy(), config)
        s_words = (s_address.astype(np.int64) << 1) | \
            (0 if s_pole is None else s_pole.astype(np.int64))
        if np.array_equal(s_words[np.abs(keys)], words):
            magnitude, base, words = True, 0, s_words
    narrow = np.int16 if words.max() < 1 << 15 else np.int32
    return shift, base, words.astype(narrow), magnitude


def loop_source(graph, *, clip=0, clip_range=(0, 0)):
    """The Python source of ``graph``'s fused loop and the arrays it reads.

    Parameters
    ----------
    graph : Graph
    clip : int, the leading inputs (A and N, or A, T, B, N) clipped to ``clip_range`` before
        the datapath, flagged :data:`~models.flags.Flag.CLIP` (what
        :func:`models.fixed_model.run_vectors` does to codes outside the input format)
    clip_range : (int, int), the input format's lowest and highest code

    Returns
    -------
    source : str, ``def loop(c0, .., o0, o1, o2, flags)``: the inputs in port order, the
        three outputs and the flags word written for every ``i < len(flags)``
    tables : dict, name -> array, the tables the loop reads as globals (numba freezes them
        into the compiled code: constants that no store can alias, so the loop vectorizes)

    Every value is computed in int64 (numba's integer arithmetic) and, where the graph's
    range of it fits 32 bits, kept as int32 (``np.int32(...)``, exact: the value fits), so
    that the compiler may run its operations 16 lanes wide.
    """
    var = {value: f"v{k}" for k, value in enumerate(graph.values)}
    consts = {"key_table": key_table, "table_bytes": TABLE_BYTES}
    inputs = graph.inputs
    body = []
    names = [var[node.outputs[0]] for node in inputs]
    for k, name in enumerate(names):
        body.append(f"{name}_in = np.int64(c{k}[i])")
    if clip:
        lo, hi = clip_range
        body.append("clip = " + " | ".join(f"int({v}_in < {lo}) | int({v}_in > {hi})"
                                           for v in names[:clip]))
        body += [f"{v} = {_narrow(f'min(max({v}_in, {lo}), {hi})', lo, hi)}"
                 for v in names[:clip]]
    body += [f"{v} = {v}_in" for v in names[clip:]]
    for node in graph.nodes:
        if node.op in ("input", "output"):
            continue
        made = {var[value]: graph.values[value] for value in node.outputs}
        for line in OPERATIONS[node.op].emit_scalar(graph, node, var, consts):
            target, eq, expr = line.partition(" = ")
            if eq and target in made:
                value = made.pop(target)
                line = f"{target} = {_narrow(expr, value.lo, value.hi)}"
            body.append(line)
        if made:
            raise ValueError(f"node {node.name!r} of {graph.name}: its scalar form does not "
                             f"make {', '.join(made)} once")
    out = graph.output
    for j, value in enumerate(out.params["values"]):
        body.append(f"o{j}[i] = {var[value]}")
    word = var[out.params["flags"]]
    body.append(f"flags[i] = {word} | (clip * {int(Flag.CLIP)})" if clip else
                f"flags[i] = {word}")
    tables = {name: array for name, array in consts.items() if isinstance(array, np.ndarray)}
    head = ("def loop(" + ", ".join([*(f"c{k}" for k in range(len(inputs))), "o0", "o1", "o2",
                                     "flags"]) + "):")
    lines = [head, "    for i in range(len(flags)):", *("        " + b for b in body)]
    return "\n".join(lines) + "\n", tables


def _io_source(inputs):
    """The loop of :func:`io_pass` for ``inputs`` columns: each read once, the three
    outputs and the flags written once (each output reads a third of the inputs)."""
    terms = [[f"c{k}[i]" for k in range(j, inputs, 3)] for j in range(3)]
    body = [f"o{j}[i] = " + " ^ ".join(t) for j, t in enumerate(terms)]
    body.append("flags[i] = c0[i] & 7")
    head = "def loop(" + ", ".join([*(f"c{k}" for k in range(inputs)), "o0", "o1", "o2",
                                     "flags"]) + "):"
    return "\n".join([head, "    for i in range(len(flags)):",
                      *("        " + b for b in body)]) + "\n"


class _Loop:
    """A loop's source run by numba (or as Python), on one thread or on blocks."""

    def __init__(self, source, name, scope, *, jit=True):
        scope = {"np": np, **scope}
        exec(compile(source, name, "exec"), scope)
        self.python = scope["loop"]
        if jit:
            import numba
            self.kernel = numba.njit(cache=False, nogil=True)(self.python)
        else:
            self.kernel = self.python

    def run(self, args, threads, call):
        """``call(args)`` on each of ``threads`` contiguous blocks of the vectors (the last
        argument's length), each in calls of at most :data:`BLOCK` vectors."""
        count = len(args[-1])
        threads = _threads(threads, count)
        if threads == 1:
            return _blocks(call, args, 0, count)
        edges = [count * k // threads for k in range(threads + 1)]
        # A run on no vectors compiles the loop for these argument types first: the blocks
        # then run beside each other, each without the GIL.
        if not call([x[:0] for x in args]):
            return False
        pool = _pool(threads - 1)
        rest = [pool.submit(_blocks, call, args, edges[k], edges[k + 1])
                for k in range(1, threads)]
        ok = _blocks(call, args, edges[0], edges[1])
        return all([ok, *(job.result() for job in rest)])


#: The most vectors of one call of a compiled loop: measured, the vectorized loop of
#: ``floor`` ran at a third of its speed on one call of more than about 2,000,000 (the
#: others lose nothing in calls of this size).
BLOCK = 1 << 20


def _blocks(call, args, start, stop):
    """``call`` on ``args[start:stop]`` in blocks of at most :data:`BLOCK` vectors."""
    if start == 0 and stop - start <= BLOCK and stop == len(args[-1]):
        return call(args)
    for low in range(start, stop, BLOCK):
        high = min(low + BLOCK, stop)
        if not call([x[low:high] for x in args]):
            return False
    return True


_pools = {}


def _pool(workers):
    """A thread pool of ``workers`` threads, kept for the process."""
    if workers not in _pools:
        _pools[workers] = ThreadPoolExecutor(workers, thread_name_prefix="fused-loop")
    return _pools[workers]


def io_pass(columns, outs, flags, *, threads=1):
    """The memory bound of the unit's I/O: one pass that reads every input column once and
    writes the three outputs and the flags once, with no arithmetic to speak of (numba;
    NumPy's exclusive-or passes where numba is missing). The arguments are those of
    :meth:`LoopProgram.run`."""
    if numba_version() is None:
        for j, out in enumerate(outs):
            np.copyto(out, columns[j], casting="unsafe")
            for column in columns[j + 3::3]:
                np.bitwise_xor(out, column, out=out, casting="unsafe")
        np.bitwise_and(columns[0], 7, out=flags, casting="unsafe")
        return
    key = len(columns)
    if key not in _io_loops:
        _io_loops[key] = _Loop(_io_source(key), f"<io pass {key}>", {})
    loop = _io_loops[key]
    loop.run((*columns, *outs, flags), threads, lambda args: loop.kernel(*args) or True)


_io_loops = {}


def _narrow(expr, lo, hi):
    """``expr`` kept as int32 where its range ``lo .. hi`` fits."""
    return f"np.int32({expr})" if -(1 << 31) <= lo and hi < 1 << 31 else expr


class LoopProgram:
    """A graph's fused loop, compiled with numba on its first run of each argument type.

    Parameters
    ----------
    config : Config or ClassicConfig, whose datapath (:func:`models.datapaths.datapath`)
        is compiled
    jit : bool, compile with numba (False: the loop runs as plain Python, for checks)

    Attributes
    ----------
    source : str, the loop's Python source (:func:`loop_source`)
    python : function, the loop as plain Python
    failed : str or None, why numba could not compile the loop (it then runs nothing)
    """

    def __init__(self, config, *, jit=True):
        self.config = config
        graph = datapath(config)
        self.inputs = len(graph.inputs)
        fmt = config.in_format
        self.source, tables = loop_source(graph, clip=len(family_of(config).inputs),
                                          clip_range=(fmt.min_code, fmt.max_code))
        self._loop = _Loop(self.source, f"<fused loop {graph.name}>", tables, jit=jit)
        self.python = self._loop.python
        self._kernel = self._loop.kernel
        self.failed = None

    def run(self, columns, outs, flags, *, threads=1):
        """Run the loop on every vector.

        Parameters
        ----------
        columns : sequence of (n,) integer arrays, the inputs in port order (any strides)
        outs : three (n,) integer arrays, written: x, y, z
        flags : (n,) integer array, written: the flags word (CLIP included)
        threads : int or None, worker threads, each a contiguous block (None: the cores)

        Returns
        -------
        bool
            False where numba could not compile the loop (said once on stderr; nothing was
            written): run the NumPy evaluator instead.
        """
        if self.failed is not None:
            return False
        return self._loop.run((*columns, *outs, flags), threads, self._call)

    def _call(self, args):
        try:
            self._kernel(*args)
        except Exception as error:
            if not _is_compile_error(error):
                raise
            self.failed = str(error).strip().splitlines()[0] if str(error).strip() else \
                type(error).__name__
            _say(f"tangent-unit: numba cannot compile the fused loop of "
                 f"{self.config.name!r} ({self.failed}): the NumPy evaluator runs instead")
            return False
        return True


def _is_compile_error(error):
    try:
        from numba.core.errors import NumbaError
    except ImportError:
        return False
    return isinstance(error, NumbaError)


def _threads(threads, count):
    """Worker threads for ``count`` vectors: at least 1, at most one per 4096 vectors."""
    if threads is None:
        threads = THREADS or os.cpu_count() or 1
    if not isinstance(threads, int) or isinstance(threads, bool) or threads < 1:
        raise ValueError(f"`threads` must be a positive integer or None, not {threads!r}")
    return max(1, min(threads, count // 4096))


_programs = {}


def loop_for(config):
    """The :class:`LoopProgram` of ``config`` (cached), or None where numba cannot be
    imported (:data:`FALLBACK_LINE` said once on stderr)."""
    program = _programs.get(config)
    if program is None:
        try:
            import numba    # noqa: F401
        except ImportError:
            _say(FALLBACK_LINE)
            return None
        program = _programs[config] = LoopProgram(config)
    return program
