"""Fast reading of plain decimal CSV: the floats from pyarrow's CSV reader, the decimal text
kept as byte offsets and recovered row by row when asked for (docs/cli.md, "Input files").

Internal to :func:`tolerance.read_points`.  :func:`parse_fast` accepts only files it can
read with the same result as :func:`tolerance.io._text._parse_text` (the reference
implementation of the format) and returns ``None`` for every other file, which then goes
through ``_parse_text``: its messages (with line numbers) are the only error messages.

What is accepted
    After an optional byte-order mark, optional blank lines and an optional header line
    (the same rules as ``_parse_text``), a body of lines of at most ``MAX_LINE`` bytes made
    of the bytes ``0-9 . + - , ; space tab CR LF`` only (CR only before LF), with ``,`` or
    ``;`` between cells: plain decimals (no exponent, no quotes, no comments).  Such a cell
    has at most ``MAX_LINE`` characters, so its value is inside the supported magnitudes
    (``1e-99 <= |x| < 1e100`` or zero) and no cell limit of ``_parse_text`` can apply.
Why the floats are right
    Arrow's CSV reader converts with the fast_float algorithm (Lemire, *Number parsing at
    a gigabyte per second*, Software: Practice and Experience 51 (2021)), which returns the
    correctly rounded (round half to even) double, the same value as Python's ``float``;
    ``tests/test_io_fast.py`` checks that on hard cases near halfway points.  It refuses
    every cell that is not ``[+-]?(digits[.digits]|.digits)`` once letters are excluded.
Why the text is right
    The cells of row ``i`` are cut from its line (``starts[i]`` to the next LF) and
    stripped, exactly as ``_parse_text`` cuts them.  For a regular file the bytes are not
    kept: the SHA-256 of every ``BLOCK``-byte block is, and a recovered line is taken from
    blocks whose digest is checked again, so the text is the text that was read or an
    error says that the file changed.

What :class:`reference.PointSet` is given, and what it could offer
    Today's PointSet takes any sequence of rows as ``text`` (it uses ``len``, ``text[i]``
    and iteration) and :class:`DecimalRows` is one; it asks ``text.exponent_rows()``
    where a text knows where its exponents are (validation then reads only those rows).
    :class:`tolerance.LoadedPoints` answers :meth:`~reference.PointSet.sha256` with the
    digest computed here on the bytes (the same value: ``tests/test_io_fast.py``).  Three
    additions would make this official rather than a subclass's: a documented text
    protocol (``__len__``, ``__getitem__(i) -> tuple of str``, optional
    ``exponent_rows()``); a ``text_sha256`` constructor argument (the hash is an identity
    check, not part of any proof, so a reader may compute it); and ``exact_many(idx)``,
    the exact rows of many points at once (a verifier asks ``exact(i)`` point by point:
    about 660 rows in a 1e6-point circle run, each a separate read of its block).
"""

from __future__ import annotations

import hashlib
import os
import re
import threading

import numpy as np

from ._rows import BLOCK, MAX_LINE, DecimalRows
from ._text import _INTEGER, _NONFINITE, _cell_text, _is_number, _refuse_foreign_digits, \
    _Fail, _split, _split_auto

__all__ = ["DecimalRows", "parse_fast", "MIN_BYTES"]

#: tolerance.report._rounding.FULL_PRECISION_DIGITS (a cell with this many significant
#: digits is a float at full precision; the count stops there)
FULL_PRECISION_DIGITS = 15
#: files smaller than this are read by ``_parse_text`` (importing pyarrow costs more)
MIN_BYTES = 1 << 20
# chunk of the vectorised passes over the body (bounded temporaries)
_CHUNK = 1 << 22

_BOM = b"\xef\xbb\xbf"
_ALLOWED = b"0123456789.+-,; \t\r\n"
_CANON = bytes.maketrans(b";", b",")
_NEWLINES = re.compile(rb"\n{2,}")
# characters str.splitlines() breaks lines at, other than LF (a header line with one of
# them is left to _parse_text)
_OTHER_BREAKS = "\r\x0b\x0c\x1c\x1d\x1e\x85\u2028\u2029"


# --------------------------------------------------------------------------- parsing

