"""The graph's operations in one table: each :class:`Operation` says how many inputs it
takes, its range rule (:meth:`~Operation.infer`: the binary point and exact code range of
each output, by interval arithmetic), its bit-exact model code (:meth:`~Operation.emit`:
the NumPy lines :mod:`models.evaluate` compiles), its scalar form
(:meth:`~Operation.emit_scalar`: the lines of one element of the fused loop
:mod:`models.compiled` compiles), its share of the operation count
(:meth:`~Operation.count`), whether hardware makes it combinational, the operand columns the
model may reuse for its result, and the RTL builder's method that makes it
(``TangentUnit._op_<name>``, :attr:`~Operation.rtl`). A new operation is one entry of
:data:`OPERATIONS` (and its RTL method); :mod:`models.graph` documents what each means.
"""

import numpy as np

from tangent_unit.registry import Registry

__all__ = ["Operation", "OPERATIONS", "GraphError", "shifted", "one_bit_clear"]


class GraphError(ValueError):
    """A graph that cannot be built or run; the message names the node."""


#: A one-bit output: binary point 0, codes 0..1.
_BIT = (0, 0, 1, (0, 1))


def _need(graph, node, v, count):
    if len(v) != count:
        raise GraphError(f"node {node.name!r} of {graph.name}: {node.op} takes {count} "
                         f"inputs, not {len(v)}")


def _same_point(graph, node, values):
    fracs = sorted({x.frac for x in values})
    if len(fracs) > 1:
        raise GraphError(f"node {node.name!r} of {graph.name} combines values with "
                         f"{' and '.join(map(str, fracs))} fraction bits; align them "
                         f"with a shift first")


def shifted(x, shift, rounding):
    """``x`` with ``shift`` fraction bits dropped (``rounding``) or, negative, appended."""
    if shift <= 0:
        return x << -shift
    if rounding == "nearest":
        x += 1 << (shift - 1)
    return x >> shift


def one_bit_clear(graph, node):
    """A ``clear`` of a one-bit value (a flag): a boolean array, like ``is_negative``'s."""
    if node.op != "clear":
        return False
    x = graph.values[node.inputs[1]]
    return 0 <= x.lo and x.hi <= 1


def _times(count, step):
    """``count * step`` for a shift amount: wiring where ``step`` is a power of two (the
    instrumented operation count sees no multiplication)."""
    if step & (step - 1) == 0:
        return count if step == 1 else f"np.left_shift({count}, {step.bit_length() - 1})"
    return f"{count} * {step}"


class Operation:
    """One graph operation (the defaults: sequential, no column reuse, not counted)."""

    name = None
    combinational = False
    reuse = ()

    @property
    def rtl(self):
        """The name of the RTL builder's method that makes it."""
        return f"_op_{self.name}"

    def infer(self, graph, node, v):
        """``[(frac, lo, hi, (inner_lo, inner_hi)), ...]`` of each output; ``v`` the input
        :class:`~models.graph.Value` s. Raises GraphError naming the node."""
        raise NotImplementedError

    def emit(self, graph, node, var, buffer, consts):
        """The model's Python lines: ``var`` maps value names to variables, ``buffer`` is
        the variable of the column the result goes to, ``consts`` collects constants."""
        args = [var[x] for x in node.inputs]
        out = [var[x] for x in node.outputs]
        return self.code(graph, node, node.params, args, out, out[0] if out else None, buffer,
                         consts)

    def code(self, graph, node, p, args, out, r, o, consts):
        """:meth:`emit`'s lines, given the node's parameters ``p``, the variables of its
        inputs (``args``) and outputs (``out``, the first ``r``), the result column ``o``."""
        raise ValueError(f"node {node.name!r}: the evaluator cannot run a {node.op}")

    def emit_scalar(self, graph, node, var, consts):
        """The compiled model's lines for one element (:mod:`models.compiled`): ``var`` maps
        value names to the loop's int64 scalars (a one-bit value is 0 or 1), ``consts``
        collects the arrays the loop reads (by name) and holds ``key_table``, the builder of
        a key's address table. The same arithmetic as :meth:`emit`, bit for bit."""
        args = [var[x] for x in node.inputs]
        out = [var[x] for x in node.outputs]
        return self.scalar(graph, node, node.params, args, out, consts)

    def scalar(self, graph, node, p, args, out, consts):
        """:meth:`emit_scalar`'s lines, given the node's parameters ``p`` and the scalars of
        its inputs (``args``) and outputs (``out``)."""
        raise ValueError(f"node {node.name!r}: the compiled model cannot run a {node.op}")

    def count(self, node, count):
        """Add the node's operations to ``count`` (:meth:`models.graph.Graph.op_count`)."""


