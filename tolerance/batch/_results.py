"""The results file: JSON lines appended atomically, read back (and a torn last line
repaired) for ``--resume``."""

from __future__ import annotations

import json
import os
import stat

from reference import InvalidInputError

from ._evaluate import RECORD_SCHEMA

__all__ = ["ResultsFile", "read_results"]


def read_results(path, *, repair: bool = False) -> list[dict]:
    """The complete records of a results file, in file order.

    Every line but a last one without its ``\\n`` must be a ``tolerance.batch/1`` record
    (InvalidInputError naming the line otherwise: not a file this command wrote, or
    edited).  A last line without ``\\n`` is what a run killed during a write leaves (a
    prefix of a record): it is ignored, and with ``repair=True`` cut off the file (the
    complete lines before it are kept byte for byte).

    Parameters
    ----------
    path : str or os.PathLike
    repair : bool
        Truncate a torn last line.

    Returns
    -------
    list of dict

    Examples
    --------
    >>> import os, tempfile
    >>> p = os.path.join(tempfile.mkdtemp(), "r.jsonl")
    >>> with open(p, "w") as fh:
    ...     _ = fh.write('{"schema":"tolerance.batch/1","path":"a.csv"}\\n{"schema":"tol')
    >>> [r["path"] for r in read_results(p, repair=True)]
    ['a.csv']
    >>> with open(p) as fh:
    ...     fh.read()
    '{"schema":"tolerance.batch/1","path":"a.csv"}\\n'
    """
    with open(path, "rb") as fh:
        data = fh.read()
    end = data.rfind(b"\n") + 1  # 0 when there is no complete line
    records = []
    for number, line in enumerate(data[:end].splitlines(), 1):
        try:
            rec = json.loads(line)
        except ValueError:
            rec = None
        if not (isinstance(rec, dict) and rec.get("schema") == RECORD_SCHEMA
                and isinstance(rec.get("path"), str)):
            raise InvalidInputError(f"{os.fspath(path)}: line {number} is not a "
                                    f"{RECORD_SCHEMA} record; not a results file of "
                                    f"'tolerance batch' (or it was edited)")
        records.append(rec)
    if repair and end < len(data):
        os.truncate(path, end)
    return records


class ResultsFile:
    """The results file of one run, open for atomic appends.

    Each record is written by one ``os.write`` of its whole line on a file descriptor
    opened with ``O_APPEND`` (repeated only for the rest of a short write, which a regular
    file gives only when the disk is full), then ``os.fsync``: a run killed at any moment
    leaves every line written before complete, and at most one torn last line, which
    :func:`read_results` detects and repairs.

    Parameters
    ----------
    path : str or os.PathLike
        A regular file (not a link, FIFO or device).
    mode : {"new", "resume", "force"}
        ``new``: the file must not exist (``O_EXCL``: an existing file is never
        overwritten); ``resume``: appended to, after a torn last line is cut off;
        ``force``: emptied first.

    Examples
    --------
    >>> import os, tempfile
    >>> p = os.path.join(tempfile.mkdtemp(), "r.jsonl")
    >>> with ResultsFile(p, "new") as out:
    ...     out.append(b'{"schema":"tolerance.batch/1","path":"a.csv"}\\n')
    >>> ResultsFile(p, "new")
    Traceback (most recent call last):
    ...
    FileExistsError: [Errno 17] File exists: '...r.jsonl'
    >>> with ResultsFile(p, "resume") as out:
    ...     [r["path"] for r in out.records]
    ['a.csv']
    """

    def __init__(self, path, mode: str = "new"):
        if mode not in ("new", "resume", "force"):
            raise ValueError(f"mode must be new, resume or force; got {mode!r}")
        self.path = os.fspath(path)
        self.records: list[dict] = []
        flags = os.O_WRONLY | os.O_APPEND | os.O_CREAT | getattr(os, "O_NOFOLLOW", 0) | \
            getattr(os, "O_CLOEXEC", 0)
        if mode == "new":
            flags |= os.O_EXCL
        elif mode == "force":
            flags |= os.O_TRUNC
        if os.path.lexists(self.path):  # never open a FIFO or device (it could block)
            if not stat.S_ISREG(os.lstat(self.path).st_mode):
                raise InvalidInputError(f"{self.path}: is not a regular file; results are "
                                        f"written only to regular files")
            if mode == "resume":
                self.records = read_results(self.path, repair=True)
        self._fd = os.open(self.path, flags, 0o666)
        if not stat.S_ISREG(os.fstat(self._fd).st_mode):  # a FIFO or device (no O_EXCL)
            os.close(self._fd)
            self._fd = None
            raise InvalidInputError(f"{self.path}: is not a regular file; results are "
                                    f"written only to regular files")

    def append(self, line: bytes) -> None:
        """Append one whole record line (ending in ``\\n``) and flush it to the disk."""
        if not line.endswith(b"\n") or b"\n" in line[:-1]:
            raise ValueError("a record line has exactly one line break, at its end")
        view = memoryview(line)
        while view:
            view = view[os.write(self._fd, view):]
        os.fsync(self._fd)

    def close(self) -> None:
        if self._fd is not None:
            os.close(self._fd)
            self._fd = None

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()