def _head(data: bytes, start: int):
    """The first two non-blank lines after ``start``: [(content, offset of the line)], or
    None when the head needs ``_parse_text`` (comments, quotes, other line breaks, not
    UTF-8, or too many blank lines)."""
    out = []
    pos = start
    for _ in range(1000):
        if pos >= len(data) or len(out) == 2:
            return out
        nl = data.find(b"\n", pos)
        end = len(data) if nl < 0 else nl
        try:
            line = data[pos:end].decode("utf-8")
        except UnicodeDecodeError:
            return None
        if line.endswith("\r"):
            line = line[:-1]
        if any(ch in line for ch in _OTHER_BREAKS) or any(ch in line for ch in "#\"'"):
            return None
        if line.strip():
            out.append((line.strip(), pos))
        pos = end + 1
    return None


def parse_fast(data: bytes, *, ds: bool, path: str | None = None):
    """Read ``data`` like ``_parse_text`` when it is a plain decimal CSV, else ``None``.

    Parameters
    ----------
    data : bytes
        The whole file.
    ds : bool
        The file is named ``.ds`` (always left to ``_parse_text``).
    path : str, optional
        A regular file the bytes came from: the text is then re-read from it, guarded by
        block digests, and ``data`` is not kept.

    Returns
    -------
    tuple or None
        ``("text", values, rows, notes)`` with ``rows`` a :class:`DecimalRows`.

    Examples
    --------
    >>> fmt, values, rows, notes = parse_fast(b"x,y\\n1.5,2\\n-3,0.25\\n", ds=False)
    >>> values.tolist(), rows[1], rows.exponent, notes
    ([[1.5, 2.0], [-3.0, 0.25]], ('-3', '0.25'), -2, ['line 1 read as a header: x, y'])
    >>> parse_fast(b"1 2\\n3 4\\n", ds=False) is None   # white space: left to _parse_text
    True
    """
    if ds:
        return None
    start = 3 if data.startswith(_BOM) else 0
    head = _head(data, start)
    if not head:
        return None
    first = head[0][0]
    if _INTEGER.match(first) and len(head) > 1 and len(_split_auto(head[1][0])) >= 2:
        return None  # a point count: the .ds layout
    sep = ";" if ";" in first else "," if "," in first else None
    if sep is None:
        return None
    notes = []
    cells0 = [_cell_text(c) for c in _split(first, sep)]
    body = head[0][1]
    if not any(_is_number(c) or _NONFINITE.match(c) for c in cells0):
        if len(head) < 2:
            return None
        try:
            for j, c in enumerate(cells0, start=1):
                _refuse_foreign_digits(c, j, 1, None)
        except _Fail:
            return None
        if len(_split(head[1][0], sep)) != len(cells0):
            return None
        line = data.count(b"\n", 0, head[0][1]) + 1
        notes.append(f"line {line} read as a header: {', '.join(cells0)}")
        body = head[1][1]
    ncols = len(_split(data[body:data.find(b"\n", body) % (len(data) + 1)]
                       .decode("ascii", "replace"), sep))
    regular = path is not None and os.path.isfile(path)
    # the hashes in other threads (hashlib and pyarrow release the GIL): their wall time
    # overlaps the scan and the parse on a machine with a free core
    digests = _background(_digests, data) if regular else None
    got = _scan(data, body, sep)
    if got is None:
        return None
    starts, exponent, empty, digits = got
    n = starts.shape[0]
    psha = _background(_points_sha256, data, body, n, ncols, sep, empty)
    values = _floats(data, body, n, ncols, sep)
    psha = psha()
    if values is None:
        return None
    if regular:
        rows = DecimalRows(starts, ncols, sep.encode(), path=path, digests=digests(),
                           size=len(data), points_sha256=psha, exponent=exponent)
    else:
        rows = DecimalRows(starts, ncols, sep.encode(), data=data, points_sha256=psha,
                           exponent=exponent)
    # for the reading resolution (tolerance.report._rounding.reading_resolution)
    rows.digits, rows.decade = digits, _largest_decade(values)
    if ncols == 3:  # a constant column may be dropped (dim=2): its facts, while the bytes are here
        for j in range(3):
            if values[0, j] == values[:, j].min() == values[:, j].max():
                rows._dropped[j] = _without_column(data, body, n, sep, j)
    return "text", values, rows, notes


