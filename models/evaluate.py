"""The evaluator: runs a :class:`~models.graph.Graph` on NumPy int64 columns, chunk by chunk.

A graph is compiled once into one straight-line Python function, one NumPy operation (or
two) per node, each writing into a scratch column chosen when the graph is compiled: a
node's result reuses the column of an operand that dies there (so ``xn -= t`` happens in
place), a node that reads only the inputs runs just before its first reader, the outputs'
chains are written straight into the caller's output columns, and the columns of one chunk
stay in cache. One-bit values (flags, the pole, a sign) are boolean arrays, or ``None``
where a chunk has no set bit, so the common case costs nothing. The nodes that only feed the
``then`` side of a ``select`` (the pole policy's outputs) run only on the elements whose
condition is set.
"""

import numpy as np

from .families import family_of
from .graph import COMBINATIONAL
from .ops import OPERATIONS, one_bit_clear

__all__ = ["Program", "compile_graph"]


def _rom_address(key, config, *, out=None):
    """The ROM address of a ``rom_index`` node's key: its family's index."""
    return family_of(config).rom_address(key, config, out=out)


def _emit(graph, node, var, buffer, consts):
    """Python lines that run ``node``: its operation's model code
    (:meth:`models.ops.Operation.emit`)."""
    return OPERATIONS[node.op].emit(graph, node, var, buffer, consts)


def _is_noop(line):
    """``w3 = w3``: an operation that worked in place names its result as its column."""
    left, eq, right = line.strip().partition(" = ")
    return bool(eq) and left == right