class _Input(Operation):
    """The port ``params["port"]`` (by default the node's name) of ``params["format"]``."""

    name = "input"

    def infer(self, graph, node, v):
        p = node.params
        fmt = p["format"]
        return [(fmt.frac_bits, fmt.min_code, fmt.max_code, (fmt.min_code, fmt.max_code))]


class _Mul(Operation):
    """The exact product of two values (``params["square"]``: the same value twice)."""

    name = "mul"
    reuse = (0, 1)

    def infer(self, graph, node, v):
        p = node.params
        _need(graph, node, v, 2)
        a, b = v
        corners = [x * y for x in (a.lo, a.hi) for y in (b.lo, b.hi)]
        lo = min(corners)
        if p.get("square"):
            # A value times itself is never negative.
            lo = 0 if a.lo <= 0 <= a.hi else min(a.lo * a.lo, a.hi * a.hi)
        return [(a.frac + b.frac, lo, max(corners), (lo, max(corners)))]

    def code(self, graph, node, p, args, out, r, o, consts):
        return [f"{r} = np.multiply({args[0]}, {args[1]}, out={o})"]

    def scalar(self, graph, node, p, args, out, consts):
        return [f"{out[0]} = {args[0]} * {args[1]}"]

    def count(self, node, count):
        count["multiplications"] += 1


class _Add(Operation):
    """The exact signed sum of its inputs (``params["signs"]``), plus ``params["offset"]``."""

    name = "add"
    combinational = True
    reuse = (0,)

    def infer(self, graph, node, v):
        p = node.params
        signs = p["signs"]
        if len(signs) != len(v) or len(v) < 2:
            raise GraphError(f"node {node.name!r} of {graph.name}: {len(signs)} signs for "
                             f"{len(v)} inputs")
        _same_point(graph, node, v)
        offset = p.get("offset", 0)
        lo = sum(x.lo if s > 0 else -x.hi for s, x in zip(signs, v)) + offset
        hi = sum(x.hi if s > 0 else -x.lo for s, x in zip(signs, v)) + offset
        return [(p.get("frac", v[0].frac), lo, hi, (lo, hi))]

    def code(self, graph, node, p, args, out, r, o, consts):
        signs = p["signs"]
        lines, first = [], args[0]
        if signs[0] < 0:
            lines.append(f"np.negative({first}, out={o})")
            first = o
        for k, (sign, term) in enumerate(zip(signs[1:], args[1:])):
            fn = "np.add" if sign > 0 else "np.subtract"
            lines.append(f"{fn}({first if k == 0 else o}, {term}, out={o})")
        if p.get("offset", 0):
            lines.append(f"np.add({o}, {int(p['offset'])}, out={o})")
        return lines + [f"{r} = {o}"]

    def scalar(self, graph, node, p, args, out, consts):
        terms = [("-" if sign < 0 else "+") + f" {term}" for sign, term in zip(p["signs"], args)]
        if p.get("offset", 0):
            terms.append(f"+ {int(p['offset'])}")
        text = " ".join(terms)
        return [f"{out[0]} = " + (text[2:] if text.startswith("+ ") else "-" + text[2:])]

    def count(self, node, count):
        count["additions"] += len(node.inputs) - 1
        # An offset is a constant added, as a rounding adder's half ulp is.
        count["rounding_additions"] += bool(node.params.get("offset"))


