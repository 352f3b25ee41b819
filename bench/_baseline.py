"""The one baseline every benchmark in ``bench/`` divides by (issue 14, deliverable 9).

ONE numpy pass over the columns of the data, measured in the same run as the method:

* 2-D, ``(n, 2)``: the radii about a fixed centre, ``np.sqrt((x - a)**2 + (y - b)**2)``;
* 3-D, ``(n, 3)``: the heights along a fixed unit normal, ``x*n0 + y*n1 + z*n2``.

Each is the best of ``repeat`` runs (as the methods are), so that a ratio is robust to a
noisy shared machine.  Usage::

    from _baseline import baseline_seconds
    tb = baseline_seconds(P)            # seconds of one pass, best of 15

``set_clock("cpu")`` times with the process's CPU time instead of the wall clock.
"""

from __future__ import annotations

import time

import numpy as np


def baseline_pass(P, centre=None, normal=None):
    """A function running the baseline pass once on ``P`` (2-D radii or 3-D heights).

    ``centre`` (2-D, default: the first point) and ``normal`` (3-D, default
    ``(1, 1, 1) / sqrt 3``) only fix the constants; the cost does not depend on them."""
    P = np.asarray(P, dtype=np.float64)
    if P.ndim != 2 or P.shape[1] not in (2, 3):
        raise ValueError(f"the baseline needs (n, 2) or (n, 3) data; got shape {P.shape}")
    if P.shape[1] == 2:
        a, b = (float(P[0, 0]), float(P[0, 1])) if centre is None else map(float, centre)
        x, y = P[:, 0], P[:, 1]
        return lambda: np.sqrt((x - a) ** 2 + (y - b) ** 2)
    n0, n1, n2 = (np.ones(3) / np.sqrt(3.0)) if normal is None else map(float, normal)
    x, y, z = P[:, 0], P[:, 1], P[:, 2]
    return lambda: x * n0 + y * n1 + z * n2


#: the clocks a benchmark may time with: wall time, or the CPU time of the whole process
#: (every thread, the background hash included), which a machine shared with other
#: processes disturbs far less than the wall clock (``--clock cpu``)
CLOCKS = {"wall": time.perf_counter, "cpu": time.process_time}
_clock = [time.perf_counter]


def set_clock(name: str) -> None:
    """Time every following measurement with the clock ``name`` (``"wall"`` or ``"cpu"``)."""
    _clock[0] = CLOCKS[name]


def best_seconds(fn, repeat):
    """The minimum time (of the chosen clock) of ``repeat`` calls of ``fn`` and its last
    result."""
    clock = _clock[0]
    best, out = float("inf"), None
    for _ in range(max(1, int(repeat))):
        t0 = clock()
        out = fn()
        best = min(best, clock() - t0)
    return best, out


def baseline_seconds(P, repeat: int = 15, centre=None, normal=None) -> float:
    """Seconds of one baseline pass over ``P``: the best of ``repeat`` runs.

    With the CPU clock the pass is timed by the CPU time of the calling thread
    (``time.thread_time``), not of the process: the pass is one numpy expression on one
    thread, and the process's time also counts OpenBLAS worker threads that spin for a
    while after a method's last BLAS call. On a quiet machine those threads got a core and
    doubled the pass (9 ms of process CPU against 4.9 ms of wall time and 5.5 ms with
    ``OPENBLAS_NUM_THREADS=1`` at 1e6 points), which made every CPU ratio look twice as
    good as it was; under load they did not. A method's own time stays the process's CPU
    time (its helper threads are its work), so a ratio can only err high."""
    fn = baseline_pass(P, centre, normal)
    if _clock[0] is CLOCKS["cpu"]:
        saved, _clock[0] = _clock[0], time.thread_time
        try:
            return best_seconds(fn, repeat)[0]
        finally:
            _clock[0] = saved
    return best_seconds(fn, repeat)[0]
