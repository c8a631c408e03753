"""The configurations a scene is rendered through in the asset's frame, and the one the
project recommends for a scene (``tangent-unit scene`` without ``--config``).

Each keeps a preset's arithmetic and adds the rotation into the asset's frame
(``Config.frame = "asset"``, :mod:`scenes.frames`): the asset's own normal map, mirrored and
shared UVs served, no map conversion.
"""

from models.config import preset

__all__ = ["ASSET_CONFIGS", "RECOMMENDED", "BEST", "asset_config", "recommended_config"]

#: name -> (preset, changes beside ``frame = "asset"``, what it is).
ASSET_CONFIGS = {
    "paper-asset": ("paper", {}, "paper's arithmetic, 5 multipliers and Figure 2's schedule "
                    "at II = 4, the four products of the rotation in 4 of its 12 idle "
                    "multiplier slots"),
    "floor-asset": ("floor", {"multipliers": 10}, "floor's arithmetic at II = 2, its 15 "
                    "products and the rotation's 4 on 10 multipliers"),
}
#: The configuration ``tangent-unit scene`` renders through where none is named: paper's
#: cost (5 multipliers), every asset within the issue's bar but the barrel's bevels.
RECOMMENDED = "paper-asset"
#: The most accurate of them.
BEST = "floor-asset"


def asset_config(name):
    """The configuration of :data:`ASSET_CONFIGS` called ``name``."""
    base, changes, _ = ASSET_CONFIGS[name]
    return preset(base).replace(name=name, frame="asset", **changes)


def recommended_config(scene):
    """The configuration the project recommends for ``scene``: :data:`RECOMMENDED` (the
    asset's frame serves every asset it was measured on; docs/scenes.md)."""
    del scene       # one recommendation serves every scene measured (docs/scenes.md)
    return asset_config(RECOMMENDED)
