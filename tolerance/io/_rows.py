"""The decimal text of a file's points as row byte offsets: :class:`DecimalRows`, cut from
the file's bytes when a row is asked for (the fast CSV path, ``_fast.py``, builds it).

For a regular file the bytes are not kept: the SHA-256 of every ``BLOCK``-byte block is,
and a row is taken only from blocks whose digest is checked again (docs/cli.md, "Input
files").
"""

from __future__ import annotations

import hashlib
import os
import threading
from collections import OrderedDict
from collections.abc import Sequence

import numpy as np  # noqa: F401 (the examples use it)

from reference import InvalidInputError

__all__ = ["DecimalRows", "MAX_LINE", "BLOCK"]

#: longest line (bytes, CR included) of a file read by the fast path
MAX_LINE = 100
#: block size of the digests that guard the re-reading of a regular file
BLOCK = 1 << 13


class DecimalRows(Sequence):
    """The decimal text of every point of a file: ``rows[i]`` is the tuple of the cells of
    point ``i`` as written (stripped), cut from the file's bytes when asked for.

    A :class:`collections.abc.Sequence` of tuples of str, equal to the tuple of tuples
    ``_parse_text`` builds, so :class:`reference.PointSet` uses it as its ``text``.

    Parameters
    ----------
    starts : ndarray of int32 or int64
        Byte offset of the first byte of every row's line.
    ncols : int
        Cells per line.
    sep : bytes
        ``b","`` or ``b";"``.
    data : bytes, optional
        The file's bytes (kept for standard input and streams).
    path : str, optional
        A regular file to re-read rows from, guarded by ``digests``.
    digests : bytes, optional
        SHA-256 of every ``BLOCK``-byte block of the file, one after the other.
    size : int, optional
        The file's size in bytes.
    cols : tuple of int, optional
        The columns kept (a dropped constant column), all by default.
    points_sha256 : str, optional
        :meth:`reference.PointSet.sha256` of this text, computed from the bytes.
    exponent : int, optional
        The smallest decimal exponent of a cell (``-3`` for ``"1.250"``).

    Examples
    --------
    >>> rows = DecimalRows(np.array([0, 8]), 2, b",", data=b"1.5, -2\\n0;3,4.25\\n")
    >>> len(rows), rows[1], rows[-1] == ("0;3", "4.25")
    (2, ('0;3', '4.25'), True)
    >>> rows == (("1.5", "-2"), ("0;3", "4.25"))
    True
    """

    def __init__(self, starts, ncols, sep, *, data=None, path=None, digests=None, size=None,
                 cols=None, points_sha256=None, exponent=None):
        self._starts = starts
        self._ncols = int(ncols)
        self._sep = sep.decode("ascii")
        self._data = data
        self._path = path  # as given, for messages
        self._open = os.path.abspath(path) if path is not None else None  # a chdir is harmless
        self._fd = None
        self._digests = digests
        self._size = len(data) if data is not None else size
        self._cols = tuple(cols) if cols is not None else None
        self.points_sha256 = points_sha256
        self.exponent = exponent
        # the significant digits of the longest cell (exact from 15 on, else a bound below
        # 15) and the largest magnitude's decade (set by the reader, tolerance.io._fast;
        # tolerance.report._rounding.reading_resolution)
        self.digits = self.decade = None
        self._blocks = OrderedDict()
        self._lock = threading.Lock()
        # column -> (its cells all the same text, points_sha256 and exponent without it)
        self._dropped = {}

    def __getstate__(self):  # picklable (a process pool, dask): without the lock and cache
        state = dict(self.__dict__)
        del state["_lock"], state["_blocks"], state["_fd"]
        return state

    def __setstate__(self, state):
        self.__dict__.update(state, _blocks=OrderedDict(), _lock=threading.Lock(), _fd=None)

    def __del__(self):
        fd = getattr(self, "_fd", None)
        if fd is not None:
            try:
                os.close(fd)
            except OSError:  # pragma: no cover
                pass

    def __len__(self) -> int:
        return int(self._starts.shape[0])

    def __getitem__(self, i):
        if isinstance(i, slice):
            return tuple(self[k] for k in range(*i.indices(len(self))))
        n = len(self)
        i = int(i)
        if i < 0:
            i += n
        if not 0 <= i < n:
            raise IndexError(f"row {i} out of range for {n} rows")
        cells = [c.strip() for c in self._line(int(self._starts[i]), i).split(self._sep)]
        if self._cols is not None:
            return tuple(cells[j] for j in self._cols)
        return tuple(cells)

    def __iter__(self):
        # rows a few thousand at a time from one read of their bytes (blocks checked once)
        n, sep, cols = len(self), self._sep, self._cols
        for a in range(0, n, 4096):
            starts = self._starts[a:a + 4096].tolist()
            lo = starts[0]
            buf = self._span(lo, min(self._size, starts[-1] + MAX_LINE + 1), a)
            e = buf.find(b"\n", starts[-1] - lo)
            text = buf[:e if e >= 0 else len(buf)].decode("ascii")
            lines = [t for t in text.split("\n") if t and t != "\r"]
            if len(lines) != len(starts):  # pragma: no cover - the offsets are the lines'
                raise AssertionError("row offsets and lines differ")
            if " " in text or "\t" in text or "\r" in text:
                rows = [tuple(c.strip() for c in t.split(sep)) for t in lines]
            else:
                rows = [tuple(t.split(sep)) for t in lines]
            if cols is not None:
                rows = [tuple(r[j] for j in cols) for r in rows]
            yield from rows

    def _span(self, lo: int, hi: int, i: int) -> bytes:
        """The bytes ``lo`` to ``hi`` of the file (row ``i`` for messages)."""
        if self._data is not None:
            return self._data[lo:hi]
        k0, k1 = lo // BLOCK, (hi - 1) // BLOCK
        got = b"".join(self._block(k, i, cache=False) for k in range(k0, k1 + 1))
        return got[lo - k0 * BLOCK:hi - k0 * BLOCK]

    def __eq__(self, other):
        if isinstance(other, (DecimalRows, tuple, list)):
            return len(self) == len(other) and all(a == tuple(b) for a, b in zip(self, other))
        return NotImplemented

    __hash__ = None

    def __repr__(self) -> str:
        return f"DecimalRows({len(self)} rows of {len(self._cols or range(self._ncols))} cells)"

    def exponent_rows(self):
        """Indices of the rows with a cell in exponent notation: none (the fast path reads
        plain decimals only).

        Returns
        -------
        tuple of int

        Examples
        --------
        >>> DecimalRows(np.array([0]), 1, b",", data=b"1\\n").exponent_rows()
        ()
        """
        return ()

    def select(self, cols) -> "DecimalRows":
        """The same rows with only the columns ``cols`` (in that order).

        Parameters
        ----------
        cols : sequence of int

        Returns
        -------
        DecimalRows

        Examples
        --------
        >>> DecimalRows(np.array([0]), 3, b",", data=b"1,2,3\\n").select((0, 2))[0]
        ('1', '3')
        """
        base = self._cols if self._cols is not None else tuple(range(self._ncols))
        facts = None
        if self._cols is None and len(cols) == self._ncols - 1:
            gone = set(base) - set(cols)
            facts = self._dropped.get(gone.pop()) if len(gone) == 1 and (
                list(cols) == sorted(cols)) else None
        new = DecimalRows(self._starts, self._ncols, self._sep.encode(), data=self._data,
                          path=self._path, digests=self._digests, size=self._size,
                          cols=tuple(base[j] for j in cols),
                          points_sha256=facts[1] if facts else None,
                          exponent=facts[2] if facts else None)
        if facts:  # the whole file's digits: at least those of the kept columns
            new.digits, new.decade = self.digits, self.decade
        new._blocks, new._lock = self._blocks, self._lock
        return new

    def same_text(self, j: int):
        """True when every cell of column ``j`` is the same text (then the same decimal),
        ``None`` when not known without reading every row.

        Parameters
        ----------
        j : int

        Returns
        -------
        True or None

        Examples
        --------
        >>> rows = DecimalRows(np.array([0, 6]), 3, b",", data=b"1,2,0\\n3,4,0\\n")
        >>> rows.same_text(2), rows.same_text(0)
        (None, None)
        """
        facts = self._dropped.get(j) if self._cols is None else None
        return True if facts and facts[0] else None

    def column(self, j: int) -> list[str]:
        """Every cell of column ``j`` (of the columns kept), in row order.

        Parameters
        ----------
        j : int

        Returns
        -------
        list of str

        Examples
        --------
        >>> DecimalRows(np.array([0, 4]), 2, b",", data=b"1,2\\n3,4\\n").column(1)
        ['2', '4']
        """
        return [row[j] for row in self]

    # ------------------------------------------------------------------ the bytes of a line
    def _line(self, s: int, i: int) -> str:
        if self._data is not None:
            e = self._data.find(b"\n", s)
            raw = self._data[s:e if e >= 0 else len(self._data)]
        else:
            raw = self._from_file(s, i)
        return raw.decode("ascii")

    def _from_file(self, s: int, i: int) -> bytes:
        stop = min(self._size, s + MAX_LINE + 1)
        got = b"".join(self._block(k, i) for k in range(s // BLOCK, (stop - 1) // BLOCK + 1))
        off = s - (s // BLOCK) * BLOCK
        e = got.find(b"\n", off)
        return got[off:e if e >= 0 else len(got)]

    def _block(self, k: int, i: int, cache: bool = True) -> bytes:
        with self._lock:  # the text may be read from two threads (a background hash)
            got = self._blocks.get(k)
            if got is not None:
                self._blocks.move_to_end(k)
                return got
        try:
            with self._lock:  # one descriptor, opened on first use: a row is one pread
                if self._fd is None:
                    self._fd = os.open(self._open, os.O_RDONLY | getattr(os, "O_BINARY", 0))
                fd = self._fd
            if hasattr(os, "pread"):
                got = os.pread(fd, BLOCK, k * BLOCK)
            else:  # pragma: no cover - Windows
                with open(self._open, "rb") as fh:
                    fh.seek(k * BLOCK)
                    got = fh.read(BLOCK)
        except OSError as exc:
            raise InvalidInputError(
                f"{self._path}: cannot be read again to recover the decimal text of row {i} "
                f"({exc.strerror or exc})") from None
        if hashlib.sha256(got).digest() != self._digests[32 * k:32 * k + 32]:
            raise InvalidInputError(
                f"{self._path}: the file changed after it was read (bytes {k * BLOCK} to "
                f"{k * BLOCK + BLOCK - 1} differ); the decimal text of row {i} cannot be "
                "recovered: evaluate the file again")
        if cache:
            with self._lock:
                self._blocks[k] = got
                if len(self._blocks) > 64:
                    self._blocks.popitem(last=False)
        return got