class _Shift(Operation):
    """Drop ``params["shift"]`` fraction bits with ``params["rounding"]``."""

    name = "shift"
    combinational = True
    reuse = (0,)

    def infer(self, graph, node, v):
        p = node.params
        _need(graph, node, v, 1)
        (x,), k, rounding = v, p["shift"], p["rounding"]
        inner = (x.lo, x.hi)
        if k > 0 and rounding == "nearest":
            inner = (x.lo + (1 << (k - 1)), x.hi + (1 << (k - 1)))
        return [(x.frac - k, shifted(x.lo, k, rounding), shifted(x.hi, k, rounding),
                 inner)]

    def code(self, graph, node, p, args, out, r, o, consts):
        k, rounding = p["shift"], p["rounding"]
        if k < 0:
            return [f"{r} = np.left_shift({args[0]}, {-k}, out={o})"]
        if k == 0:
            return ([] if args[0] == o else [f"np.copyto({o}, {args[0]})"]) + [f"{r} = {o}"]
        if rounding == "nearest":
            return [f"np.add({args[0]}, {1 << (k - 1)}, out={o})",
                    f"{r} = np.right_shift({o}, {k}, out={o})"]
        return [f"{r} = np.right_shift({args[0]}, {k}, out={o})"]

    def scalar(self, graph, node, p, args, out, consts):
        k, x = p["shift"], args[0]
        if k <= 0:
            return [f"{out[0]} = {x}" + (f" << {-k}" if k else "")]
        half = f" + {1 << (k - 1)}" if p["rounding"] == "nearest" else ""
        return [f"{out[0]} = ({x}{half}) >> {k}"]

    def count(self, node, count):
        count["shifts"] += 1
        if node.params["shift"] > 0 and node.params["rounding"] == "nearest":
            count["rounding_additions"] += 1


class _Saturate(Operation):
    """Clip to ``params["format"]``; the second output is the flag that it clipped."""

    name = "saturate"
    combinational = True
    reuse = (0,)

    def infer(self, graph, node, v):
        p = node.params
        _need(graph, node, v, 1)
        (x,), fmt = v, p["format"]
        if x.frac != fmt.frac_bits:
            raise GraphError(f"node {node.name!r} of {graph.name} saturates a value with "
                             f"{x.frac} fraction bits to {fmt}")
        lo = min(max(x.lo, fmt.min_code), fmt.max_code)
        hi = max(min(x.hi, fmt.max_code), fmt.min_code)
        return [(x.frac, lo, hi, (x.lo, x.hi)), _BIT]

    def code(self, graph, node, p, args, out, r, o, consts):
        fmt = p["format"]
        lo, hi = fmt.min_code, fmt.max_code
        src = graph.values[node.inputs[0]]
        lines = [] if args[0] == o else [f"np.copyto({o}, {args[0]})"]
        lines.append(f"{r} = {o}")
        if lo <= src.lo and src.hi <= hi:
            return lines + [f"{out[1]} = None"]
        return lines + [f"if {o}.min() < {lo} or {o}.max() > {hi}:",
                        f"    {out[1]} = ({o} < {lo}) | ({o} > {hi})",
                        f"    np.clip({o}, {lo}, {hi}, out={o})",
                        "else:",
                        f"    {out[1]} = None"]

    def count(self, node, count):
        count["saturations"] += 1

    def scalar(self, graph, node, p, args, out, consts):
        fmt, src, x = p["format"], graph.values[node.inputs[0]], args[0]
        if src.lo >= fmt.min_code and src.hi <= fmt.max_code:
            return [f"{out[0]} = {x}", f"{out[1]} = 0"]
        lo, hi = fmt.min_code, fmt.max_code
        return [f"{out[1]} = int({x} < {lo}) | int({x} > {hi})",
                f"{out[0]} = min(max({x}, {lo}), {hi})"]


class _Negate(Operation):
    """The exact negation."""

    name = "negate"
    combinational = True
    reuse = (0,)

    def infer(self, graph, node, v):
        _need(graph, node, v, 1)
        return [(v[0].frac, -v[0].hi, -v[0].lo, (-v[0].hi, -v[0].lo))]

    def code(self, graph, node, p, args, out, r, o, consts):
        return [f"{r} = np.negative({args[0]}, out={o})"]

    def scalar(self, graph, node, p, args, out, consts):
        return [f"{out[0]} = -{args[0]}"]


class _IsNegative(Operation):
    """1 where the input is below zero."""

    name = "is_negative"
    combinational = True

    def infer(self, graph, node, v):
        _need(graph, node, v, 1)
        return [_BIT]

    def code(self, graph, node, p, args, out, r, o, consts):
        return [f"{r} = np.less({args[0]}, 0)"]

    def scalar(self, graph, node, p, args, out, consts):
        return [f"{out[0]} = int({args[0]} < 0)"]


