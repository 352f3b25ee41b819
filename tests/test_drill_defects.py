"""Micro-drill defects: eccentricity, lip straightness, chips and burrs, decisions.

The truths are constructed: the renderer's geometry (half-ellipse notches of given depth
and length, the margin centre moved off the cutting edges' centre of symmetry by a given
vector, lips of given lengths) and, for point input, exact outlines built here.  Nothing is
compared with our own earlier output.
"""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

from reference import InvalidInputError
from tolerance.cli import main
from tolerance.drill import (DrillGeometry, Notch, inspect_defects, measure_drill,
                             measure_drill_image, overlay, render_drill)
from tolerance.drill._render import _fillet, _inside, _lip_span
from tolerance.ellipse import ellipse_polar_radius
from tolerance.report._decision import CONFORMANCE_PROVED, NONCONFORMANCE_PROVED, NOT_PROVED

# --------------------------------------------------------------------- rendered drills

N_CASES = 40
#: acceptance limits, pixels (fixed before the run)
DEPTH_TOL = 0.1
STRAIGHTNESS_TOL = 0.05
ECCENTRICITY_TOL = 0.05


def _case(k: int) -> DrillGeometry:
    """Drill ``k`` of the acceptance set: small images, noise <= 2 grey levels, blur <=
    1.5 px, eccentric margins, unequal lips, 0-3 chips or burrs of depth 0.5-2 px, each
    clear of the corners' rounding and the lips' ends (the parts of the outline that are
    not margin and not cutting edge)."""
    rng = np.random.default_rng(1000 + k)
    R = 80.0
    ratio = 1.0 if k % 3 else rng.uniform(0.97, 1.0)
    base = DrillGeometry(
        width=196, height=196, center=(98.0 + rng.uniform(-2, 2), 98.0 + rng.uniform(-2, 2)),
        semi_axes=(R, R * ratio), angle=rng.uniform(0, math.pi),
        edge_angle=rng.uniform(math.radians(20), math.radians(70)), offset=rng.uniform(13, 17),
        chisel=6.0, chisel_2=6.0 + rng.uniform(-3, 5), kappa=-0.8,
        corner_radii=(rng.uniform(2, 4), rng.uniform(2, 4)),
        blur=rng.uniform(0.7, 1.5), noise=rng.uniform(0.5, 2.0), light=0.3,
        eccentricity=(rng.uniform(-1, 1), rng.uniform(-1.5, 1.5)) if k % 5 else (0.0, 0.0),
        seed=k)
    notches = []
    n_notches = 0 if k % 8 == 0 else int(rng.integers(1, 4))
    for _ in range(n_notches):
        for _attempt in range(100):
            where = ("edge1", "edge2", "margin")[int(rng.integers(0, 3))]
            L = rng.uniform(14, 24)
            depth = rng.uniform(0.5, 2.0)
            kind = "chip" if rng.uniform() < 0.7 else "burr"
            if where == "margin":
                at = rng.uniform(-180, 180)
                if not _clear_margin(base, at, L / 2 + 24):
                    continue
            else:
                lo, hi = _lip_span(base, 1 if where == "edge1" else 2)
                lo, hi = lo + 22 + L / 2, hi - 28 - L / 2
                if hi <= lo:
                    continue
                at = rng.uniform(lo, hi)
            cand = Notch(where, at, L, depth, kind)
            trial = DrillGeometry(**{**base.__dict__, "notches": tuple(notches) + (cand,)})
            try:
                trial.validate()
            except InvalidInputError:
                continue
            if any(_overlap(cand, o, base) for o in notches):
                continue
            notches.append(cand)
            break
    return DrillGeometry(**{**base.__dict__, "notches": tuple(notches)})


def _clear_margin(g: DrillGeometry, at: float, half: float) -> bool:
    """The margin is face on both sides of the arc of half-length ``half`` about ``at``."""
    c = np.asarray(g.center)
    R = min(g.semi_axes)
    phi = math.radians(at) + np.linspace(-half / R, half / R, 80)
    rad = ellipse_polar_radius(g.center, g.semi_axes, g.angle, phi)
    fils = (_fillet(g, g.corner_radii[0], 1), _fillet(g, g.corner_radii[1], 2))
    x, y = c[0] + (rad - 1.0) * np.cos(phi), c[1] + (rad - 1.0) * np.sin(phi)
    return bool(_inside(g, x, y, *fils, notches=False).all())


