"""Reading a drill image and finding its sub-pixel edges (the first step of
:func:`tolerance.drill.measure_drill_image`).

Edges
    Canny (scikit-image, ``sigma``) gives edge pixels; each is moved along its gradient
    direction to the maximum of the gradient magnitude, found by a parabola through the
    logarithms of three magnitudes sampled (bilinearly) at ``-1, 0, +1`` pixel along the
    gradient (exact for the Gaussian gradient profile of a blurred step; the log variant of
    Devernay's 1995 sub-pixel Canny refinement).
    The curvature bias of gradient-maximum edges is undone from a local quadratic fit to the
    neighbouring edge points (:func:`extract_edges`, ``curvature_correction``).
"""

from __future__ import annotations

import math

import numpy as np
import scipy.ndimage

from reference import InvalidInputError

from ._render import MAX_IMAGE_PIXELS

__all__ = ["read_image", "extract_edges", "refine_edges"]


def read_image(path) -> np.ndarray:
    """Grey-level image as float64 (RGB converted by luminance).

    Raises ``InvalidInputError`` for a file that is not an image, smaller than 16 x 16 or
    larger than :data:`tolerance.drill.MAX_IMAGE_PIXELS` (25 megapixels: refused from the
    header, before the pixels are decoded).

    Parameters
    ----------
    path : str or os.PathLike
        Any format Pillow reads (PNG, TIFF, BMP, ...).

    Returns
    -------
    numpy.ndarray
        2-D float64 grey levels (8-bit and 16-bit grey kept as they are; colour converted
        to Pillow's ``"L"`` luminance).

    Examples
    --------
    >>> import os, tempfile
    >>> from PIL import Image
    >>> f = os.path.join(tempfile.mkdtemp(), "g.png")
    >>> Image.fromarray(np.full((20, 30), 7, np.uint8)).save(f)
    >>> read_image(f).shape, float(read_image(f).max())
    ((20, 30), 7.0)
    """
    import warnings

    from PIL import Image
    too_big = (f"image {path}: larger than the {MAX_IMAGE_PIXELS} pixels (25 megapixels) "
               f"supported")
    try:
        with warnings.catch_warnings():
            # Pillow warns from 89 megapixels and refuses from 179: our limit is lower
            warnings.simplefilter("ignore", Image.DecompressionBombWarning)
            with Image.open(path) as im:
                w, h = im.size
                if w * h > MAX_IMAGE_PIXELS:
                    raise InvalidInputError(f"{too_big}; got {w} x {h}")
                im.load()
                if im.mode not in ("L", "I", "I;16", "F"):
                    im = im.convert("L")
                arr = np.asarray(im, dtype=np.float64)
    except Image.DecompressionBombError as exc:
        raise InvalidInputError(f"{too_big} ({exc})") from None
    except (OSError, ValueError, SyntaxError, EOFError) as exc:
        if isinstance(exc, InvalidInputError):
            raise
        raise InvalidInputError(f"image {path}: cannot be read as an image ({exc})") from None
    if arr.ndim != 2 or min(arr.shape) < 16:
        raise InvalidInputError(f"image {path}: must be a 2-D grey image of at least 16 x 16; "
                                f"got shape {arr.shape}")
    return arr