def _scan(data: bytes, body: int, sep: str):
    """One pass over the bytes: the allowed bytes, line starts, the line lengths and the
    finest decimal place; None when the body needs ``_parse_text``."""
    arr = np.frombuffer(data, dtype=np.uint8)
    starts = []
    # 4 bytes an offset when they fit (a 1e6-row file: 4 MB less than int64)
    offset = np.int32 if len(data) < 2**31 else np.int64
    max_frac = 0
    digits = 0  # significant digits of a cell: exact from 15 on, else a bound below 15
    empty = False
    pos = body
    while pos < len(data):
        stop = min(len(data), pos + _CHUNK)
        if stop < len(data):  # end the chunk after a line feed
            nl = data.rfind(b"\n", pos, stop)
            if nl < 0:
                return None  # a line longer than a chunk
            stop = nl + 1
        a = arr[pos:stop]
        if data[pos:stop].translate(None, _ALLOWED):  # a byte outside the alphabet
            return None
        lf = np.flatnonzero(a == 10)
        if data.find(b"\r", pos, stop) >= 0:
            cr = np.flatnonzero(a == 13)
            nxt = cr + 1
            if nxt[-1] >= a.shape[0] or not np.all(a[nxt] == 10):
                return None  # a CR that is not before a LF
        line_start = np.concatenate(([0], lf + 1))
        line_end = np.concatenate((lf, [a.shape[0]]))
        if line_start[-1] == a.shape[0]:  # the chunk ends with a LF
            line_start, line_end = line_start[:-1], line_end[:-1]
        length = line_end - line_start
        if length.size and int(length.max()) > MAX_LINE:
            return None
        content = length - (a[np.maximum(line_end - 1, 0)] == 13)
        keep = content > 0
        starts.append((line_start[keep] + pos).astype(offset))
        empty = empty or not keep.all()
        blanks = (data.find(b"\r", pos, stop) >= 0 or data.find(b" ", pos, stop) >= 0
                  or data.find(b"\t", pos, stop) >= 0)
        max_frac = max(max_frac, _max_fraction_digits(a, ord(sep), blanks))
        if digits < FULL_PRECISION_DIGITS:  # once a cell has 15 digits the text is binary
            longest = _longest_cell(a, ord(sep))
            if longest >= FULL_PRECISION_DIGITS:  # the first lines usually settle it
                head = data.rfind(b"\n", pos, min(stop, pos + (1 << 16))) + 1 - pos
                longest = _significant_digits(a[:head]) if head > 0 else 0
                if longest < FULL_PRECISION_DIGITS:
                    longest = _significant_digits(a)
            digits = max(digits, longest)
        pos = stop
    starts = np.concatenate(starts) if starts else np.zeros(0, dtype=offset)
    if starts.shape[0] == 0:
        return None
    return starts, -max_frac, empty, digits


def _digests(data: bytes) -> bytes:
    """The SHA-256 of every ``BLOCK``-byte block of ``data``, one after the other."""
    view, sha = memoryview(data), hashlib.sha256
    return b"".join([sha(view[k:k + BLOCK]).digest() for k in range(0, len(data), BLOCK)])


def _background(fn, *args):
    """Run ``fn(*args)`` in a thread; the returned function joins it and gives the result
    (or raises its exception)."""
    box = {}

    def work():
        try:
            box["value"] = fn(*args)
        except BaseException as exc:  # pragma: no cover - re-raised in the caller
            box["error"] = exc

    t = threading.Thread(target=work, name="tolerance-read", daemon=True)
    t.start()

    def join():
        t.join()
        if "error" in box:  # pragma: no cover
            raise box["error"]
        return box["value"]
    return join


def _longest_cell(a, sep: int) -> int:
    """The most bytes between two separators or line feeds in ``a`` (whole lines): at least
    the significant digits of every cell."""
    cuts = np.flatnonzero((a == sep) | (a == 10))
    if not cuts.size:
        return int(a.shape[0])
    gaps = np.diff(cuts) - 1
    return int(max(cuts[0], a.shape[0] - 1 - cuts[-1], gaps.max() if gaps.size else 0))


