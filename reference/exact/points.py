"""The input as data: :class:`PointSet` (exact rational view, floats, hash) and
:func:`validate_points`, the one validation every public entry point goes through.

A measured point set reaches us either as binary floats (numpy arrays: every float64 *is*
an exact rational, so the floats are the data) or as decimal text (CSV, NIST ``.ds``): then
the decimals are the data and the float64 values are only their nearest approximations.
:class:`PointSet` carries both, so that a verifier can decide every comparison on the
input exactly as given.

Float filters
-------------
The verifiers first decide comparisons in float64 with an error bound proved from the IEEE
754 model (round to nearest: ``fl(a op b) = (a op b)(1 + d)`` with ``|d| <= u = 2**-53``),
and fall back to :class:`fractions.Fraction` only for the few comparisons the bound leaves
open.  The bound used for a squared distance is derived in :func:`sqdist_error_bound`.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from decimal import Decimal
from fractions import Fraction
import hashlib
import math
from typing import Sequence

import numpy as np

from reference._errors import InvalidInputError
from reference.exact.numbers import MAX_COORDINATE, MIN_COORDINATE, U
from reference.exact.passes import column_ranges, finite_range


@dataclass(frozen=True, eq=False)
class PointSet:
    """Points as float64 plus, when they came as text, the exact decimal text.

    Parameters
    ----------
    values : ndarray, shape (n, d)
        Nearest float64 values (correctly rounded from the text when ``text`` is given).
    text : tuple of tuple of str, optional
        The decimal text of every coordinate as given.  ``None`` means the floats are exact.
    source : str, optional
        Where the points came from (file name), for messages and reports.

    Examples
    --------
    >>> ps = PointSet([[0.5, 1.0], [2.0, 3.0]], text=(("0.5", "1"), ("2", "3.0")))
    >>> ps.n, ps.dim, ps.exact_floats
    (2, 2, False)
    >>> PointSet([[0.1, 0.0]]).exact(0)[0] == Fraction(1, 10)   # the float 0.1 is not 1/10
    False
    """

    values: np.ndarray
    text: tuple[tuple[str, ...], ...] | None = None
    source: str | None = None
    _frac_cache: dict = field(default_factory=dict, repr=False, compare=False)

    def __post_init__(self):
        v = np.asarray(self.values, dtype=np.float64)
        if v.ndim != 2:
            raise InvalidInputError(f"points must be a 2-D array (n, d); got shape {v.shape}")
        if not v.flags.c_contiguous:
            v = np.ascontiguousarray(v)
        v = v.view()  # a read-only view: the caller's own array keeps its flags
        v.setflags(write=False)
        object.__setattr__(self, "values", v)
        if self.text is not None and len(self.text) != v.shape[0]:
            raise InvalidInputError("PointSet text and values differ in length")

    @property
    def n(self) -> int:
        """Number of points."""
        return int(self.values.shape[0])

    @property
    def dim(self) -> int:
        """Number of coordinates per point (2 or 3)."""
        return int(self.values.shape[1])

    @property
    def exact_floats(self) -> bool:
        """True when the float64 values are the data themselves (no decimal text).

        Examples
        --------
        >>> PointSet([[1.0, 2.0]]).exact_floats, PointSet([[1.0, 2.0]], (("1", "2"),)).exact_floats
        (True, False)
        """
        return self.text is None

    def exact(self, i: int) -> tuple[Fraction, ...]:
        """Exact rational coordinates of point ``i``: the decimal text read exactly, or the
        binary value of the float.

        Parameters
        ----------
        i : int
            0-based point index.

        Returns
        -------
        tuple of Fraction

        Examples
        --------
        >>> PointSet([[0.1, 2.0]], text=(("0.1", "2"),)).exact(0)
        (Fraction(1, 10), Fraction(2, 1))
        >>> PointSet([[0.5, 2.0]]).exact(0)
        (Fraction(1, 2), Fraction(2, 1))
        """
        i = int(i)
        got = self._frac_cache.get(i)
        if got is None:
            if self.text is None:
                got = tuple(Fraction(float(c)) for c in self.values[i])
            else:
                got = tuple(Fraction(Decimal(c)) for c in self.text[i])
            self._frac_cache[i] = got
        return got

    def representation_error(self) -> float:
        """Upper bound on ``|float value - exact value|`` over every coordinate.

        Zero for float input; half an ulp of the largest magnitude for decimal text read with
        Python's correctly rounded ``float()`` (bounded by ``u * max|x|``, ``u = 2**-53``).

        Returns
        -------
        float

        Examples
        --------
        >>> PointSet([[4.0, 0.0]]).representation_error()
        0.0
        >>> PointSet([[4.0, 0.0]], (("4", "0"),)).representation_error() == 4 * 2.0**-53
        True
        """
        if self.text is None or self.n == 0:
            return 0.0
        got = self._frac_cache.get("rep_err")
        if got is None:
            m = float(np.max(np.abs(self.values)))
            got = self._frac_cache["rep_err"] = U * m if m > 0 else 0.0
        return got

    def extent(self) -> float:
        """The diagonal of the bounding box of the points (every coordinate): the data's
        size, on which every slack of the verifiers is based (never on a claim).

        Returns
        -------
        float

        Examples
        --------
        >>> PointSet([[0.0, 0.0], [3.0, 4.0]]).extent()
        5.0
        >>> PointSet([[0.0, 0.0, 0.0], [2.0, 3.0, 6.0]]).extent()
        7.0
        """
        xmin, xmax, ymin, ymax = self.bbox()
        if self.values.shape[1] == 2:
            return math.hypot(xmax - xmin, ymax - ymin)
        got = self._frac_cache.get("extent")
        if got is None:
            v = self.values
            lo, hi = self.column_ranges()
            got = self._frac_cache["extent"] = math.hypot(
                xmax - xmin, ymax - ymin, *(float(hi[j] - lo[j]) for j in range(2, v.shape[1])))
        return got

    def bbox(self) -> tuple[float, float, float, float]:
        """(xmin, xmax, ymin, ymax) of the float values (cached).

        Returns
        -------
        tuple of float

        Examples
        --------
        >>> PointSet([[0.0, 5.0], [2.0, -1.0]]).bbox()
        (0.0, 2.0, -1.0, 5.0)
        """
        got = self._frac_cache.get("bbox")
        if got is None:
            lo, hi = self.column_ranges()
            got = self._frac_cache["bbox"] = (float(lo[0]), float(hi[0]),
                                              float(lo[1]), float(hi[1]))
        return got

    def column_ranges(self) -> tuple[np.ndarray, np.ndarray]:
        """``(lo, hi)``: the minimum and maximum of every column of the float values
        (cached, read-only arrays); one compiled pass for large arrays
        (:func:`reference.exact.passes.column_ranges`), comparisons only, so exact.

        Returns
        -------
        tuple of two numpy.ndarray

        Examples
        --------
        >>> lo, hi = PointSet([[0.0, 5.0, 1.0], [2.0, -1.0, 1.0]]).column_ranges()
        >>> lo.tolist(), hi.tolist()
        ([0.0, -1.0, 1.0], [2.0, 5.0, 1.0])
        """
        got = self._frac_cache.get("columns")
        if got is None:
            got = column_ranges(self.values)
            for a in got:
                a.setflags(write=False)
            self._frac_cache["columns"] = got
        return got

    def set_bbox(self, box) -> None:
        """Record the (xmin, xmax, ymin, ymax) a caller computed in its own pass (it must be
        the true bounding box: the float filters rely on it).

        Parameters
        ----------
        box : sequence of 4 floats

        Examples
        --------
        >>> ps = PointSet([[0.0, 5.0], [2.0, -1.0]])
        >>> ps.set_bbox((0, 2, -1, 5)); ps.bbox()
        (0.0, 2.0, -1.0, 5.0)
        """
        self._frac_cache["bbox"] = tuple(float(t) for t in box)

    def prefetch_sha256(self) -> None:
        """Start computing :meth:`sha256` in a background thread (hashlib releases the GIL
        on large buffers, so on a multi-core machine the digest costs no wall time while the
        solver runs); :meth:`sha256` joins it.  A no-op for small data.

        Examples
        --------
        >>> ps = PointSet(np.zeros((200_000, 2)))
        >>> ps.prefetch_sha256()
        >>> ps.sha256() == PointSet(np.zeros((200_000, 2))).sha256()
        True
        """
        if "sha256" in self._frac_cache or "sha256_thread" in self._frac_cache:
            return
        if self.values.size < 200_000:
            return
        import threading

        def work():
            self._frac_cache["sha256"] = self._sha256()

        t = threading.Thread(target=work, name="tolerance-sha256", daemon=True)
        self._frac_cache["sha256_thread"] = t
        t.start()

    def sha256(self) -> str:
        """SHA-256 of the data (cached): the shape and, for decimal input, the decimal text
        as given (rows joined by newlines, cells by commas); otherwise the float64 values
        (little-endian, C order).

        Returns
        -------
        str
            64 hexadecimal digits.

        Examples
        --------
        >>> import hashlib
        >>> want = hashlib.sha256(b"1x2:" + np.array([1.0, 2.0], "<f8").tobytes()).hexdigest()
        >>> PointSet([[1.0, 2.0]]).sha256() == want
        True
        >>> PointSet([[1.0, 2.0]], (("1", "2"),)).sha256() == PointSet([[1.0, 2.0]], (("1.0", "2"),)).sha256()
        False
        """
        t = self._frac_cache.pop("sha256_thread", None)
        if t is not None:
            t.join()
        got = self._frac_cache.get("sha256")
        if got is None:
            got = self._frac_cache["sha256"] = self._sha256()
        return got

    def _sha256(self) -> str:
        h = hashlib.sha256()
        h.update(f"{self.values.shape[0]}x{self.values.shape[1]}:".encode())
        if self.text is not None:
            # decimal data: the decimals are the data (two texts with the same floats differ)
            h.update(b"text:")
            h.update("\n".join(",".join(row) for row in self.text).encode())
        else:
            # the buffer itself (no copy): hashlib then releases the GIL while it hashes
            h.update(memoryview(np.ascontiguousarray(self.values, dtype="<f8")).cast("B"))
        return h.hexdigest()

    def __len__(self) -> int:
        return self.n


def as_point_set(points, *, name: str = "points") -> PointSet:
    """Wrap ``points`` (a :class:`PointSet`, an array of numbers, or rows of decimal
    strings, Decimals or Fractions) as a :class:`PointSet` without losing exactness."""
    if isinstance(points, PointSet):
        return points
    if isinstance(points, np.ndarray) and points.dtype.kind in "fiub":
        return PointSet(np.asarray(points, dtype=np.float64))
    rows = points if isinstance(points, Sequence) else list(points)
    if rows and isinstance(rows[0], (Sequence, np.ndarray)) and not isinstance(rows[0], str):
        first = rows[0][0] if len(rows[0]) else None
        if isinstance(first, (str, Decimal, Fraction)):
            text = tuple(tuple(_as_text(c) for c in row) for row in rows)
            # float(Decimal) is correctly rounded (it goes through the decimal string) and,
            # unlike Fraction(Decimal), stays fast for an absurd exponent
            try:
                values = np.array([[float(Decimal(c)) for c in row] for row in text],
                                  dtype=np.float64)
            except ArithmeticError:
                raise InvalidInputError(f"{name} must contain numbers only") from None
            return PointSet(values, text)
    try:
        arr = np.asarray(points, dtype=np.float64)
    except (TypeError, ValueError) as exc:
        raise InvalidInputError(f"{name} must be numbers of shape (n, d); {exc}") from None
    return PointSet(arr)


def _as_text(c) -> str:
    if isinstance(c, Fraction):
        d = Decimal(c.numerator) / Decimal(c.denominator)
        if Fraction(d) != c:
            raise InvalidInputError(f"coordinate {c} has no finite decimal expansion")
        return str(d)
    return str(c).strip()


_INT_EXACT = 2**53


def validate_points(points, *, dim: int | tuple[int, ...] = 2, min_points: int = 1,
                    min_distinct: int | None = None, name: str = "points") -> PointSet:
    """Turn array-like ``points`` into a validated :class:`PointSet` or raise.

    Parameters
    ----------
    points : array_like, shape (n, d), or PointSet
        Numbers (ints are promoted to float64; ints beyond 2**53 keep their exact value
        as text), or rows of decimal strings.
    dim : int or tuple of int
        Allowed number of columns.
    min_points : int
        Minimum number of rows.
    min_distinct : int, optional
        Minimum number of distinct points (duplicates are allowed but do not count).
    name : str
        Argument name used in messages.

    Returns
    -------
    PointSet

    Raises
    ------
    InvalidInputError
        Naming the shape received, the row of the first NaN or inf, or the count needed.

    Examples
    --------
    >>> ps = validate_points([[0, 1], [1, 0], [0, -1]])
    >>> ps.values.dtype, ps.n
    (dtype('float64'), 3)
    >>> validate_points([[0, 1], [float("nan"), 0]])
    Traceback (most recent call last):
    ...
    reference._errors.InvalidInputError: points: row 1 is not finite (nan, 0.0); every coordinate must be a finite number
    """
    dims = (dim,) if isinstance(dim, int) else tuple(dim)
    if isinstance(points, PointSet):
        ps = points
    else:
        if isinstance(points, (str, bytes)):
            raise InvalidInputError(f"{name} must be an array of shape (n, d), not a string")
        arr = points if isinstance(points, np.ndarray) else None
        if arr is None:
            try:
                arr = np.asarray(points)
            except (TypeError, ValueError) as exc:
                raise InvalidInputError(
                    f"{name} must be a rectangular array of numbers; {exc}") from None
        if arr.dtype.kind in "iu" and arr.size and int(np.max(np.abs(arr.astype(object)))) >= _INT_EXACT:
            text = tuple(tuple(str(int(c)) for c in row) for row in arr.reshape(arr.shape[0], -1))
            ps = PointSet(arr.astype(np.float64), text)
        elif arr.dtype.kind in "fiub":
            if arr.ndim != 2:
                raise InvalidInputError(
                    f"{name} must have shape (n, {'|'.join(map(str, dims))}); got shape {arr.shape}")
            ps = PointSet(arr.astype(np.float64, copy=False))
        elif arr.dtype.kind in "OUS":
            try:
                ps = as_point_set(points, name=name)
            except (ValueError, ArithmeticError) as exc:
                raise InvalidInputError(f"{name} must contain numbers only; {exc}") from None
        else:
            raise InvalidInputError(f"{name} must contain numbers; got dtype {arr.dtype}")
    v = ps.values
    if v.ndim != 2 or v.shape[1] not in dims:
        raise InvalidInputError(
            f"{name} must have shape (n, {'|'.join(map(str, dims))}); got shape {v.shape}")
    got = finite_range(v) if v.size else None  # compiled, for large arrays
    if (got is not None and not got[0]) or (got is None and not np.isfinite(v).all()):
        # (the fast checks first: .all(axis=1) is ~30x slower)
        finite = np.isfinite(v).all(axis=1)
        row = int(np.argmin(finite))
        raise InvalidInputError(
            f"{name}: row {row} is not finite ({', '.join(repr(float(c)) for c in v[row])}); "
            "every coordinate must be a finite number", row=row)
    if v.size:
        if got is None:
            a = np.abs(v)
            big = float(a.max())
            small = float(np.min(a, initial=np.inf, where=a > 0))
        else:
            big, small = got[1], got[2]
        if big > MAX_COORDINATE or small < MIN_COORDINATE:
            a = np.abs(v)
            bad = a > MAX_COORDINATE if big > MAX_COORDINATE else (a > 0) & (a < MIN_COORDINATE)
            row = int(np.argmax(bad.any(axis=1)))
            raise InvalidInputError(
                f"{name}: row {row} has a coordinate of magnitude "
                f"{float(a[row][bad[row]][0]):.3g}; coordinates below 1e-150 / above 1e150 "
                "(other than 0) are not supported", row=row)
        if ps.text is not None and not ps._frac_cache.get("text_range"):
            _check_text_range(ps, name)  # once per PointSet: its text does not change
            ps._frac_cache["text_range"] = True
    if ps.n < min_points:
        raise InvalidInputError(
            f"{name}: at least {min_points} points are needed; got {ps.n}")
    if min_distinct is not None and min_distinct > 1:
        k = np.unique(v, axis=0).shape[0]
        if k < min_distinct:
            raise InvalidInputError(
                f"{name}: at least {min_distinct} distinct points are needed; got {k} distinct "
                f"among {ps.n}")
    return ps


def _check_text_range(ps: PointSet, name: str) -> None:
    """Decimal text whose float is 0 but whose value is not (``1e-400``), or whose exponent
    is so large that exact arithmetic on it would not end: refused like out-of-range
    floats.  Only cells with an exponent are inspected (plain decimals are in range once
    their float is); a text that knows which rows have one (``exponent_rows()``, as
    :class:`tolerance.io`'s rows cut from a file's bytes) names them, else every row is
    looked at."""
    rows = getattr(ps.text, "exponent_rows", None)
    for row in (rows() if rows is not None else range(len(ps.text))):
        cells = ps.text[row]
        for c in cells:
            if "e" not in c and "E" not in c:
                continue
            try:
                d = Decimal(c)
            except ArithmeticError:
                raise InvalidInputError(f"{name}: row {row}: {c[:40]!r} is not a number",
                                        row=row) from None
            if not d.is_finite():
                raise InvalidInputError(f"{name}: row {row} is not finite ({c[:40]})", row=row)
            if d == 0:
                continue
            mag = d.adjusted()  # exponent of the leading digit
            if mag > 150 or mag < -151 or (mag == -151 and abs(d) < Decimal("1e-150")):
                raise InvalidInputError(
                    f"{name}: row {row} has the coordinate {c[:40]}; coordinates below 1e-150 / "
                    "above 1e150 (other than 0) are not supported", row=row)
