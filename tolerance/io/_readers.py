"""Reading measured points: CSV, whitespace text, ``.npy``, NIST ``.ds``; shipped examples.

Decimal text is the data: every coordinate read from text is kept verbatim in
:attr:`reference.PointSet.text` (the verifiers prove on those decimals) and its float64 value
is ``float(text)``, the correctly rounded nearest double.  ``.npy`` files hold binary floats
(or integers), which are exact as they stand.

Formats
-------
text (``.csv``, ``.txt``, ``.dat``, anything not listed below, and stdin)
    One point per line.  Cells are separated by ``,`` or ``;`` (the first data line decides:
    ``;`` if it has one, else ``,`` if it has one, else runs of white space).  ``#`` starts a
    comment (to the end of the line); blank lines are skipped.  The first line may be a header
    when *none* of its cells is a number.  Cells may be quoted (``"1.5"``).
``.npy``
    A 2-D float or integer array, read with ``allow_pickle=False``.
NIST ``.ds``
    The first line is the number of points (checked against the rows that follow), then one
    ``x y z`` row per point.  A text file read from stdin whose first data line is a lone
    integer followed by rows of two or more numbers is read the same way.

Planar reduction (``dim=2`` with 3-column data)
-----------------------------------------------
When exactly one coordinate column is constant (NIST's convention: the circle lies in a plane
parallel to a coordinate plane) that column is dropped and the other two are kept, in order,
with their exact text.  Otherwise the least-squares plane is fitted (SVD of the centred
points), the points are projected onto it with a right-handed orthonormal basis ``(u, v,
normal)`` and the result says so in :attr:`LoadedPoints.notes` and
:attr:`LoadedPoints.projection`.  Projected coordinates are float64 computations: they are the
data from then on (no decimal text), and a certificate is about them.
"""

from __future__ import annotations

import hashlib
import io
import json
import os
import sys
from dataclasses import dataclass, field
from decimal import Decimal
from importlib import resources
from typing import Any, Mapping

import numpy as np

from reference import InvalidInputError, PointSet

from . import _fast
from ._text import _Fail, _parse_text

__all__ = ["read_points", "load_example", "example_names", "LoadedPoints", "PlaneProjection"]

# Largest ratio (max out-of-plane distance) / (RMS in-plane distance from the centroid)
# accepted when 3-D points are projected onto their least-squares plane.  Roundness data
# measured in a tilted plane are far below it; points on a sphere or a cylinder are far above.
PLANARITY_LIMIT = 0.05

_AXES = "xyz"
_NPY_MAGIC = b"\x93NUMPY"

# name -> file in tolerance/data; add a line here to ship another example
_EXAMPLES = {
    "jywe1999": "jywe1999.json",
}