class _RomIndex(Operation):
    """The ROM address of a key (its family's index) and the pole flag; or, with key ``"window"``, the clipped window address, its flag and the fraction below it."""

    name = "rom_index"
    combinational = True
    reuse = (0,)

    def infer(self, graph, node, v):
        p = node.params
        _need(graph, node, v, 1)
        entries = p["entries"]
        address = (0, 0, entries - 1, (0, entries - 1))
        if p["key"] != "window":
            return [address, _BIT]
        if v[0].lo < 0:
            raise GraphError(f"node {node.name!r} of {graph.name}: a window index needs "
                             f"a key that is never negative, not {v[0].lo}..{v[0].hi}")
        w = p["fraction_bits"]
        if not 0 < w <= p["shift"]:
            raise GraphError(f"node {node.name!r} of {graph.name}: `fraction_bits` must "
                             f"be between 1 and the shift {p['shift']}, not {w}")
        low = (0, p["low"], entries - 1, (p["low"], entries - 1))
        return [low, _BIT, (w, 0, (1 << w) - 1, (0, (1 << w) - 1))]

    def code(self, graph, node, p, args, out, r, o, consts):
        if p["key"] == "window":
            # The fraction first (a fresh array): the address may overwrite the key's column.
            shift, w, low, top = p["shift"], p["fraction_bits"], p["low"], p["entries"] - 1
            return [f"{out[2]} = np.right_shift({args[0]}, {shift - w}) & {(1 << w) - 1}",
                    f"{r} = np.right_shift({args[0]}, {shift}, out={o})",
                    f"if {o}.min() < {low} or {o}.max() > {top}:",
                    f"    {out[1]} = ({o} < {low}) | ({o} > {top})",
                    f"    np.clip({o}, {low}, {top}, out={o})",
                    "else:",
                    f"    {out[1]} = None"]
        consts[f"config_{r}"] = p["config"]
        # The key's own address (its family's: |Ny| takes the magnitude of the signed Ny).
        return [f"{r}, {out[1]} = rom_address({args[0]}, config_{r}, out={o})"]

    def scalar(self, graph, node, p, args, out, consts):
        key, r = args[0], out[0]
        if p["key"] == "window":
            shift, w, low, top = p["shift"], p["fraction_bits"], p["low"], p["entries"] - 1
            return [f"{out[2]} = ({key} >> {shift - w}) & {(1 << w) - 1}",
                    f"{r}_k = {key} >> {shift}",
                    f"{out[1]} = int({r}_k < {low}) | int({r}_k > {top})",
                    f"{r} = min(max({r}_k, {low}), {top})"]
        # The family's index as a table on the key's high bits: each word holds the pole,
        # the address above it and, above those, the word of each ROM read at the address
        # (one load for all; the ``rom`` nodes read their field, ``consts["fused_roms"]``).
        shift, base, words, magnitude = consts["key_table"](graph, node)
        packed = words.astype(np.int64)
        address, offset = packed >> 1, 1 + int(p["entries"] - 1).bit_length()
        fused = {}
        for rom in graph.consumers(node.outputs[0]):
            if rom.op != "rom":
                continue
            table = np.asarray(rom.params["table"], dtype=np.int64)
            low, width = int(table.min()), int(table.max() - table.min()).bit_length()
            if offset + width <= 63:
                packed |= (table[address] - low) << offset
                fused[rom.name] = (f"{r}_w", offset, width, low)
                offset += width
        packed = packed.astype(np.int32 if offset <= 31 else np.int64)
        if packed.nbytes <= consts.get("table_bytes", packed.nbytes):
            # Small enough for the loop's constants (else the ROMs keep their own tables).
            words = packed
            consts.setdefault("fused_roms", {}).update(fused)
        consts[f"keys_{r}"] = words
        key = f"abs({key})" if magnitude else key
        index = f"{key} >> {shift}" if shift else key
        index = f"({index}) - {base}" if base > 0 else f"({index}) + {-base}" if base else index
        return [f"{r}_w = np.int64(keys_{r}[{index}])",
                f"{out[1]} = {r}_w & 1",
                f"{r} = ({r}_w >> 1) & {(1 << (int(p['entries'] - 1).bit_length())) - 1}"]

    def count(self, node, count):
        count["index"] += 1


