"""The cotangent frame: the tangent frame built per pixel from screen-space derivatives of
position and UV, as renderers that store no tangents do (Christian Schüler, "Normal Mapping
Without Precomputed Tangents", 2013)::

    dp1 = dFdx(p); dp2 = dFdy(p); duv1 = dFdx(uv); duv2 = dFdy(uv)
    dp2perp = cross(dp2, N); dp1perp = cross(N, dp1)
    T = dp2perp * duv1.x + dp1perp * duv2.x
    B = dp2perp * duv1.y + dp1perp * duv2.y
    invmax = inversesqrt(max(dot(T, T), dot(B, B)))
    TBN = mat3(T * invmax, B * invmax, N)

T and B are the surface gradients of u and v (times the signed area
``D = N . (dp1 x dp2)``): the dual basis of dp/du, dp/dv, hence "cotangent". Where the UV
map of a triangle is orthogonal (a rotation with one scale per axis) they point along the
MikkTSpace T and B; where it is also of one scale (a similarity), the frame is the
MikkTSpace frame of the face. Elsewhere T and B are neither orthogonal nor of one length.
``T = N x (dp1 duv2.x - dp2 duv1.x)``: any two screen directions that span the triangle's
plane give the same frame up to a factor that invmax removes, so exact derivatives and a
GPU's quad differences (coarse or fine) give one frame, to rounding.

Sign conventions. Schüler writes OpenGL's: ``dFdy`` runs up the window, and the texture's
second coordinate up the image. Here rows run down (:mod:`scenes.raster`) and glTF's v runs
down the image (:mod:`scenes.mesh`), so :func:`cotangent_frame` hands Schüler's formula
``dp2 = -dp/drow`` and the coordinates ``(u, -v)``: a front-facing pixel has ``D > 0`` and B
points up the image, as glTF's ``B = w (N x T)`` does. Forgetting one of the two flips turns
T or B around (the map's x or y is read mirrored). A back-facing pixel (``D < 0``) gets T and
B both turned, as Schüler's shader has it.

L and V are brought into the frame by its rows, ``(T' . A, B' . A, N . A)`` with
``T' = T invmax``, ``B' = B invmax`` (``transpose(TBN) A``), then normalized, as the classic
path does (:func:`models.classic.classic_transform`, which this module runs on the
cotangent rows): :func:`scenes.shading.blinn_phong` takes unit vectors. This is not
Schüler's world-space shading, ``normalize(TBN n) . L``: the numerators agree
(``(TBN n) . L = n . (transpose(TBN) L)``) but the lengths divided by differ, so where the
rows are not orthonormal (a stretched or sheared UV map) even a flat map is lit
``N . L / |transpose(TBN) L|``, not ``N . L``.

Operations per pixel (:data:`COTANGENT_OPS`; a test counts them in an instrumented run):

==============  ===============  =========  ==========  =========  ===  ===
part            multiplications  additions  sqrt/rsqrt  divisions  max  ROM
==============  ===============  =========  ==========  =========  ===  ===
frame                        36         16           1          0    1    0
vector                       15          8           1          1    0    0
derivatives                   0         10           0          0    0    0
classic vector               15          8           1          1    0    0
unit vector                   8          4           0          0    0    1
==============  ===============  =========  ==========  =========  ===  ===

``frame`` is once per pixel (two cross products, T and B, their squared lengths, the max,
one reciprocal square root, the two scalings); ``vector`` once per vector and pixel (the
three rows, then the normalization: the classic path's own, a square root and a division
where a GPU would take one rsqrt). ``derivatives`` are the ten quad differences behind
``dFdx``/``dFdy`` of p and uv: free on a GPU (its quads make them), so not in ``frame``;
the negations of the sign conventions are free too (sign modifiers); the guard that
zeroes a frame without UV variation (where a GPU gives NaN) is not counted. The classic path's row
(shared/SPEC.md section 1) does not count its per-pixel frame (an interpolated T, B). The
unit's is formula (9).
"""


import numpy as np

from tangent_unit.models.classic import classic_transform
from tangent_unit.registry import did_you_mean
from .streams import view_projection

__all__ = ["DERIVATIVES", "COTANGENT_OPS", "screen_derivatives", "schuler_frame",
           "cotangent_frame", "cotangent_vectors"]

#: Operations per pixel of each part (the module docstring's table).
COTANGENT_OPS = {
    "frame": {"multiplications": 36, "additions": 16, "square_roots": 1, "divisions": 0,
              "comparisons": 1, "rom_reads": 0},
    "vector": {"multiplications": 15, "additions": 8, "square_roots": 1, "divisions": 1,
               "comparisons": 0, "rom_reads": 0},
    "derivatives": {"multiplications": 0, "additions": 10, "square_roots": 0, "divisions": 0,
                    "comparisons": 0, "rom_reads": 0},
    "classic_vector": {"multiplications": 15, "additions": 8, "square_roots": 1,
                       "divisions": 1, "comparisons": 0, "rom_reads": 0},
    "unit_vector": {"multiplications": 8, "additions": 4, "square_roots": 0, "divisions": 0,
                    "comparisons": 0, "rom_reads": 1},
}