def extract_edges(image, *, sigma: float = 1.5, low: float = 0.1, high: float = 0.3,
                  curvature_correction: bool = True, return_blur: bool = False):
    """Sub-pixel edge points ``(x, y)`` of a grey image (x = column, y = row).

    Parameters
    ----------
    image : ndarray (h, w)
    sigma : float
        Gaussian smoothing of Canny and of the gradient used for refinement.
    low, high : float
        Hysteresis thresholds as fractions of the largest (Sobel) gradient magnitude.
    curvature_correction : bool
        Undo the curvature bias of gradient-maximum edges: a blurred edge of curvature
        ``k`` lies ``s^2 k / 2`` towards its centre of curvature, ``s^2`` the total blur
        variance (optics + smoothing), which is read off the measured gradient profiles
        (the log-parabola's curvature is ``-1/s^2``); ``k`` comes from a local quadratic fit
        to the neighbouring edge points.
    return_blur : bool
        Also return the estimated total blur ``s`` (pixels).

    Returns
    -------
    points : ndarray (n, 2)
    normals : ndarray (n, 2)
        Unit gradient directions (dark to bright).

    Examples
    --------
    >>> img = np.zeros((40, 40)); img[:, 20:] = 100.0
    >>> img = scipy.ndimage.gaussian_filter(img, 1.0)
    >>> p, _ = extract_edges(img)
    >>> bool(np.all(np.abs(p[:, 0] - 19.5) < 0.01))
    True
    """
    from skimage.feature import canny
    img = np.asarray(image, dtype=np.float64)
    if img.ndim != 2:
        raise InvalidInputError(f"image must be 2-D; got shape {img.shape}")
    sm = scipy.ndimage.gaussian_filter(img, sigma, mode="nearest")
    gy, gx = np.gradient(sm)
    mag = np.hypot(gx, gy)
    smag = np.hypot(scipy.ndimage.sobel(sm, 0), scipy.ndimage.sobel(sm, 1))
    top = float(smag.max())
    empty = (np.empty((0, 2)), np.empty((0, 2))) + ((0.0,) if return_blur else ())
    if top == 0:
        return empty
    edges = canny(img, sigma=sigma, low_threshold=low * top, high_threshold=high * top,
                  mode="nearest")
    ii, jj = np.nonzero(edges)
    keep = (ii > 1) & (jj > 1) & (ii < img.shape[0] - 2) & (jj < img.shape[1] - 2)
    keep &= mag[ii, jj] > 0
    ii, jj = ii[keep], jj[keep]
    if len(ii) == 0:
        return empty
    nx = gx[ii, jj] / mag[ii, jj]
    ny = gy[ii, jj] / mag[ii, jj]
    coords = lambda di: np.vstack([ii + di * ny, jj + di * nx])
    gm = scipy.ndimage.map_coordinates(mag, coords(-1.0), order=1)
    g0 = mag[ii, jj]
    gp = scipy.ndimage.map_coordinates(mag, coords(1.0), order=1)
    tiny = 1e-12 * top
    lm, l0, lp = (np.log(np.maximum(g, tiny)) for g in (gm, g0, gp))
    den = lm - 2.0 * l0 + lp
    with np.errstate(divide="ignore", invalid="ignore"):
        delta = np.where(den < 0, 0.5 * (lm - lp) / den, 0.0)
    ok = (np.abs(delta) <= 1.0) & (den < 0)
    pts = np.column_stack([(jj + delta * nx)[ok], (ii + delta * ny)[ok]])
    nrm = np.column_stack([nx[ok], ny[ok]])
    s2 = float(np.median(-1.0 / den[ok])) if ok.any() else 0.0
    if curvature_correction and len(pts) >= 5 and s2 > 0:
        kappa = _local_curvature(pts, nrm, radius=max(3.0, 2.0 * math.sqrt(s2)))
        pts = pts - (0.5 * s2 * kappa)[:, None] * nrm
    if return_blur:
        return pts, nrm, math.sqrt(max(s2, 0.0))
    return pts, nrm