class _Rom(Operation):
    """The ROM word at an address."""

    name = "rom"
    reuse = (0,)

    def infer(self, graph, node, v):
        p = node.params
        _need(graph, node, v, 1)
        table = p["table"]
        return [(p["frac"], int(min(table)), int(max(table)),
                 (int(min(table)), int(max(table))))]

    def code(self, graph, node, p, args, out, r, o, consts):
        consts[f"table_{r}"] = np.asarray(p["table"], dtype=np.int64)
        return [f"{r} = np.take(table_{r}, {args[0]}, out={o})"]

    def scalar(self, graph, node, p, args, out, consts):
        fused = consts.get("fused_roms", {}).get(node.name)
        if fused is not None:
            # The field of the key's table word (the rom_index's) that holds this ROM's word.
            word, offset, width, low = fused
            return [f"{out[0]} = (({word} >> {offset}) & {(1 << width) - 1})"
                    + (f" + {low}" if low else "")]
        table = np.asarray(p["table"], dtype=np.int64)
        narrow = np.int32 if -2 ** 31 <= table.min() and table.max() < 2 ** 31 else np.int64
        consts[f"table_{out[0]}"] = table.astype(narrow)
        return [f"{out[0]} = np.int64(table_{out[0]}[{args[0]}])"]

    def count(self, node, count):
        count["rom_reads"] += 1


class _Select(Operation):
    """``inputs[1]`` where ``inputs[0]`` is 1, else ``inputs[2]``."""

    name = "select"
    combinational = True
    reuse = (2,)

    def infer(self, graph, node, v):
        _need(graph, node, v, 3)
        _same_point(graph, node, v[1:])
        lo, hi = min(v[1].lo, v[2].lo), max(v[1].hi, v[2].hi)
        return [(v[1].frac, lo, hi, (lo, hi))]

    def code(self, graph, node, p, args, out, r, o, consts):
        lines = [] if args[2] == o else [f"np.copyto({o}, {args[2]})"]
        return lines + [f"if {args[0]} is not None:",
                        f"    np.copyto({o}, {args[1]}, where={args[0]})",
                        f"{r} = {o}"]

    def scalar(self, graph, node, p, args, out, consts):
        return [f"{out[0]} = {args[1]} if {args[0]} else {args[2]}"]

    def count(self, node, count):
        count["selects"] += 1


class _Clear(Operation):
    """0 where ``inputs[0]`` is 1, else ``inputs[1]``."""

    name = "clear"
    combinational = True
    reuse = (1,)

    def infer(self, graph, node, v):
        _need(graph, node, v, 2)
        x = v[1]
        lo, hi = min(x.lo, 0), max(x.hi, 0)
        return [(x.frac, lo, hi, (lo, hi))]

    def code(self, graph, node, p, args, out, r, o, consts):
        if one_bit_clear(graph, node):
            # A one-bit value: a boolean array, or None where none is set.
            return [f"if {args[1]} is None:",
                    f"    {r} = None",
                    f"elif {args[0]} is None:",
                    f"    {r} = np.not_equal({args[1]}, 0)",
                    "else:",
                    f"    {r} = np.not_equal({args[1]}, 0) & ~{args[0]}"]
        lines = [] if args[1] == o else [f"np.copyto({o}, {args[1]})"]
        return lines + [f"if {args[0]} is not None:",
                        f"    np.copyto({o}, 0, where={args[0]})",
                        f"{r} = {o}"]

    def scalar(self, graph, node, p, args, out, consts):
        if one_bit_clear(graph, node):
            return [f"{out[0]} = int({args[1]} != 0) & (1 - {args[0]})"]
        return [f"{out[0]} = 0 if {args[0]} else {args[1]}"]


class _Pack(Operation):
    """The flags word: each 1-bit input sets its bit."""

    name = "pack"
    combinational = True

    def infer(self, graph, node, v):
        p = node.params
        if len(p["bits"]) != len(v):
            raise GraphError(f"node {node.name!r} of {graph.name}: {len(p['bits'])} bits "
                             f"for {len(v)} inputs")
        top = sum(set(int(b) for b in p["bits"]))
        return [(0, 0, top, (0, top))]

    def code(self, graph, node, p, args, out, r, o, consts):
        # The flags column is the packed word: each set bit is OR-ed in where it is set.
        lines = []
        for bit, arg in zip(p["bits"], args):
            lines += [f"if {arg} is not None:", f"    flags[{arg}] |= {int(bit)}"]
        return lines

    def scalar(self, graph, node, p, args, out, consts):
        # The word: each bit OR-ed in where its flag is 1 (a flag is 0 or 1).
        terms = [f"({arg} * {int(bit)})" for bit, arg in zip(p["bits"], args)]
        return [f"{out[0]} = " + (" | ".join(terms) or "0")]


