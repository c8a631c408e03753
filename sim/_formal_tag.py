"""The tag path of the formal scoreboard: what every value on the way to ``z`` holds when the
normal is tied to N = (0, 0, 1).

With that normal, every preset's ``z`` is ``az`` exactly, so ``az`` is a tag that rides with
its vector. Induction needs more than the output: for the tracked vector in stage ``k``, each
signal that carries a value of ``z``'s cone in that stage (:func:`rtl.tangent_unit.carriers`)
must hold what that value is as a function of the tag. :func:`tag_functions` finds those
functions by walking the datapath graph with the tied normal: each value is ``scale * tag +
offset`` (exact integers) or unknown (it depends on ``ax`` or ``ay``, which are free).
"""

from tangent_unit.models.datapaths import datapath

__all__ = ["tag_functions", "tag_cone", "TagPathError"]


class TagPathError(ValueError):
    """With N = (0, 0, 1), ``z`` is not the tag: the proof's premise no longer holds."""


def _shift(value, shift, rounding):
    if value is None:
        return None
    scale, offset = value
    if shift <= 0:
        return scale << -shift, offset << -shift
    step = 1 << shift
    half = step >> 1 if rounding == "nearest" else 0
    if scale % step == 0 and 0 <= offset + half < step:
        # scale * tag is a multiple of the step: the offset and the rounding vanish
        return scale // step, 0
    if scale == 0:
        return 0, (offset + half) >> shift
    return None


def _range(value, fmt):
    scale, offset = value
    ends = (scale * fmt.min_code + offset, scale * fmt.max_code + offset)
    return min(ends), max(ends)


def tag_functions(config):
    """Each graph value of ``config``'s datapath as a function of the tag ``az``, with the
    normal N = (0, 0, 1) and ``ax``, ``ay`` free.

    Returns
    -------
    dict : value name -> ``(scale, offset)`` (the value is ``scale * az + offset`` for every
        ``az``) or None (unknown: it depends on a free input, or on an operation this walk
        does not follow)

    Raises
    ------
    TagPathError
        ``z`` is not ``az``.
    """
    graph = datapath(config)
    fmt = config.in_format
    known = {"az": (1, 0), "ax": None, "ay": None, "nx": (0, 0), "ny": (0, 0),
             "nz": (0, 1 << fmt.frac_bits)}
    for node in graph.nodes:
        args = [known.get(v) for v in node.inputs]
        op, p = node.op, node.params
        if op in ("input", "output"):
            continue
        if op == "mul":
            a, b = args
            if (0, 0) in (a, b):
                out = [(0, 0)]
            elif a is None or b is None or (a[0] and b[0]):
                out = [None]
            else:
                out = [(a[0] * b[1] + b[0] * a[1], a[1] * b[1])]
        elif op == "add":
            if None in args:
                out = [None]
            else:
                out = [(sum(s * a[0] for s, a in zip(p["signs"], args)),
                        sum(s * a[1] for s, a in zip(p["signs"], args)) + p.get("offset", 0))]
        elif op == "shift":
            out = [_shift(args[0], p["shift"], p["rounding"])]
        elif op == "saturate":
            x = args[0]
            if x is not None:
                lo, hi = _range(x, fmt)
                fits = p["format"].min_code <= lo and hi <= p["format"].max_code
            out = [x, (0, 0)] if x is not None and fits else [None, None]
        else:
            out = [None] * len(node.outputs)
        known.update(zip(node.outputs, out))
    z = graph.output.params["values"][2]
    if known[z] != (1, 0):
        what = (f"z = {known[z][0]} * az + {known[z][1]}" if known[z] else
                "z is no exact function of az alone")
        raise TagPathError(f"with N = (0, 0, 1) the output z of {config.name!r} is not az "
                           f"({what}): the scoreboard's tag does not ride on z")
    return known


def tag_cone(config):
    """The values ``z`` depends on, ``z`` itself included."""
    graph = datapath(config)
    todo, cone = [graph.output.params["values"][2]], set()
    while todo:
        value = todo.pop()
        if value in cone:
            continue
        cone.add(value)
        maker = graph.maker(value)
        if maker.op != "input":
            todo.extend(maker.inputs)
    return cone