def _significant_digits(a) -> int:
    """The most significant digits of a plain decimal cell in the bytes ``a`` (whole
    lines): from the cell's first nonzero digit to its end, the point not counted."""
    nz = np.flatnonzero((a >= 49) & (a <= 57))
    if not nz.size:
        return 0
    # a cell ends at a byte that is not a digit, a point or a sign
    ends = np.append(np.flatnonzero(((a < 48) | (a > 57)) & (a != 46) & (a != 43)
                                    & (a != 45)), a.shape[0])
    cell = np.searchsorted(ends, nz)
    first = nz[np.concatenate(([True], cell[1:] != cell[:-1]))]
    end = ends[np.searchsorted(ends, first)]
    dots = np.append(np.flatnonzero(a == 46), a.shape[0])
    point_after = dots[np.searchsorted(dots, first)] < end
    return int((end - first - point_after).max())


def _largest_decade(values) -> int:
    """The decade ``L`` (``10**L <= |x| < 10**(L+1)``) of the largest magnitude of the
    values, 0 when all are zero; exact for the decimals of fewer than 15 significant
    digits the values were read from (they round-trip through float64, so rounding keeps
    them on their side of every power of ten)."""
    top = float(np.abs(values).max()) if values.size else 0.0
    if not top > 0:
        return 0
    k = int(np.floor(np.log10(top)))
    while k > -400 and float(f"1e{k}") > top:
        k -= 1
    while float(f"1e{k + 1}") <= top:
        k += 1
    return k


def _max_fraction_digits(a, sep: int, blanks: bool) -> int:
    """The most digits after a decimal point in the bytes ``a`` (plain decimals, whole
    lines; ``blanks``: spaces, tabs or CR among them): for each point, the distance to the
    next non-digit."""
    dots = np.flatnonzero(a == 46)
    if not dots.size:
        return 0
    if blanks:
        other = np.flatnonzero((a < 48) | (a > 57))
        nxt = np.searchsorted(other, dots, side="right")
        after = np.append(other, a.shape[0])[nxt]
        return int((after - dots).max()) - 1
    # usually one point a cell: then the cell ends (separators, line feeds) pair up with
    # the points and the next non-digit after a point is its cell's end
    other = np.flatnonzero((a == sep) | (a == 10))
    if other.shape[0] == dots.shape[0] - 1 or (
            other.shape[0] == dots.shape[0] and other[-1] != a.shape[0] - 1):
        other = np.append(other, a.shape[0])
    if (other.shape[0] == dots.shape[0] and np.all(other > dots)
            and np.all(dots[1:] > other[:-1])):
        return int((other - dots).max()) - 1
    other = np.flatnonzero((a < 48) | (a > 57))
    nxt = np.searchsorted(other, dots, side="right")
    after = np.append(other, a.shape[0])[nxt]
    return int((after - dots).max()) - 1


def _floats(data: bytes, body: int, n: int, ncols: int, sep: str):
    """The (n, ncols) float64 values from pyarrow's CSV reader, or None when it refuses a
    cell or the rows differ from the lines counted."""
    import pyarrow as pa
    import pyarrow.csv as pcsv

    names = [f"c{j}" for j in range(ncols)]
    read = pcsv.ReadOptions(column_names=names, use_threads=True)
    parse = pcsv.ParseOptions(delimiter=sep, quote_char=False, double_quote=False,
                              escape_char=False, newlines_in_values=False,
                              ignore_empty_lines=True)
    convert = pcsv.ConvertOptions(column_types={c: pa.float64() for c in names},
                                  null_values=[], strings_can_be_null=False,
                                  quoted_strings_can_be_null=False, check_utf8=False)
    out = np.empty((n, ncols), dtype=np.float64)
    r = 0
    try:
        reader = pcsv.open_csv(pa.BufferReader(pa.py_buffer(memoryview(data)[body:])),
                               read_options=read, parse_options=parse,
                               convert_options=convert)
        for batch in reader:
            k = batch.num_rows
            if batch.num_columns != ncols or r + k > n:
                return None
            for j in range(ncols):
                col = batch.column(j)
                if col.null_count:
                    return None
                # the data buffer itself (Array.to_numpy() here costs ~3x the array in RSS)
                out[r:r + k, j] = np.frombuffer(col.buffers()[1], dtype=np.float64, count=k,
                                                offset=8 * col.offset)
            r += k
    except (pa.ArrowInvalid, pa.ArrowTypeError, ValueError):
        return None
    if r != n or not np.isfinite(out).all():
        return None
    return out


