"""Progress bars on standard error (tqdm), shown on a terminal and quiet when piped
(not a subcommand)."""

from __future__ import annotations

import contextlib
import sys

__all__ = ["progress_bar", "generations_progress"]


def _shown(enabled) -> bool:
    if enabled is not None:
        return bool(enabled)
    try:
        return sys.stderr.isatty()
    except (AttributeError, ValueError):  # replaced or closed stderr
        return False


def progress_bar(total: int, *, desc: str, unit: str, enabled=None):
    """A ``tqdm`` bar of ``total`` steps on stderr; ``enabled`` None: only when stderr
    is a terminal (a disabled bar draws nothing and costs nothing).

    Examples
    --------
    >>> with progress_bar(3, desc="files", unit="file", enabled=False) as bar:
    ...     _ = bar.update(3)
    >>> bar.disable
    True
    """
    from tqdm import tqdm
    return tqdm(total=total, desc=desc, unit=unit, file=sys.stderr,
                disable=not _shown(enabled), smoothing=0.05)


@contextlib.contextmanager
def generations_progress(desc: str, enabled=None):
    """A ``progress(g, generations)`` callback drawing a bar of generations (the
    ``progress`` parameter of the seed heuristics), or ``None`` when no bar is shown.

    Examples
    --------
    >>> with generations_progress("GA", enabled=False) as progress:
    ...     progress is None
    True
    """
    if not _shown(enabled):
        yield None
        return
    bar = None

    def progress(done, total):
        nonlocal bar
        if bar is None:
            bar = progress_bar(total, desc=desc, unit="gen", enabled=True)
        bar.update(done - bar.n)

    try:
        yield progress
    finally:
        if bar is not None:
            bar.close()
