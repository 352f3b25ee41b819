"""The cylinder fits' start axes: a cylinder about as long as wide, sampled unevenly, whose
principal axes are tens of degrees off its own axis (found by a helper on 2026-12-18: the
MZ bracket was [0, 1.38] on a part of form 1e-4)."""

import numpy as np
import pytest

import reference
from reference.solvers.cylinder._common import distances


def stubby(seed, n=120):
    """``n`` points on a cylinder of radius 1 and length 3 with a form of at most 1e-4 (the
    radius varies by +-5e-5 about the axis), turned by a random rotation; the true axis."""
    rng = np.random.default_rng(seed)
    th, h = rng.uniform(0, 2 * np.pi, n), rng.uniform(0, 3, n)
    rr = 1 + 1e-4 * np.cos(3 * th) * np.cos(np.pi * h / 3) / 2
    P = np.column_stack([rr * np.cos(th), rr * np.sin(th), h])
    Q, _ = np.linalg.qr(rng.normal(size=(3, 3)))
    return P @ Q.T + 100, np.full(3, 100.0), Q[:, 2]


@pytest.mark.parametrize("seed", [3])
def test_a_stubby_cylinder_fits_its_own_axis(seed):
    P, o, a = stubby(seed)
    d, _ = distances(P, o, a)
    truth = float(d.max() - d.min())     # the zone about the true axis: >= the optimum
    assert truth <= 1e-4 * (1 + 1e-9)
    res = reference.minimum_zone_cylinder(P, max_cells=60)
    lower, upper = res.bounds
    assert lower <= truth * (1 + 1e-9)
    # the fit finds the optimum's neighbourhood (before the fix: 1.38, a wrong axis)
    assert upper <= truth * (1 + 1e-6)
    mc = reference.minimum_circumscribed_cylinder(P, max_cells=60)
    assert mc.bounds[1] <= float(d.max()) * (1 + 1e-9)