def _corners(scene, streams):
    """Per covered pixel its triangle's corners: screen positions (k, 3, 2) in pixels,
    1 / w (k, 3), w (k, 3)."""
    mesh = scene.mesh
    corner = mesh.triangles[streams.triangle]
    p = mesh.positions[corner]
    clip = np.concatenate([p, np.ones(p.shape[:2] + (1,))], axis=2) \
        @ view_projection(scene.camera, streams.width / streams.height).T
    w = clip[..., 3]
    inv_w = 1.0 / w
    xy = np.stack([(clip[..., 0] * inv_w * 0.5 + 0.5) * streams.width,
                   (0.5 - clip[..., 1] * inv_w * 0.5) * streams.height], axis=2)
    return corner, xy, inv_w, w


def _screen_gradients(xy):
    """d b_i / d column and d b_i / d row of the screen-space barycentric coordinates,
    (k, 3) each (constant over a triangle)."""
    x, y = xy[..., 0], xy[..., 1]
    area = ((x[:, 1] - x[:, 0]) * (y[:, 2] - y[:, 0])
            - (y[:, 1] - y[:, 0]) * (x[:, 2] - x[:, 0]))[:, None]
    nxt, far = [1, 2, 0], [2, 0, 1]
    return (y[:, nxt] - y[:, far]) / area, (x[:, far] - x[:, nxt]) / area


def _exact(streams, bx, by, inv_w, w):
    """d lambda / d column and d lambda / d row of the perspective-correct weights at the
    pixel centre: lambda_i = b_i g_i / q with g = 1 / w, q = sum b_j g_j = 1 / sum lambda_j w_j.
    """
    lam = streams.weight
    depth = np.sum(lam * w, axis=1, keepdims=True)               # 1 / q

    def along(bd):
        gb = inv_w * bd
        return (gb - lam * np.sum(gb, axis=1, keepdims=True)) * depth

    return along(bx), along(by)


def _quad(streams, bx, by, inv_w, w):
    """The weights' fine differences within each aligned 2x2 quad, the partner pixel's
    centre evaluated on the same triangle's plane (a GPU's helper lane when that pixel is not
    this triangle's): ``lambda(odd) - lambda(even)`` along columns, then rows."""
    lam = streams.weight
    b = lam * w / np.sum(lam * w, axis=1, keepdims=True)          # screen barycentrics
    column = streams.pixels % streams.width
    row = streams.pixels // streams.width

    def along(bd, index):
        step = np.where(index % 2 == 0, 1.0, -1.0)[:, None]
        other = (b + bd * step) * inv_w
        other /= np.sum(other, axis=1, keepdims=True)
        return (other - lam) * step

    return along(bx, column), along(by, row)


#: The ways of taking the derivatives: name -> function of (streams, bx, by, 1/w, w)
#: giving the weights' derivatives along columns and rows.
DERIVATIVES = {"exact": _exact, "quad": _quad}


def screen_derivatives(scene, streams, *, derivatives="exact"):
    """The screen-space derivatives of the perspective-correct interpolated position and UV
    at each covered pixel's centre, from the triangle it sees (``streams.triangle``, the
    corner weights ``streams.weight``) and the clip-space corners
    (:func:`scenes.streams.view_projection`, as :func:`scenes.streams.pixel_streams`).

    ``derivatives="exact"`` gives the analytic derivatives (what a GPU's ``dFdx``/``dFdy``
    approximate); ``"quad"`` a GPU's fine differences within aligned 2x2 pixel quads. A GPU
    shades a quad per triangle: where the partner pixel is another triangle's or the
    background, a helper lane evaluates this triangle's interpolation there, off its edge.
    The exact derivative is the honest stand-in for that; ``"quad"`` computes the helper
    lane itself (this triangle's perspective-correct weights extrapolated to the partner's
    centre), for every partner. Both give the same frame (module docstring).

    Parameters
    ----------
    scene : Scene
    streams : PixelStreams, of ``scene`` (k pixels)

    Returns
    -------
    dp_dx, dp_dy : (k, 3) float64, per pixel to the right and per pixel down (a row)
    duv_dx, duv_dy : (k, 2) float64, the same for (u, v), glTF's v

    Raises
    ------
    ValueError
        ``derivatives`` is not one of :data:`DERIVATIVES`.
    """
    if derivatives not in DERIVATIVES:
        raise ValueError(f"`derivatives` must be one of {', '.join(map(repr, DERIVATIVES))}, "
                         f"not {derivatives!r}" + did_you_mean(derivatives, DERIVATIVES))
    corner, xy, inv_w, w = _corners(scene, streams)
    bx, by = _screen_gradients(xy)
    dx, dy = DERIVATIVES[derivatives](streams, bx, by, inv_w, w)
    # The weights' derivatives sum to 0: take the corners relative to the first, so that an
    # attribute equal at the three corners has derivative 0 exactly.
    p, uv = (a[corner][:, 1:] - a[corner][:, :1] for a in (scene.mesh.positions,
                                                           scene.mesh.uvs))
    dx, dy = dx[:, 1:], dy[:, 1:]
    return (np.einsum("kc,kcd->kd", dx, p), np.einsum("kc,kcd->kd", dy, p),
            np.einsum("kc,kcd->kd", dx, uv), np.einsum("kc,kcd->kd", dy, uv))