@dataclass(frozen=True)
class PlaneProjection:
    """How 3-D points were mapped onto their least-squares plane.

    A projected point ``(s, t)`` is the 3-D point ``origin + s * u + t * v``; the measured
    point is that plus its signed distance along ``normal``.

    Attributes
    ----------
    origin : tuple of float
        Centroid of the 3-D points.
    u, v, normal : tuple of float
        Right-handed orthonormal frame: ``u``, ``v`` span the plane.
    max_out_of_plane, rms_out_of_plane : float
        Largest and RMS absolute distance of the points from the plane.

    The normal is the singular vector of the centred points with the smallest singular value
    (total least squares), its largest component positive; ``u`` is the coordinate axis most
    nearly in the plane, projected onto it; ``v = normal x u``.

    Examples
    --------
    Four points on the plane ``z = x / 2``: the unit normal is ``(-1, 0, 2) / sqrt(5)``,
    ``u`` is the y axis (it lies in the plane) and ``v = normal x u = (-2, 0, -1) / sqrt(5)``,
    so ``(2, 0, 1)`` maps to ``(s, t) = (0, -sqrt(5))``:

    >>> import io
    >>> import numpy as np
    >>> from tolerance import read_points
    >>> ps = read_points(io.StringIO("2 0 1\\n0 1 0\\n-2 0 -1\\n0 -1 0\\n"), dim=2)
    >>> pr = ps.projection
    >>> np.allclose(pr.normal, np.array([-1, 0, 2]) / 5 ** 0.5), pr.u
    (True, (0.0, 1.0, 0.0))
    >>> np.allclose(ps.values[0], [0, -5 ** 0.5]), pr.max_out_of_plane < 1e-15
    (True, True)
    """

    origin: tuple[float, float, float]
    u: tuple[float, float, float]
    v: tuple[float, float, float]
    normal: tuple[float, float, float]
    max_out_of_plane: float
    rms_out_of_plane: float

    def to_3d(self, st) -> tuple[float, float, float]:
        """Map in-plane coordinates ``(s, t)`` back to 3-D: ``origin + s u + t v``.

        Parameters
        ----------
        st : pair of float
            In-plane coordinates, e.g. a fitted circle's centre.

        Returns
        -------
        tuple of float
            The 3-D point on the plane.

        Examples
        --------
        >>> import io
        >>> import numpy as np
        >>> from tolerance import read_points
        >>> ps = read_points(io.StringIO("2 0 1\\n0 1 0\\n-2 0 -1\\n0 -1 0\\n"), dim=2)
        >>> np.allclose(ps.projection.to_3d((0.0, -5 ** 0.5)), (2, 0, 1))
        True
        """
        s, t = (float(c) for c in st)
        o, u, v = (np.array(a) for a in (self.origin, self.u, self.v))
        return tuple(float(c) for c in o + s * u + t * v)

    def to_dict(self) -> dict:
        """The projection as JSON-ready data (the ``projection`` entry of the reports).

        Returns
        -------
        dict
            ``origin``, ``u``, ``v``, ``normal`` (lists), ``max_out_of_plane`` and
            ``rms_out_of_plane``.

        Examples
        --------
        >>> import io
        >>> from tolerance import read_points
        >>> ps = read_points(io.StringIO("2 0 1\\n0 1 0\\n-2 0 -1\\n0 -1 0\\n"), dim=2)
        >>> d = ps.projection.to_dict()
        >>> sorted(d), d["u"]
        (['max_out_of_plane', 'normal', 'origin', 'rms_out_of_plane', 'u', 'v'], [0.0, 1.0, 0.0])
        """
        return {"origin": list(self.origin), "u": list(self.u), "v": list(self.v),
                "normal": list(self.normal), "max_out_of_plane": self.max_out_of_plane,
                "rms_out_of_plane": self.rms_out_of_plane}


@dataclass(frozen=True, eq=False)
class LoadedPoints(PointSet):
    """A :class:`reference.PointSet` read from a file, with what was done to it.

    It *is* a PointSet (pass it to any solver or to :func:`reference.verify`); the extra
    attributes are for reports.

    Attributes
    ----------
    source : str
        File name, ``"<stdin>"``, or ``"example:NAME"``.
    format : str
        ``"text"``, ``"npy"``, ``"ds"`` or ``"example"``.
    input_sha256 : str
        SHA-256 of the input bytes exactly as read (for an example: of its JSON file).
    notes : tuple of str
        Human-readable notes (a dropped constant column, a projection, a header skipped).
    projection : PlaneProjection or None
        Set when 3-D points were projected onto their least-squares plane.
    dropped_column : str or None
        ``"x"``, ``"y"`` or ``"z"`` when a constant coordinate column was dropped.
    metadata : mapping
        For examples: citation and provenance from the data file.

    Examples
    --------
    >>> import hashlib, io
    >>> from reference import PointSet
    >>> from tolerance import read_points
    >>> raw = b"x,y\\n1,0\\n0,1\\n-1,0\\n"
    >>> ps = read_points(io.BytesIO(raw))
    >>> isinstance(ps, PointSet), ps.source, ps.format, ps.notes
    (True, '<stream>', 'text', ('line 1 read as a header: x, y',))
    >>> ps.input_sha256 == hashlib.sha256(raw).hexdigest()
    True
    >>> ps = read_points(io.StringIO("1 5 0\\n0 5 1\\n-1 5 0\\n"), dim=2)
    >>> ps.dropped_column, ps.values.tolist()
    ('y', [[1.0, 0.0], [0.0, 1.0], [-1.0, 0.0]])
    """

    format: str = "text"
    input_sha256: str = ""
    notes: tuple[str, ...] = ()
    projection: PlaneProjection | None = None
    dropped_column: str | None = None
    metadata: Mapping[str, Any] = field(default_factory=dict, repr=False)

    def _sha256(self) -> str:
        # a large CSV's text hash was computed on its bytes while reading (the same digest:
        # tests/test_io_fast.py compares it with PointSet's over the materialised text)
        got = getattr(self.text, "points_sha256", None)
        return got if got else super()._sha256()


