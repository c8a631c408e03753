"""Every numeric tolerance the tests use, by name, in one place."""

#: Two float64 formulas of the same exact quantity (rotations, formula (9), inverses).
FLOAT_IDENTITY = 1e-12
#: Orthonormality and determinant of the implicit frame, computed in float64.
FLOAT_FRAME = 1e-12
#: Normals are kept at least this far from the pole where a float64 formula divides by
#: sqrt(1 - Ny^2), so that FLOAT_IDENTITY is not lost to cancellation (R <= 1/sqrt(2e-4)).
POLE_MARGIN = 1e-4
#: The same float64 quantity computed two ways (a brute force against a vectorized formula,
#: a sum of terms against their total): relative.
FLOAT_RELATIVE = 1e-12
#: MikkTSpace port against the barrel's Blender-exported tangents, degrees (measured 0.03:
#: Blender runs the algorithm in float32 on the quads before the export triangulates them).
MIKKTSPACE_DEGREES = 0.05
#: Issue 10's bar for the picture shaded in the unit's frame with the converted map against
#: the classic picture with the asset's map, on the barrel: PSNR (dB) for float64 formula (9)
#: and for `paper`, the worst pixel (8-bit levels), and the PSNR of the best preset.
CONVERSION_PSNR_DB = 40.0
CONVERSION_WORST_LEVELS = 8
BEST_PRESET_PSNR_DB = 50.0
#: Issue 10's saving of ROM bits against paper that tangent-unit fit must reach on the barrel.
FIT_ROM_SAVING = 0.30
#: Issue 18's bar for a picture through the unit in the asset's frame against the classic
#: one on every asset (the barrel's bevels excepted, docs/assets.md): the recommended
#: configuration's PSNR (dB) and worst pixel (8-bit levels), and the best preset's.
SCENE_PSNR_DB = 60.0
SCENE_WORST_LEVELS = 4
BEST_SCENE_PSNR_DB = 65.0
BEST_SCENE_WORST_LEVELS = 2
#: The converted map on the mirror test: its mirrored panels lit as dents, so the picture is
#: this far off (measured 242 levels); the asset's frame must cure it.
MIRRORED_CONVERTED_WORST_LEVELS = 100
