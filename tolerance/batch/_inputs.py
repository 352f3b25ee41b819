"""The files of a batch: glob patterns, folders and a manifest CSV, in a stable order."""

from __future__ import annotations

import csv
import glob
import io
import os

from reference import InvalidInputError

__all__ = ["expand_inputs", "read_manifest", "POINT_SUFFIXES"]

#: the files a folder contributes (the formats :func:`tolerance.read_points` reads)
POINT_SUFFIXES = (".csv", ".dat", ".ds", ".npy", ".txt", ".xyz")


def read_manifest(path) -> list[str]:
    """The files listed in a manifest CSV, in its order.

    The column named ``path`` (any case) of a header row, else the first column of every
    row; blank rows and rows whose first cell starts with ``#`` are skipped.  A relative
    path is relative to the manifest's folder.

    Parameters
    ----------
    path : str or os.PathLike

    Returns
    -------
    list of str

    Examples
    --------
    >>> import os, tempfile
    >>> d = tempfile.mkdtemp()
    >>> m = os.path.join(d, "parts.csv")
    >>> with open(m, "w") as fh:
    ...     _ = fh.write("part,path\\nA7,a.csv\\n# scrapped\\nB2,/data/b.npy\\n")
    >>> [p.replace(d, "D") for p in read_manifest(m)]
    ['D/a.csv', '/data/b.npy']
    """
    path = os.fspath(path)
    if os.path.isdir(path):
        raise InvalidInputError(f"--manifest {path}: is a directory, not a CSV file")
    with open(path, "rb") as fh:
        raw = fh.read()
    try:
        text = raw.decode("utf-8-sig")
    except UnicodeDecodeError as exc:
        raise InvalidInputError(f"--manifest {path}: not UTF-8 text ({exc.reason} at byte "
                                f"{exc.start})") from None
    rows = [r for r in csv.reader(io.StringIO(text))
            if r and any(c.strip() for c in r) and not r[0].lstrip().startswith("#")]
    column = 0
    if rows:
        header = [c.strip().lower() for c in rows[0]]
        if "path" in header:
            column = header.index("path")
            rows = rows[1:]
    base = os.path.dirname(path)
    out = []
    for number, row in enumerate(rows, 1):
        cell = row[column].strip() if column < len(row) else ""
        if not cell:
            raise InvalidInputError(f"--manifest {path}: row {number} has no path")
        out.append(cell if os.path.isabs(cell) else os.path.join(base, cell))
    if not out:
        raise InvalidInputError(f"--manifest {path}: lists no file")
    return out


def _folder(path) -> list[str]:
    names = sorted(n for n in os.listdir(path)
                   if not n.startswith(".") and os.path.splitext(n)[1].lower() in POINT_SUFFIXES)
    return [os.path.join(path, n) for n in names if os.path.isfile(os.path.join(path, n))]


def expand_inputs(patterns=(), manifest=None) -> list[str]:
    """The files of a batch, each once, in the order given.

    Each entry of ``patterns`` is an existing file (kept as given), a folder (its files
    with a suffix of :data:`POINT_SUFFIXES`, not hidden ones, sorted; not recursive), or
    a glob pattern (``*``, ``?``, ``[...]``; ``**`` crosses folders; the files it matches,
    sorted: a pattern that matches no file is an error).  A name that is none of these is
    kept: its record will say that it cannot be read.  ``manifest`` adds the files of
    :func:`read_manifest`.  A file named twice (after :func:`os.path.normpath`) is kept at
    its first place.

    Parameters
    ----------
    patterns : iterable of str
    manifest : str, optional

    Returns
    -------
    list of str

    Examples
    --------
    >>> import os, tempfile
    >>> d = tempfile.mkdtemp()
    >>> for n in ("b.csv", "a.csv", "notes.md"):
    ...     open(os.path.join(d, n), "w").close()
    >>> [os.path.basename(p) for p in expand_inputs([d, os.path.join(d, "*.csv")])]
    ['a.csv', 'b.csv']
    """
    found = []
    for pattern in patterns:
        pattern = os.fspath(pattern)
        if os.path.isdir(pattern):
            found.extend(_folder(pattern))
        elif os.path.lexists(pattern) or not glob.has_magic(pattern):
            found.append(pattern)
        else:
            hits = sorted(p for p in glob.glob(pattern, recursive=True) if os.path.isfile(p))
            if not hits:
                raise InvalidInputError(f"{pattern}: no file matches this pattern")
            found.extend(hits)
    if manifest is not None:
        found.extend(read_manifest(manifest))
    seen, out = set(), []
    for p in found:
        key = os.path.normpath(p)
        if key not in seen:
            seen.add(key)
            out.append(p)
    return out