def read_points(source, *, dim: int | None = None) -> LoadedPoints:
    """Read points from a file, ``"-"`` (stdin) or a binary/text file-like object.

    Parameters
    ----------
    source : str, os.PathLike or file-like
        A path (``.npy`` and ``.ds`` are recognised by their suffix; everything else is
        read as text), ``"-"`` for standard input, or an open file (bytes or text).
    dim : {None, 2, 3}, optional
        Number of coordinates wanted.  ``None`` keeps the file's columns as they are.
        ``2`` accepts 2-column data and reduces 3-column data to the plane (see the module
        notes: a constant column is dropped, else the least-squares plane is projected on).
        ``3`` requires 3 columns.

    Returns
    -------
    LoadedPoints
        A :class:`reference.PointSet` (exact decimal text kept) with ``source``,
        ``input_sha256``, ``notes`` and ``projection``.

    Raises
    ------
    InvalidInputError
        With a message naming the file, the 1-based line and the problem (empty file, ragged
        rows, a non-numeric cell, NaN or inf, a wrong column count, a ``.ds`` count that
        does not match); ``.row`` is the 0-based index of the offending point when one is
        to blame.

    Examples
    --------
    >>> import io
    >>> ps = read_points(io.StringIO("x,y\\n1.0,0\\n0,1.5  # a comment\\n-1,0\\n"))
    >>> ps.n, ps.text[1], ps.notes
    (3, ('0', '1.5'), ('line 1 read as a header: x, y',))
    >>> read_points(io.StringIO("1 2\\n3 four\\n"))
    Traceback (most recent call last):
    ...
    reference._errors.InvalidInputError: <stream>: line 2: cell 2 is not a number: 'four'
    """
    if dim not in (None, 2, 3):
        raise InvalidInputError(f"dim must be None, 2 or 3; got {dim!r}")
    name, data, suffix = _read_bytes(source)
    if len(data) >= _fast.MIN_BYTES:  # hashed in another thread while it is parsed
        sha = _fast._background(lambda: hashlib.sha256(data).hexdigest())
    else:
        sha = hashlib.sha256(data).hexdigest
    try:
        if suffix == ".npy" or data.startswith(_NPY_MAGIC):
            fmt, values, text, notes = "npy", *_parse_npy(data)
        else:
            got = None
            if len(data) >= _fast.MIN_BYTES:  # plain decimal CSV: floats parsed in C
                path = os.fspath(source) if isinstance(source, (str, os.PathLike)) else None
                got = _fast.parse_fast(data, ds=(suffix == ".ds"),
                                       path=None if path == "-" else path)
            fmt, values, text, notes = got or _parse_text(data, ds=(suffix == ".ds"))
        del data  # a regular file's rows are re-read from it, guarded by block digests
        values, text, more, projection, dropped = _reduce(values, text, dim)
    except _Fail as exc:
        where = f"{name}: line {exc.line}: " if exc.line is not None else f"{name}: "
        raise InvalidInputError(where + str(exc), row=exc.row) from None
    return LoadedPoints(values, text, name, format=fmt, input_sha256=sha(),
                        notes=tuple(notes) + tuple(more), projection=projection,
                        dropped_column=dropped)


def example_names() -> tuple[str, ...]:
    """Names accepted by :func:`load_example`, sorted.

    Returns
    -------
    tuple of str
        One name per dataset file shipped in ``tolerance/data``.

    Examples
    --------
    >>> example_names()
    ('jywe1999',)
    """
    return tuple(sorted(_EXAMPLES))


