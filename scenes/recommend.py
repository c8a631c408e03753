"""The configuration the project recommends for a scene (``tangent-unit scene`` without
``--config``), and the most accurate one, both in the asset's frame
(``Config.frame = "asset"``, :mod:`scenes.frames`): the asset's own normal map, mirrored and
shared UVs served, no map conversion.
"""

from tangent_unit.models.config import PRESETS, preset
from tangent_unit.models.flags import in_asset_frame

__all__ = ["ASSET_CONFIGS", "RECOMMENDED", "BEST", "recommended_config"]

#: The presets in the asset's frame, in the order docs/assets.md shows them.
ASSET_CONFIGS = tuple(name for name, config in PRESETS.items() if in_asset_frame(config))
#: The configuration ``tangent-unit scene`` renders through where none is named: paper's
#: cost (5 multipliers), every asset within the issue's bar but the barrel (docs/assets.md).
RECOMMENDED = "paper-asset"
#: The most accurate of them.
BEST = "floor-asset"


def recommended_config(scene):
    """The configuration the project recommends for ``scene``: :data:`RECOMMENDED` (the
    asset's frame serves every asset it was measured on; docs/assets.md)."""
    del scene       # one recommendation serves every scene measured (docs/assets.md)
    return preset(RECOMMENDED)