def _points_sha256(data: bytes, body: int, n: int, ncols: int, sep: str, empty: bool) -> str:
    """:meth:`reference.PointSet.sha256` of the text: ``"{n}x{d}:text:"`` then the rows'
    stripped cells joined by ``,`` and the rows by LF, computed on the bytes (blanks and
    CR deleted, ``;`` read as ``,``, empty lines dropped)."""
    h = hashlib.sha256(f"{n}x{ncols}:text:".encode())
    end = len(data)
    while end > body and data[end - 1] in b"\r\n\t ":
        end -= 1
    view = memoryview(data)[body:end]
    plain = (sep == "," and data.find(b" ", body) < 0 and data.find(b"\t", body) < 0
             and data.find(b"\r", body) < 0 and not empty)
    if plain:
        h.update(view)  # the body is its canonical text: hashed in place
        return h.hexdigest()
    pos, first = body, True
    while pos < end:
        stop = min(end, pos + _CHUNK)
        if stop < end:
            stop = data.rfind(b"\n", pos, stop) + 1 or stop
        piece = _NEWLINES.sub(b"\n", data[pos:stop].translate(_CANON, b" \t\r")).strip(b"\n")
        if piece:
            if not first:
                h.update(b"\n")
            h.update(piece)
            first = False
        pos = stop
    return h.hexdigest()


def _without_column(data: bytes, body: int, n: int, sep: str, j: int):
    """``(same, points_sha256, exponent)`` of the text with column ``j`` of three left
    out: whether its cells are all the same text, and the hash and finest decimal place of
    the two kept columns; ``(False, None, None)`` (not known: the rows are read) for a
    body with blanks or CR, or a line without exactly two separators."""
    unknown = (False, None, None)
    if any(data.find(c, body) >= 0 for c in (b" ", b"\t", b"\r")):
        return unknown
    arr = np.frombuffer(data, dtype=np.uint8)
    h = hashlib.sha256(f"{n}x2:text:".encode())
    first, same, max_frac, code = None, True, 0, ord(sep)
    pos, rows, started = body, 0, False
    while pos < len(data):
        stop = min(len(data), pos + _CHUNK)
        if stop < len(data):
            stop = data.rfind(b"\n", pos, stop) + 1
        a = arr[pos:stop]
        lf = np.flatnonzero(a == 10)
        start = np.concatenate(([0], lf + 1))
        end = np.concatenate((lf, [a.shape[0]]))
        keep = end > start
        start, end = start[keep], end[keep]
        seps = np.flatnonzero(a == code)
        if seps.shape[0] != 2 * start.shape[0]:
            return unknown
        seps = seps.reshape(-1, 2)
        if not (np.all(seps[:, 0] > start) and np.all(seps[:, 1] < end)):
            return unknown
        # the cell's bytes and, for the hash, the range cut out with one separator
        lo = (start, seps[:, 0] + 1, seps[:, 1] + 1)[j]
        hi = (seps[:, 0], seps[:, 1], end)[j]
        cut_lo, cut_hi = (lo, seps[:, 0], seps[:, 1])[j], (hi + 1, hi, hi)[j]
        width = hi - lo
        if first is None:
            first = bytes(a[lo[0]:hi[0]])
        if same:
            same = bool(np.all(width == len(first))) and bool(np.all(
                a[lo[:, None] + np.arange(len(first))] == np.frombuffer(first, np.uint8)))
        marks = np.zeros(a.shape[0] + 1, dtype=np.int8)
        marks[cut_lo] = 1
        marks[cut_hi] -= 1
        kept = a[np.cumsum(marks[:-1], dtype=np.int8) == 0]
        max_frac = max(max_frac, _max_fraction_digits(kept, code, False))
        piece = _NEWLINES.sub(b"\n", kept.tobytes().translate(_CANON)).strip(b"\n")
        if piece:
            if started:
                h.update(b"\n")
            h.update(piece)
            started = True
        rows += start.shape[0]
        pos = stop
    if rows != n:
        return unknown
    return same, h.hexdigest(), -max_frac