def _local_curvature(p, nrm, radius, min_cos=0.5):
    """Signed curvature at each edge point from a quadratic fit ``w = c0 + c1 t + c2 t^2``
    to neighbours within ``radius`` (t along the tangent, w along the normal): ``2 c2``,
    positive when the centre of curvature is on the ``+normal`` side."""
    from scipy.spatial import cKDTree
    tree = cKDTree(p)
    nb = tree.query_ball_point(p, radius, return_sorted=False)
    cnt = np.fromiter((len(x) for x in nb), dtype=np.intp, count=len(p))
    src = np.repeat(np.arange(len(p)), cnt)
    dst = np.fromiter((j for x in nb for j in x), dtype=np.intp, count=int(cnt.sum()))
    same = (nrm[src] * nrm[dst]).sum(1) > min_cos        # same side of a thin feature
    src, dst = src[same], dst[same]
    d = p[dst] - p[src]
    n = nrm[src]
    t = d[:, 0] * -n[:, 1] + d[:, 1] * n[:, 0]
    w = d[:, 0] * n[:, 0] + d[:, 1] * n[:, 1]
    N = len(p)
    S = lambda v: np.bincount(src, weights=v, minlength=N)
    s0, s1, s2, s3, s4 = S(np.ones_like(t)), S(t), S(t * t), S(t ** 3), S(t ** 4)
    b0, b1, b2 = S(w), S(t * w), S(t * t * w)
    M = np.stack([np.stack([s0, s1, s2], -1), np.stack([s1, s2, s3], -1),
                  np.stack([s2, s3, s4], -1)], -2)
    b = np.stack([b0, b1, b2], -1)
    kappa = np.zeros(N)
    good = np.linalg.det(M) > 1e-9 * np.maximum(s4 * s0 * s2, 1e-300)
    good &= s0 >= 5
    if good.any():
        sol = np.linalg.solve(M[good], b[good][..., None])[..., 0]
        kappa[good] = 2.0 * sol[:, 2]
    return kappa


