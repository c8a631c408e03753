"""The measurements of docs/scenes.md, made once a session (every built-in scene through the
doc's presets), which the doc's staleness test and the barrel's checks share."""

import pytest


@pytest.fixture(scope="session")
def doc_rows():
    from docs.generators.scenes import measure
    return measure()


@pytest.fixture(scope="session")
def asset_rows():
    """docs/assets.md's measurements (every asset before and after), which docs/scenes.md's
    table of every asset shares."""
    from docs.generators.assets import measure_assets
    return measure_assets()


@pytest.fixture(scope="session")
def barrel_gltf():
    """The barrel as pygltflib reads it; a test edits a deep copy."""
    import pygltflib
    from tangent_unit.scenes.scene import BARREL
    return pygltflib.GLTF2().load_binary(str(BARREL))