def _cross(a, b):
    # a x b on columns: six products, three differences.
    return np.stack([a[:, 1] * b[:, 2] - a[:, 2] * b[:, 1],
                     a[:, 2] * b[:, 0] - a[:, 0] * b[:, 2],
                     a[:, 0] * b[:, 1] - a[:, 1] * b[:, 0]], axis=1)


def _frame_dot(a, b):
    # a . b on columns: three products, two sums.
    return a[:, 0] * b[:, 0] + a[:, 1] * b[:, 1] + a[:, 2] * b[:, 2]


def schuler_frame(normal, dp1, dp2, duv1, duv2):
    """Schüler's formula as written, in OpenGL's conventions (``dp2``, ``duv2``: up the
    window; the texture's second coordinate up the image), one operation at a time.

    Parameters
    ----------
    normal : (k, 3) float64, unit N
    dp1, dp2 : (k, 3) float64, ``dFdx(p)``, ``dFdy(p)``
    duv1, duv2 : (k, 2) float64, ``dFdx(uv)``, ``dFdy(uv)``

    Returns
    -------
    t, b : (k, 3) float64, ``T * invmax``, ``B * invmax`` (the longer of unit length; not
        finite where the UVs do not vary)
    """
    dp2perp = _cross(dp2, normal)
    dp1perp = _cross(normal, dp1)
    t = dp2perp * duv1[:, :1] + dp1perp * duv2[:, :1]
    b = dp2perp * duv1[:, 1:] + dp1perp * duv2[:, 1:]
    invmax = np.power(np.maximum(_frame_dot(t, t), _frame_dot(b, b)), -0.5)[:, None]
    return t * invmax, b * invmax


def cotangent_frame(normal, dp_dx, dp_dy, duv_dx, duv_dy):
    """The cotangent frame in this project's conventions: :func:`schuler_frame` on
    :func:`screen_derivatives`' derivatives turned to OpenGL's (``dFdy = -d/drow``, the
    coordinates ``(u, -v)``).

    Parameters
    ----------
    normal : (k, 3) float64, unit N
    dp_dx, dp_dy : (k, 3) float64
    duv_dx, duv_dy : (k, 2) float64, (u, v) with glTF's v (down the image)

    Returns
    -------
    t, b : (k, 3) float64, the rows T', B' (B' up the image on a front-facing pixel); zero
        where the UVs do not vary (a triangle of zero UV area in both directions)
    """
    duv1 = np.stack([duv_dx[:, 0], np.negative(duv_dx[:, 1])], axis=1)
    duv2 = np.stack([np.negative(duv_dy[:, 0]), duv_dy[:, 1]], axis=1)
    with np.errstate(divide="ignore", invalid="ignore"):
        t, b = schuler_frame(normal, dp_dx, np.negative(dp_dy), duv1, duv2)
    bad = ~(np.isfinite(t).all(axis=1) & np.isfinite(b).all(axis=1))
    if bad.any():
        t[bad], b[bad] = 0.0, 0.0
    return t, b


def cotangent_vectors(scene, streams, *, derivatives="exact"):
    """L and V per pixel in the cotangent frame, as :func:`scenes.shading.classic_vectors`
    gives them in the MikkTSpace frame: each through the rows T', B', N, then normalized.

    Parameters
    ----------
    scene : Scene
    streams : PixelStreams, of ``scene``: m lights, k pixels
    derivatives : str, ``"exact"`` or ``"quad"`` (:func:`screen_derivatives`)

    Returns
    -------
    lights : (m, k, 3) float64
    view : (k, 3) float64

    Raises
    ------
    ValueError
        ``derivatives`` is not one of :data:`DERIVATIVES`.
    """
    dp_dx, dp_dy, duv_dx, duv_dy = screen_derivatives(scene, streams, derivatives=derivatives)
    t, b = cotangent_frame(streams.normal, dp_dx, dp_dy, duv_dx, duv_dy)
    m, k = streams.lights.shape[:2]
    a = np.concatenate([*streams.lights, streams.view])
    rows = [np.tile(v, (m + 1, 1)) for v in (t, b, streams.normal)]
    out = classic_transform(a, *rows)
    return out[:m * k].reshape(m, k, 3), out[m * k:]
