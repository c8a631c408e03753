"""Planted bugs of the project's scenes room (see :mod:`sim.mutants`): the renderer's lookups
and tie rules, the numbers docs/scenes.md prints, and ``tangent-unit scene``'s argument
bounds. Each names the test that exists for it (issue 20, item 10: the second round's
survivors by kind, and the bugs only a regenerated doc had caught)."""

from .._mutant import planted

__all__ = ["MUTANTS", "KINDS"]

#: What this room's mutants plant, one word each for the table.
KINDS = ("texture lookup", "tie-breaking", "derived number", "argument bound", "default",
         "build cache")

_TEXTURE, _RASTER = "scenes/texture.py", "scenes/raster.py"
_SKIP, _COMMAND = "scenes/skip.py", "tangent_unit/commands/scene.py"
_T_TEXTURE = "tests/scenes/test_texture.py"
_T_NUMBERS = "tests/scenes/test_derived_numbers.py"
_T_BOUNDS = "tests/tangent_unit/test_cli_scene_bounds.py"

MUTANTS = (
    # -- texture lookups on a map that is not square -----------------------------------------
    planted("scene-texture-row-stride", _TEXTURE,
            "flat[y0 * w + x0] * (1 - fx)",
            "flat[y0 * h + x0] * (1 - fx)",
            "texture lookup", "the top-left texel's row stride the map's height, not its width",
            tests=(_T_TEXTURE,)),
    planted("scene-texture-u-by-height", _TEXTURE,
            "x = uv[:, 0] * w - 0.5",
            "x = uv[:, 0] * h - 0.5",
            "texture lookup", "u scaled by the map's height",
            tests=(_T_TEXTURE,)),
    planted("scene-texture-wrap-swapped", _TEXTURE,
            "x1, y1 = (x0 + 1) % w, (y0 + 1) % h",
            "x1, y1 = (x0 + 1) % h, (y0 + 1) % w",
            "texture lookup", "the next column wrapped by the height, the next row by the width",
            tests=(_T_TEXTURE,)),
    # -- the rasterizer's depth tie across chunks --------------------------------------------
    planted("scene-raster-tie-across-chunks", _RASTER,
            "nearer = z[win] < best_depth[pix]",
            "nearer = z[win] <= best_depth[pix]",
            "tie-breaking", "a later chunk's triangle wins a depth tie over the first listed",
            tests=("tests/scenes/test_raster.py::"
                   "test_a_depth_tie_across_chunks_goes_to_the_first_listed",)),
    # -- numbers docs/scenes.md prints -------------------------------------------------------
    planted("scene-image-worst-signed", "scenes/render.py",
            "int(np.abs(diff).max())",
            "int(diff.max())",
            "derived number", "the worst pixel the largest signed difference, not the largest "
                              "either way",
            tests=(f"{_T_NUMBERS}::test_the_worst_level_is_the_largest_difference_either_way",)),
    planted("scene-view-reversed", "scenes/streams.py",
            "view = _unit(np.asarray(scene.camera.eye, dtype=np.float64) - position)",
            "view = _unit(position - np.asarray(scene.camera.eye, dtype=np.float64))",
            "derived number", "V from the camera to the surface, not towards the camera",
            tests=(f"{_T_NUMBERS}::test_the_view_vector_points_back_along_the_pixels_camera_ray",)),
    planted("scene-unlit-any-light", _SKIP,
            ".reshape(m, k).all(axis=0)",
            ".reshape(m, k).any(axis=0)",
            "derived number", "a pixel counted unlit where any light is behind it, not every one",
            tests=(f"{_T_NUMBERS}::test_unlit_pixels_are_those_that_no_light_reaches",)),
    planted("scene-skip-speedup-inverted", _SKIP,
            '"speedup": round(plain / culled, 4)',
            '"speedup": round(culled / plain, 4)',
            "derived number", "the skip speed-up the cycles with over the cycles without",
            tests=(f"{_T_NUMBERS}::"
                   f"test_the_skip_speed_up_is_the_cycles_without_over_the_cycles_with",)),
    # -- tangent-unit scene's argument bounds ------------------------------------------------
    planted("scene-size-lower-bound", _COMMAND,
            "if not 16 <= args.size <= MAX_SIZE:",
            "if not 16 < args.size <= MAX_SIZE:",
            "argument bound", "--size 16 refused",
            tests=(f"{_T_BOUNDS}::test_the_size_bounds_are_taken",)),
    planted("scene-rtl-tile-upper-bound", _COMMAND,
            "if not 0 <= args.rtl_tile <= args.size:",
            "if not 0 <= args.rtl_tile < args.size:",
            "argument bound", "--rtl-tile as large as the picture refused",
            tests=(f"{_T_BOUNDS}::test_a_tile_from_none_to_the_whole_picture_is_taken",)),
    planted("scene-skip-pixels-upper-bound", _COMMAND,
            "args.skip_pixels <= args.size * args.size",
            "args.skip_pixels < args.size * args.size",
            "argument bound", "--skip-pixels of every pixel of the picture refused",
            tests=(f"{_T_BOUNDS}::test_skip_pixels_from_none_to_every_pixel_are_taken",)),
    planted("scene-verilator-default-tile", "scenes/rtl_tile.py",
            "        return size, size * size",
            "        return min(AMARANTH_TILE, size), size * size",
            "default", "under Verilator the scene runs a 64-pixel tile, not the whole frame",
            tests=(f"{_T_BOUNDS}::test_the_defaults_under_each_simulator",)),
    planted("verilator-cache-trusts-a-damaged-binary", "sim/verilator.py",
            '                or meta.get("sha256") != _file_digest(os.path.join(entry, "obj", '
            '_BINARY))):',
            "                ):",
            "build cache", "a cached Verilator build whose binary was damaged is run, not "
            "built again",
            tests=("tests/sim/test_verilator_cache.py::test_a_damaged_build_is_built_again",)),
)