class Program:
    """A graph compiled for :meth:`run`.

    Attributes
    ----------
    graph : Graph
    columns : int, scratch columns the steps use (besides the inputs and outputs)
    """

    def __init__(self, graph):
        self.graph = graph
        nodes = [n for n in graph.nodes if n.op not in ("input", "output")]
        self._lazy = self._lazy_groups(graph, nodes)
        lazy_nodes = {name for group in self._lazy.values() for name in group}
        main = self._sink([n for n in nodes if n.name not in lazy_nodes], graph)
        self._ids = {}
        for node in graph.nodes:
            for value in node.outputs:
                self._ids[value] = len(self._ids)
        out = graph.output
        values = out.params["values"]
        last = {}
        for k, node in enumerate(main):
            for value in node.inputs:
                last[value] = k
            if node.op == "select" and node.name in self._lazy:
                for inner in self._lazy[node.name]:
                    for value in graph[inner].inputs:
                        last[value] = max(last.get(value, -1), k)
        for value in out.inputs:
            last[value] = len(main)
        # Pin the outputs' chains to the output columns.
        slot_of = {}
        for j, value in enumerate(values):
            slot_of[value] = -1 - j
            v = value
            while True:
                node = graph.maker(v)
                if node.op not in ("saturate", "shift", "select") or node.name in lazy_nodes:
                    break
                source = node.inputs[2 if node.op == "select" else 0]
                if (graph.maker(source).op == "input" or source in slot_of
                        or last.get(source) != main.index(node)):
                    break
                slot_of[source] = slot_of[v]
                v = source
        free, count = [], 0
        inputs_of_graph = {n.outputs[0] for n in graph.inputs}
        for k, node in enumerate(main):
            result = node.outputs[0]
            if node.op in ("is_negative", "pack") or one_bit_clear(graph, node):
                slot = None                 # a boolean array of its own, no column
            elif result in slot_of:
                slot = slot_of[result]
            else:
                slot = None
                for pos in OPERATIONS[node.op].reuse:
                    source = node.inputs[pos]
                    s = slot_of.get(source)
                    if (source not in inputs_of_graph and s is not None and s >= 0
                            and last.get(source) == k):
                        slot = s
                        break
                if slot is None:
                    slot = free.pop() if free else count
                    count += slot == count
                slot_of[result] = slot
            for value in set(node.inputs):
                s = slot_of.get(value)
                if (last.get(value) == k and s is not None and s >= 0 and s != slot
                        and value not in inputs_of_graph):
                    free.append(s)
        self.columns = count
        self._run = self._generate(main, slot_of)

    @staticmethod
    def _sink(order, graph):
        """``order`` with every node that reads only the graph's inputs (or nodes moved so)
        moved to just before its first reader: a value made late holds its scratch column
        for less time, so fewer columns are in use at once (the chunk stays in cache)."""
        order = list(order)
        free = {n.outputs[0] for n in graph.inputs}
        movable = set()
        for node in order:
            if all(v in free or graph.maker(v).name in movable for v in node.inputs):
                movable.add(node.name)
        for node in reversed([n for n in order if n.name in movable]):
            k = order.index(node)
            readers = [j for j, other in enumerate(order) if j > k
                       and any(v in other.inputs for v in node.outputs)]
            if not readers:
                continue
            order.insert(readers[0] - 1, order.pop(k))
        return order

    @staticmethod
    def _lazy_groups(graph, nodes):
        """select node -> the nodes (in order) that only feed its ``then`` operand."""
        groups = {}
        for node in nodes:
            if node.op != "select":
                continue
            group, frontier = set(), [node.inputs[1]]
            while frontier:
                value = frontier.pop()
                maker = graph.maker(value)
                if maker.op not in COMBINATIONAL or maker.op == "rom_index":
                    continue
                users = graph.consumers(value)
                if all(u.name in group or (u is node and value == node.inputs[1])
                       for u in users) and maker.name not in group:
                    group.add(maker.name)
                    frontier.extend(maker.inputs)
            if group:
                groups[node.name] = [n.name for n in nodes if n.name in group]
        return groups

    def _generate(self, main, slot_of):
        graph = self.graph
        var = {value: f"v{k}" for value, k in self._ids.items()}
        inputs = [n.outputs[0] for n in graph.inputs]
        for k, value in enumerate(inputs):
            var[value] = f"c{k}"

        def column(slot):
            return f"o{-1 - slot}" if slot < 0 else f"w{slot}"
        # A value that lives in a column is named by its column, so that an operation in
        # place reads and writes one name.
        for value, slot in slot_of.items():
            if slot is not None:
                var[value] = column(slot)
        consts = {"np": np, "rom_address": _rom_address}
        body = []
        for node in main:
            slot = slot_of.get(node.outputs[0])
            if node.op == "select" and node.name in self._lazy:
                body += self._emit_lazy_select(node, var, column(slot), consts)
                continue
            body += _emit(graph, node, var, None if slot is None else column(slot), consts)
        out = graph.output
        for j, value in enumerate(out.params["values"]):
            if var[value] != f"o{j}":
                body.append(f"np.copyto(o{j}, {var[value]})")
        head = ("def run(" + ", ".join([*(f"c{k}" for k in range(len(inputs))), "o0", "o1", "o2",
                                        "flags", *(f"w{k}" for k in range(self.columns))])
                + "):")
        body = [line for line in body if not _is_noop(line)]
        self.source = "\n".join([head, *("    " + line for line in body)]) + "\n"
        scope = dict(consts)
        exec(compile(self.source, f"<datapath {graph.name}>", "exec"), scope)
        return scope["run"]

    def _emit_lazy_select(self, node, var, out, consts):
        """A select whose ``then`` side only it reads: that side is computed only where the
        condition holds, on those elements alone (``_i``), and scattered into ``out``."""
        graph = self.graph
        cond, then, otherwise = (var[v] for v in node.inputs)
        group = [graph[name] for name in self._lazy[node.name]]
        made = {v for inner in group for v in inner.outputs}
        sub = dict(var)
        for inner in group:
            for value in inner.inputs:
                if value not in made:
                    sub[value] = f"{var[value]}[_i]"
        for value in made:
            sub[value] = f"{var[value]}_sub"
        lines = [] if otherwise == out else [f"np.copyto({out}, {otherwise})"]
        lines += [f"if {cond} is not None:", "    _i = np.flatnonzero(" + cond + ")"]
        for inner in group:
            if inner.op in ("is_negative", "pack") or one_bit_clear(graph, inner):
                emitted = _emit(graph, inner, sub, None, consts)
            else:
                emitted = ["t = np.empty(len(_i), dtype=np.int64)"] + \
                    _emit(graph, inner, sub, "t", consts)
            lines += ["    " + line for line in emitted]
        lines += [f"    {out}[_i] = {sub[node.inputs[1]]}", f"{var[node.outputs[0]]} = {out}"]
        return lines

    def run(self, columns, outs, flags, work):
        """One chunk: ``columns`` the six int64 input columns, ``outs`` the three output
        columns, ``flags`` the int64 flag column (bits are OR-ed in), ``work`` at least
        :attr:`columns` scratch columns of the chunk's length."""
        self._run(*columns, *outs, flags, *work[:self.columns])


def compile_graph(graph):
    """A :class:`Program` for ``graph`` (cached on the graph)."""
    program = getattr(graph, "_program", None)
    if program is None:
        program = Program(graph)
        graph._program = program
    return program