def refine_edges(image, points, normals, *, half_length: float = 4.0, half_width: float = 5.0,
                 curvature=None, sigma=None, levels=None, iterations: int = 8,
                 return_levels: bool = False):
    """Re-locate edge points by fitting a blurred step to the raw pixels around each.

    For each point ``p`` with unit normal ``n`` (dark to bright) and tangent ``t``, the
    pixels whose centres lie within ``|t . (q - p)| <= half_length`` and
    ``|n . (q - p)| <= half_width`` are fitted, by Gauss-Newton, with the model of a
    straight (or, with ``curvature`` ``k``, parabolic) edge blurred by a Gaussian PSF::

        I(q) = lo + (hi - lo) Phi((w - delta - k s^2 / 2) / sigma),
        w = n . (q - p),  s = t . (q - p)

    in the four unknowns ``lo, hi, delta, sigma`` (``Phi`` the standard normal
    distribution function; a pixel's box is folded into ``sigma``).  The point moves to
    ``p + delta n``.  The raw pixels carry no interpolation or gradient-discretisation
    bias, which limits gradient-maximum edges (:func:`extract_edges`) to about 0.07 px rms
    on oblique straight edges; the fit's error is the image noise averaged over
    ``2 half_length`` pixels of edge.

    Parameters
    ----------
    image : ndarray (h, w)
    points, normals : ndarray (n, 2)
        Edge points and unit normals, e.g. from :func:`extract_edges`.
    half_length, half_width : float, keyword-only
        Half size of the window along and across the edge, pixels.
    curvature : ndarray (n,), optional, keyword-only
        Signed curvature of the edge at each point (positive when it bends towards
        ``+n``); 0 when not given.
    sigma : float or ndarray (n,), optional, keyword-only
        Hold the blur at this value instead of fitting it (three unknowns instead of four:
        less noise in ``delta`` when the blur is known, e.g. from a first pass).
    levels : pair of ndarray (n,), optional, keyword-only
        Hold ``lo`` and ``hi`` at these values too (then ``delta`` is the only unknown:
        the grey levels, which vary slowly along an edge, can be smoothed over a longer
        stretch of it than the window).
    iterations : int, keyword-only
    return_levels : bool, keyword-only
        Also return ``(lo, hi)``.

    Returns
    -------
    points : ndarray (n, 2)
        The refined points.
    sigma : ndarray (n,)
        The fitted blur (pixels) at each point.
    levels : pair of ndarray (n,)
        With ``return_levels``: the fitted ``lo`` and ``hi``.

    Examples
    --------
    A vertical step at x = 19.3 area-sampled, blurred by 1 px and refined from 19.0:

    >>> from scipy.special import erf
    >>> x = np.arange(40.0)
    >>> col = 100 * (0.5 + 0.5 * erf((x - 19.3) / (np.sqrt(2) * np.hypot(1.0, 0.29))))
    >>> img = np.tile(col, (40, 1))
    >>> q, s = refine_edges(img, np.array([[19.0, 20.0]]), np.array([[1.0, 0.0]]))
    >>> round(float(q[0, 0]), 3), round(float(s[0]), 2)
    (19.3, 1.04)
    """
    from scipy.special import ndtr
    img = np.asarray(image, dtype=np.float64)
    p = np.asarray(points, dtype=np.float64).reshape(-1, 2)
    nrm = np.asarray(normals, dtype=np.float64).reshape(-1, 2)
    n = len(p)
    if n == 0:
        return p.copy(), np.empty(0)
    H, W = img.shape
    R = int(math.ceil(math.hypot(half_length, half_width)))
    oy, ox = np.mgrid[-R:R + 1, -R:R + 1]
    ci = np.rint(p[:, 1]).astype(np.intp)
    cj = np.rint(p[:, 0]).astype(np.intp)
    I = ci[:, None] + oy.ravel()[None, :]
    J = cj[:, None] + ox.ravel()[None, :]
    valid = (I >= 0) & (I < H) & (J >= 0) & (J < W)
    vals = img[np.clip(I, 0, H - 1), np.clip(J, 0, W - 1)]
    dx = J - p[:, :1]
    dy = I - p[:, 1:]
    w = dx * nrm[:, :1] + dy * nrm[:, 1:]
    s = -dx * nrm[:, 1:] + dy * nrm[:, :1]
    if curvature is not None:
        w = w - 0.5 * np.asarray(curvature, dtype=float)[:, None] * s * s
    use = (valid & (np.abs(s) <= half_length) & (np.abs(w) <= half_width)).astype(float)
    far = 0.5 * half_width
    dark = use * (w < -far)
    bright = use * (w > far)
    with np.errstate(invalid="ignore", divide="ignore"):
        lo = (vals * dark).sum(1) / dark.sum(1)
        hi = (vals * bright).sum(1) / bright.sum(1)
    lo = np.where(np.isfinite(lo), lo, vals.min(1))
    hi = np.where(np.isfinite(hi), hi, vals.max(1))
    fixed_levels = levels is not None
    if fixed_levels:
        lo = np.broadcast_to(np.asarray(levels[0], dtype=float), (n,)).copy()
        hi = np.broadcast_to(np.asarray(levels[1], dtype=float), (n,)).copy()
    delta = np.zeros(n)
    fixed = sigma is not None
    sig = np.broadcast_to(np.asarray(sigma, dtype=float), (n,)).copy() if fixed else np.full(n, 1.0)
    inv_sqrt2pi = 1.0 / math.sqrt(2.0 * math.pi)
    for _ in range(iterations):
        z = (w - delta[:, None]) / sig[:, None]
        e = ndtr(z)
        g = np.exp(-0.5 * z * z) * inv_sqrt2pi
        c = (hi - lo)[:, None]
        r = (vals - lo[:, None] - c * e) * use
        cols = [] if fixed_levels else [(1.0 - e) * use, e * use]
        cols.append(-c * g / sig[:, None] * use)
        if not fixed:
            cols.append(-c * g * z / sig[:, None] * use)
        jac = np.stack(cols, -1)
        jt = jac.transpose(0, 2, 1)
        A = jt @ jac + 1e-9 * np.eye(len(cols))
        b = (jt @ r[..., None])[..., 0]
        try:
            step = np.linalg.solve(A, b[..., None])[..., 0]
        except np.linalg.LinAlgError:
            break
        step = np.where(np.isfinite(step), step, 0.0)
        k = 0
        if not fixed_levels:
            lo += step[:, 0]
            hi += step[:, 1]
            k = 2
        delta = np.clip(delta + np.clip(step[:, k], -0.5, 0.5), -half_width / 2, half_width / 2)
        if not fixed:
            sig = np.clip(sig + np.clip(step[:, k + 1], -0.5, 0.5), 0.2, half_width / 2)
    if return_levels:
        return p + delta[:, None] * nrm, sig, (lo, hi)
    return p + delta[:, None] * nrm, sig