def load_example(name: str) -> LoadedPoints:
    """Points of a published dataset shipped with the package, exactly as printed.

    ``jywe1999``: the 39 roundness points of Jywe, Chen and Liu, *The min-max problem for
    evaluating the form error of a circle*, Measurement 26 (1999) 273-282, as printed in
    Appendix A of Cui, Che and Ye, *Circularity error evaluation using genetic algorithm*
    (seed 002).  Row ``k - 1`` is the paper's point ``k``.

    Parameters
    ----------
    name : str
        One of :func:`example_names`.

    Returns
    -------
    LoadedPoints
        ``source`` is ``"example:NAME"``, ``metadata`` holds the citation and provenance.

    Examples
    --------
    >>> ps = load_example("jywe1999")
    >>> ps.n, ps.text[0], ps.text[38]
    (39, ('1.0249', '0.0863'), ('0.9510', '-0.457'))
    >>> load_example("nope")
    Traceback (most recent call last):
    ...
    reference._errors.InvalidInputError: unknown example 'nope'; known examples: jywe1999
    """
    fname = _EXAMPLES.get(name) if isinstance(name, str) else None
    if fname is None:
        raise InvalidInputError(
            f"unknown example {name!r}; known examples: {', '.join(example_names())}")
    data = resources.files("tolerance").joinpath("data", fname).read_bytes()
    doc = json.loads(data.decode("utf-8"))
    cols = doc["columns"]
    text = tuple(tuple(str(p[c]) for c in cols) for p in doc["points"])
    values = np.array([[float(c) for c in row] for row in text], dtype=np.float64)
    meta = {k: v for k, v in doc.items() if k != "points"}
    cite = doc["citation"]["short"]
    return LoadedPoints(values, text, f"example:{name}", format="example",
                        input_sha256=hashlib.sha256(data).hexdigest(),
                        notes=(f"example {name!r}: {cite}",), metadata=meta)


# --------------------------------------------------------------------------- reading

def _read_bytes(source) -> tuple[str, bytes, str]:
    if isinstance(source, (str, os.PathLike)):
        path = os.fspath(source)
        if path == "-":
            stream = sys.stdin.buffer if hasattr(sys.stdin, "buffer") else sys.stdin
            data = stream.read()
            return "<stdin>", data if isinstance(data, bytes) else data.encode("utf-8"), ""
        if os.path.isdir(path):
            raise InvalidInputError(f"{path}: is a directory, not a file of points")
        with open(path, "rb") as fh:  # OSError (missing file, permission) reaches the CLI
            data = fh.read()
        return path, data, os.path.splitext(path)[1].lower()
    if hasattr(source, "read"):
        name = getattr(source, "name", None)
        name = name if isinstance(name, str) else "<stream>"
        data = source.read()
        if isinstance(data, str):
            data = data.encode("utf-8")
        if not isinstance(data, bytes):
            raise InvalidInputError(f"{name}: read() returned {type(data).__name__}, not bytes or str")
        return name, data, os.path.splitext(name)[1].lower() if name != "<stream>" else ""
    raise InvalidInputError(
        f"source must be a path, '-' (stdin) or a file-like object; got {type(source).__name__}")


def _parse_npy(data: bytes):
    try:
        arr = np.load(io.BytesIO(data), allow_pickle=False)
    except ValueError as exc:
        raise _Fail(f"not a readable .npy array without pickle ({exc})") from None
    except (OSError, EOFError) as exc:
        raise _Fail(f"not a valid .npy file ({exc})") from None
    if not isinstance(arr, np.ndarray):  # pragma: no cover - np.load of .npy gives arrays
        raise _Fail("not a .npy array")
    if arr.dtype.kind not in "fiu":
        raise _Fail(f"array dtype must be float or integer; got {arr.dtype}")
    if arr.ndim != 2:
        raise _Fail(f"array must have shape (n, d), one point per row; got shape {arr.shape}")
    if arr.shape[0] == 0:
        raise _Fail("empty file: the array has no points (shape {})".format(arr.shape))
    text = None
    if arr.dtype.kind == "f":
        values = arr.astype(np.float64)  # float16/32 -> float64 is exact
        bad = ~np.isfinite(values).all(axis=1)
        if bad.any():
            r = int(np.argmax(bad))
            raise _Fail(f"row {r + 1} (0-based index {r}) is not finite "
                        f"({', '.join(repr(float(c)) for c in values[r])})", row=r)
    else:
        big = int(np.max(np.abs(arr.astype(object)))) >= 2**53 if arr.size else False
        values = arr.astype(np.float64)
        if big:  # keep the exact integers as text
            text = tuple(tuple(str(int(c)) for c in row) for row in arr)
    return values, text, ()


# --------------------------------------------------------------------------- reduction