class _Normalize(Operation):
    """The leading-zero normalization of an unsigned value, and its count."""

    name = "normalize"
    combinational = True
    reuse = (0,)

    def infer(self, graph, node, v):
        p = node.params
        _need(graph, node, v, 1)
        (x,), step, limit, top = v, p["step"], p["limit"], p["bits"]
        if x.lo < 0:
            raise GraphError(f"node {node.name!r} of {graph.name}: normalize needs a value "
                             f"that is never negative, not {x.lo}..{x.hi}")
        if step < 1 or limit < 1:
            raise GraphError(f"node {node.name!r} of {graph.name}: `step` and `limit` must "
                             f"be at least 1, not {step} and {limit}")
        # Where k > 0 the shifted value is below 2**bits; where k = 0 it is x itself.
        shifts = x.lo << step < (1 << top)
        hi = max(x.hi, (1 << top) - 1) if shifts else x.hi
        return [(x.frac, x.lo, hi, (x.lo, hi)), (0, 0, limit, (0, limit))]

    def code(self, graph, node, p, args, out, r, o, consts):
        # The count first (a fresh array): the shifted value may overwrite x's column.
        # k counts the thresholds 2**max(bits - step j, 0), j = 1 .. limit, above x: the
        # negated thresholds (ascending) below -x.
        step, x, k = p["step"], args[0], out[1]
        consts[f"thresholds_{r}"] = np.sort(np.array(
            [-(1 << max(p["bits"] - step * j, 0)) for j in range(1, p["limit"] + 1)],
            dtype=np.int64))
        return [f"{k} = np.searchsorted(thresholds_{r}, np.negative({x}), side='left')",
                f"{r} = np.left_shift({x}, {_times(k, step)}, out={o})"]

    def scalar(self, graph, node, p, args, out, consts):
        # k: the j in 1 .. limit with x << (step j) below 2**bits, i.e. x below the
        # threshold 2**max(bits - step j, 0).
        step, x, k = p["step"], args[0], out[1]
        tests = [f"int({x} < {1 << max(p['bits'] - step * j, 0)})"
                 for j in range(1, p["limit"] + 1)]
        return [f"{k} = " + " + ".join(tests), f"{out[0]} = {x} << ({k} * {step})"]


class _Scale(Operation):
    """``inputs[0] << (params["step"] * inputs[1])``, exact."""

    name = "scale"
    combinational = True
    reuse = (0,)

    def infer(self, graph, node, v):
        p = node.params
        _need(graph, node, v, 2)
        x, k = v
        if k.lo < 0:
            raise GraphError(f"node {node.name!r} of {graph.name}: a scale count must "
                             f"never be negative, not {k.lo}..{k.hi}")
        most = p["step"] * k.hi
        lo, hi = min(x.lo, x.lo << most), max(x.hi, x.hi << most)
        return [(x.frac, lo, hi, (lo, hi))]

    def code(self, graph, node, p, args, out, r, o, consts):
        return [f"{r} = np.left_shift({args[0]}, {_times(args[1], p['step'])}, out={o})"]

    def scalar(self, graph, node, p, args, out, consts):
        return [f"{out[0]} = {args[0]} << ({args[1]} * {p['step']})"]


class _Output(Operation):
    """The unit's outputs (x, y, z) and the flags word."""

    name = "output"

    def infer(self, graph, node, v):
        return []


#: Every operation, by name, in the order the graph's documentation lists them.
OPERATIONS = Registry("graph operation", {op.name: op for op in (
    _Input(),
    _Mul(),
    _Add(),
    _Shift(),
    _Saturate(),
    _Negate(),
    _IsNegative(),
    _RomIndex(),
    _Rom(),
    _Select(),
    _Clear(),
    _Pack(),
    _Normalize(),
    _Scale(),
    _Output(),
)})