def _overlap(a: Notch, b: Notch, g: DrillGeometry) -> bool:
    if a.where != b.where:
        return False
    if a.where == "margin":
        R = min(g.semi_axes)
        gap = abs((a.at - b.at + 180) % 360 - 180) * math.pi / 180 * R
    else:
        gap = abs(a.at - b.at)
    return gap < 0.5 * (a.length + b.length) + 12


_RESULTS = {}


def _measured(k: int):
    if k not in _RESULTS:
        r = render_drill(_case(k))
        _RESULTS[k] = (r, measure_drill_image(r.image).measurement)
    return _RESULTS[k]


def _edge_label(truth, where):
    """The measurement's name of a renderer place (edge1/edge2 -> edge A/C)."""
    if where == "margin":
        return "margin"
    edge = 1 if where == "edge1" else 2
    return "edge " + next(k for k, v in truth["corners"].items() if v["edge"] == edge)


def _errors(k: int) -> dict:
    """Every acceptance quantity of drill k: errors and the unmatched / missed notches."""
    r, m = _measured(k)
    tr, found = r.truth, m.defects
    out = {"depth": [], "missed": [], "extra": [], "straightness": [], "eccentricity": None}
    used = set()
    for t in tr["defects"]["notches"]:
        where = _edge_label(tr, t["where"])
        cands = [i for i, d in enumerate(found.departures)
                 if i not in used and d.where == where and d.kind == t["kind"]
                 and math.dist(d.point, t["point"]) < 0.5 * t["length_px"] + 3]
        if not cands:
            out["missed"].append((t["where"], t["kind"], t["depth_px"]))
            continue
        i = min(cands, key=lambda i: math.dist(found.departures[i].point, t["point"]))
        used.add(i)
        out["depth"].append(found.departures[i].depth - t["depth_px"])
    out["extra"] = [(d.where, d.kind, d.depth) for i, d in enumerate(found.departures)
                    if i not in used]
    for lip in tr["defects"]["lips"]:
        key = next(k2 for k2, v in tr["corners"].items() if v["edge"] == lip["edge"])
        s = next(s for s in found.straightness if s.edge == key)
        out["straightness"].append(s.straightness - lip["straightness_px"])
    out["eccentricity"] = math.dist(found.eccentricity.vector, tr["defects"]["eccentricity"]["vector"])
    return out


def test_acceptance_set_has_every_defect_kind():
    """The 40 drills hold chips and burrs on both edges and the margin, defect-free
    drills, eccentric margins and unequal lips (the set tests what it claims)."""
    kinds = set()
    free = 0
    for k in range(N_CASES):
        g = _case(k)
        kinds |= {(n.where, n.kind) for n in g.notches}
        free += not g.notches
        assert g.noise <= 2.0 and g.blur <= 1.5
    assert kinds == {(w, c) for w in ("edge1", "edge2", "margin") for c in ("chip", "burr")}
    assert free >= 4
    assert sum(_case(k).eccentricity[1] != 0 for k in range(N_CASES)) >= 30


@pytest.mark.parametrize("k", range(N_CASES))
def test_rendered_drill_defects(k):
    e = _errors(k)
    assert not e["missed"], f"chips/burrs of depth >= 0.5 px not found: {e['missed']}"
    assert not e["extra"], f"departures reported where the drill has none: {e['extra']}"
    assert all(abs(d) <= DEPTH_TOL for d in e["depth"]), e["depth"]
    assert all(abs(d) <= STRAIGHTNESS_TOL for d in e["straightness"]), e["straightness"]
    assert e["eccentricity"] <= ECCENTRICITY_TOL, e["eccentricity"]
    r, m = _measured(k)
    assert all(s.verdict == "certified" for s in m.defects.straightness)