def _reduce(values, text, dim):
    ncols = values.shape[1]
    if dim is None or ncols == dim:
        return values, text, (), None, None
    if dim == 3 or ncols != 3:
        need = "3" if dim == 3 else "2 (or 3 for points in a plane)"
        raise _Fail(f"wrong column count: {need} coordinates per point are needed; "
                    f"got {ncols}", line=None)
    # dim == 2, three columns
    constant = []
    for j in range(3):
        col = values[:, j]
        # equal decimals have equal floats: the text is looked at only when the floats agree
        same = bool(np.all(col == col[0]))
        if same and text is not None:
            known = text.same_text(j) if isinstance(text, _fast.DecimalRows) else None
            if not known:
                cells = text.column(j) if isinstance(text, _fast.DecimalRows) else (
                    row[j] for row in text)
                same = len({Decimal(c) for c in cells}) == 1
        if same:
            constant.append(j)
    if len(constant) >= 2:
        names = " and ".join(_AXES[j] for j in constant)
        raise _Fail(f"{names} are constant in every row: the points lie on a line parallel "
                    f"to an axis (or coincide) and span no plane")
    if len(constant) == 1:
        j = constant[0]
        keep = [i for i in range(3) if i != j]
        kept = "(" + ", ".join(_AXES[i] for i in keep) + ")"
        const = text[0][j] if text is not None else repr(float(values[0, j]))
        note = (f"the {_AXES[j]} column is constant ({_AXES[j]} = {const}): dropped; "
                f"the points are read as {kept}")
        if isinstance(text, _fast.DecimalRows):
            new_text = text.select(keep)
        else:
            new_text = tuple((row[keep[0]], row[keep[1]]) for row in text) if text is not None else None
        return (np.ascontiguousarray(values[:, keep]), new_text, (note,), None, _AXES[j])
    try:
        proj, st = _project(values)
    except _Fail as exc:
        first = values[:, 0]
        if (values.shape[0] > 1 and np.all(first == np.round(first))
                and np.all(np.diff(first) > 0)):
            raise _Fail(f"{exc}; the first column looks like point numbers "
                        f"({first[0]:.0f}, {first[1]:.0f}, ...): remove it, points are "
                        f"read as x y or x y z") from None
        raise
    note = (f"the 3-D points were projected onto their least-squares plane (normal "
            f"{_fmt_vec(proj.normal)}, through {_fmt_vec(proj.origin)}); largest distance "
            f"from the plane {proj.max_out_of_plane:.3g}, RMS {proj.rms_out_of_plane:.3g}; "
            f"in-plane coordinates (s, t) along u = {_fmt_vec(proj.u)}, v = {_fmt_vec(proj.v)}")
    return st, None, (note,), proj, None


def _fmt_vec(v):
    return "(" + ", ".join(f"{c:.6g}" for c in v) + ")"


def _project(values):
    n = values.shape[0]
    if n < 3:
        raise _Fail(f"at least 3 points are needed to fit a plane to 3-D points; got {n}")
    c = values.mean(axis=0)
    d = values - c
    scale = float(np.max(np.abs(d)))
    if scale == 0:
        raise _Fail("all points coincide: they span no plane")
    _, s, vt = np.linalg.svd(d / scale, full_matrices=False)
    if s[1] <= 1e-12 * s[0]:
        raise _Fail("the 3-D points are collinear: they span no plane")
    normal = vt[2]
    k = int(np.argmax(np.abs(normal)))
    if normal[k] < 0:  # deterministic sign: the largest normal component positive
        normal = -normal
    axis = np.zeros(3)
    axis[int(np.argmin(np.abs(normal)))] = 1.0  # the coordinate axis most in the plane
    u = axis - (axis @ normal) * normal
    u /= np.linalg.norm(u)
    v = np.cross(normal, u)
    dist = d @ normal
    st = np.column_stack([d @ u, d @ v])
    rms_in = float(np.sqrt(np.mean(np.sum(st * st, axis=1))))
    max_out = float(np.max(np.abs(dist)))
    if max_out > PLANARITY_LIMIT * rms_in:
        raise _Fail(f"the 3-D points are not planar: the largest distance from their "
                    f"least-squares plane is {max_out:.3g}, {max_out / rms_in:.3g} of their "
                    f"RMS spread in the plane (limit {PLANARITY_LIMIT}); a circle needs "
                    f"points in one plane")
    proj = PlaneProjection(tuple(map(float, c)), tuple(map(float, u)), tuple(map(float, v)),
                           tuple(map(float, normal)), max_out,
                           float(np.sqrt(np.mean(dist * dist))))
    return proj, np.ascontiguousarray(st)
