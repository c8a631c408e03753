import numpy as np

from tangent_unit.scenes.raster import rasterize


def test_two_triangles_of_a_square_cover_each_pixel_once():
    # A square from (1, 1) to (9, 9) in pixel units, split along its diagonal y = x.
    xy = np.array([[1.0, 1.0], [9.0, 1.0], [9.0, 9.0], [1.0, 9.0]])
    frags = rasterize(xy, np.zeros(4), np.array([[0, 1, 2], [0, 2, 3]]), 10, 10)
    rows, cols = np.divmod(frags.pixels, 10)
    inside = [(r, c) for r in range(10) for c in range(10) if 1 <= r < 9 and 1 <= c < 9]
    assert sorted(zip(rows.tolist(), cols.tolist())) == inside
    # Below the diagonal (y < x) the first triangle, above it the second; on it both hold
    # the centre and the first listed wins the tie.
    assert np.array_equal(frags.triangles, np.where(rows <= cols, 0, 1))


def test_barycentrics_give_back_the_pixel_centre():
    xy = np.array([[0.3, 0.2], [15.7, 3.1], [4.4, 11.9]])
    frags = rasterize(xy, np.zeros(3), np.array([[0, 2, 1]]), 16, 12)   # either winding
    rows, cols = np.divmod(frags.pixels, 16)
    centre = frags.bary @ xy[[0, 2, 1]]
    assert np.allclose(centre, np.stack([cols + 0.5, rows + 0.5], axis=1))
    assert (frags.bary >= 0).all()
    assert len(frags.pixels) > 50


def test_the_nearer_triangle_wins():
    xy = np.array([[0.0, 0.0], [8.0, 0.0], [0.0, 8.0]] * 2)
    depth = np.array([2.0, 2.0, 2.0, 1.0, 1.0, 1.0])
    frags = rasterize(xy, depth, np.array([[0, 1, 2], [3, 4, 5]]), 8, 8)
    assert (frags.triangles == 1).all()
    frags = rasterize(xy, depth[::-1], np.array([[0, 1, 2], [3, 4, 5]]), 8, 8)
    assert (frags.triangles == 0).all()


def test_chunks_do_not_change_the_result(monkeypatch):
    import tangent_unit.scenes.raster as raster
    rng = np.random.default_rng(1)
    xy = rng.uniform(-4, 36, size=(60, 2))
    depth = rng.uniform(0, 1, size=60)
    tris = rng.integers(0, 60, size=(40, 3))
    whole = rasterize(xy, depth, tris, 32, 32)
    monkeypatch.setattr(raster, "CHUNK_ROWS", 7)
    parts = rasterize(xy, depth, tris, 32, 32)
    for name in ("pixels", "triangles", "bary"):
        assert np.array_equal(getattr(whole, name), getattr(parts, name))


def test_each_pixel_takes_the_nearest_then_the_first_listed():
    """Against a pixel-by-pixel search over overlapping triangles, some of them repeated
    (equal depths: the first listed wins)."""
    rng = np.random.default_rng(7)
    xy = rng.uniform(-2, 18, size=(30, 2))
    depth = rng.uniform(0, 1, size=30)
    tris = rng.integers(0, 30, size=(24, 3))
    tris = np.concatenate([tris, tris[:6]])
    frags = rasterize(xy, depth, tris, 16, 16)
    expected = {}
    for pixel in range(16 * 16):
        row, col = divmod(pixel, 16)
        best = None
        for k, (a, b, c) in enumerate(tris):
            p = xy[[a, b, c]]
            area = ((p[1, 0] - p[0, 0]) * (p[2, 1] - p[0, 1])
                    - (p[1, 1] - p[0, 1]) * (p[2, 0] - p[0, 0]))
            if area == 0:
                continue
            x, y = col + 0.5, row + 0.5
            b0 = ((p[2, 0] - p[1, 0]) * (y - p[1, 1]) - (p[2, 1] - p[1, 1]) * (x - p[1, 0])) / area
            b1 = ((p[0, 0] - p[2, 0]) * (y - p[2, 1]) - (p[0, 1] - p[2, 1]) * (x - p[2, 0])) / area
            b2 = 1.0 - b0 - b1
            if min(b0, b1, b2) < 0:
                continue
            z = b0 * depth[a] + b1 * depth[b] + b2 * depth[c]
            if best is None or z < best[0]:
                best = (z, k)
        if best is not None:
            expected[pixel] = best[1]
    assert frags.pixels.tolist() == sorted(expected)
    assert frags.triangles.tolist() == [expected[p] for p in sorted(expected)]
    assert len(set(frags.triangles.tolist())) > 5


def test_a_depth_tie_across_chunks_goes_to_the_first_listed(monkeypatch):
    """The bug it exists for: a later chunk's candidate replacing an earlier chunk's at equal
    depth (the first-listed rule held only inside a chunk). Two triangles cover the same
    pixels at the same depth, each in a chunk of its own (a chunk of one pixel row holds one
    triangle): the first listed must win every pixel, whichever of them is first."""
    import tangent_unit.scenes.raster as raster
    xy = np.array([[0.0, 0.0], [8.0, 0.0], [0.0, 8.0]] * 2)
    tris = np.array([[0, 1, 2], [3, 5, 4]])             # the second of the other winding
    depth = np.full(6, 0.25)
    monkeypatch.setattr(raster, "CHUNK_ROWS", 1)
    for order in ([0, 1], [1, 0]):
        frags = rasterize(xy, depth, tris[order], 8, 8)
        assert len(frags.pixels) == 36             # the centres with c + r + 1 <= 8: 8+7+...+1
        assert (frags.triangles == 0).all()
    # Nearer still wins across chunks, listed first or not.
    nearer = np.r_[np.full(3, 0.5), np.full(3, 0.25)]
    assert (rasterize(xy, nearer, tris, 8, 8).triangles == 1).all()
