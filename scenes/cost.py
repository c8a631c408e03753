"""What each way of lighting a normal map costs per vertex, per pixel and per vector: the
classic TBN path, the unit with a converted map, the unit in the asset's frame, and the
cotangent frame of renderers that store no tangents, all counted from the code
(:mod:`scenes.frame_cost`, :mod:`scenes.cotangent`, the datapath graphs)."""

from tangent_unit.models.config import preset
from tangent_unit.models.datapaths import datapath
from .cotangent import COTANGENT_OPS
from .frame_cost import INTERPOLATED, PIXEL_OPS, STORED

__all__ = ["ASSET_PRESET", "cost_rows", "cost_table"]

#: The unit in the asset's frame that the cost table counts.
ASSET_PRESET = "paper-asset"


def _ops(d):
    """'18 mul, 10 add, 1 rsqrt' from an operation count."""
    names = (("multiplications", "mul"), ("additions", "add"), ("square_roots", "sqrt"),
             ("divisions", "div"), ("rom_reads", "ROM"))
    text = ", ".join(f"{d[k]:g} {short}" for k, short in names if d.get(k))
    return text or "none"


def _total(frame, vector, vectors):
    keys = set(frame) | set(vector)
    return {k: frame.get(k, 0) + vectors * vector.get(k, 0) for k in keys}


def cost_rows(vectors):
    """The rows of the cost table: per way, what a vertex stores, what a pixel interpolates
    beside N, the frame's operations per pixel, each vector's, and a pixel's with
    ``vectors`` vectors (the lights' and the view's)."""
    classic_vector = COTANGENT_OPS["classic_vector"]
    unit = datapath(preset("paper")).op_count()
    asset = datapath(preset(ASSET_PRESET)).op_count()
    ways = [("classic TBN", "classic", PIXEL_OPS["classic"], classic_vector),
            ("`paper`, converted map", "converted map", PIXEL_OPS["converted map"], unit),
            (f"`{ASSET_PRESET}`, the asset's frame", "asset frame", PIXEL_OPS["asset frame"],
             asset),
            ("cotangent frame", "cotangent",
             _total(COTANGENT_OPS["frame"], COTANGENT_OPS["derivatives"], 1),
             COTANGENT_OPS["vector"])]
    rows = []
    for label, key, frame, vector in ways:
        vector = {k: vector.get(k, 0) for k in ("multiplications", "additions",
                                                "square_roots", "divisions", "rom_reads")}
        rows.append((label, STORED[key], INTERPOLATED[key], _ops(frame), _ops(vector),
                     _ops(_total(frame, vector, vectors))))
    return rows


def cost_table(vectors):
    """:func:`cost_rows` as Markdown lines."""
    return [f"| way | stored per vertex | interpolated per pixel (beside N) | frame per pixel | "
            f"per vector | per pixel, {vectors} vectors |", "|---|---|---|---|---|---|",
            *(f"| {' | '.join(str(c) for c in row)} |" for row in cost_rows(vectors))]
