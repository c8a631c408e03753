"""The datapath of a configuration: the :class:`~models.graph.Graph` its family builds
(:mod:`models.families`), cached, and the ports every family shares (:mod:`models.ports`)."""

from functools import lru_cache

from .families import family_of
from .ports import (CULL, CULL_FORMAT, FRAME_INPUTS, FRAME_PRODUCTS, INPUTS, OUTPUTS,
                    SKIP_VALUE, asset_frame, frame_inputs)

__all__ = ["datapath", "INPUTS", "OUTPUTS", "CULL", "CULL_FORMAT", "SKIP_VALUE",
           "FRAME_INPUTS", "FRAME_PRODUCTS", "frame_inputs", "asset_frame"]


@lru_cache(maxsize=64)
def datapath(config):
    """The graph of ``config``'s datapath (cached: a configuration is immutable), built by
    its family: formula (9) for a :class:`~models.config.Config` with ``r_from`` ``"ny"`` or
    ``"nxz"``, the renormalizing datapath for ``"rsqrt"``, the classic path for a
    :class:`~models.families.classic.config.ClassicConfig`.

    Raises
    ------
    models.graph.GraphError
        An intermediate would be wider than the model's 64-bit integers allow.
    """
    return family_of(config).graph(config)
