"""Micro-drill defects: eccentricity, lip straightness, chips and burrs, decisions.

The truths are constructed: the renderer's geometry (half-ellipse notches of given depth
and length, the margin centre moved off the cutting edges' centre of symmetry by a given
vector, lips of given lengths) and, for point input, exact outlines built here.  Nothing is
compared with our own earlier output.
"""

from __future__ import annotations

import functools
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


@functools.lru_cache(maxsize=None)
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
    out["lip_length"] = []
    for lip in tr["defects"]["lips"]:
        key = next(k2 for k2, v in tr["corners"].items() if v["edge"] == lip["edge"])
        out["lip_length"].append(found.lip_lengths[key] - lip["length_px"])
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
    # lip lengths end at the edge's last inlier, before the blurred inner corner: short by
    # up to 3 px; both alike, so their difference (unequal lips) within 1 px
    la, lc = e["lip_length"]
    assert -3.0 <= la <= 0.5 and -3.0 <= lc <= 0.5 and abs(la - lc) <= 1.0, e["lip_length"]
    r, m = _measured(k)
    assert all(s.verdict == "certified" for s in m.defects.straightness)


# ------------------------------------------------------------- exact outlines (points)

def _exact_drill(ecc=0.0, notch=None, step=0.05):
    """Margin: the circle of radius 100 about (0, ecc); cutting edges A: y = 50, C: y = -50
    (the centre of symmetry at the origin), both from x = -80 to 80; ``notch`` = (edge,
    kind, x0, L, d) a half ellipse on that edge."""
    t = np.radians(np.r_[np.linspace(-150, -30, 1200), np.linspace(30, 150, 1200)])
    margin = np.column_stack([100 * np.cos(t), ecc + 100 * np.sin(t)])
    x = np.arange(-80.0, 80.0 + step / 2, step)
    edges = {"A": np.column_stack([x, 50 + 0 * x]), "C": np.column_stack([x, -50 + 0 * x])}
    if notch is not None:
        key, kind, x0, L, d = notch
        u = (x - x0) / (L / 2)
        h = np.where(np.abs(u) < 1, d * np.sqrt(np.clip(1 - u * u, 0, 1)), 0.0)
        out = 1.0 if key == "A" else -1.0           # the outward normal of the edge
        sgn = 1.0 if kind == "burr" else -1.0
        edges[key] = np.column_stack([x, edges[key][:, 1] + out * sgn * h])
    corners = {"A": (-math.sqrt(100 ** 2 - (50 - ecc) ** 2), 50.0),
               "C": (math.sqrt(100 ** 2 - (50 + ecc) ** 2), -50.0)}
    return margin, (edges["A"], edges["C"]), corners


def test_exact_eccentricity_is_the_centre_offset_from_the_symmetry_line():
    # d_A = 50 - 0.7, d_C = 50 + 0.7: (d_C - d_A) / 2 = 0.7 along A's outward normal (0, 1)
    margin, edges, corners = _exact_drill(ecc=0.7)
    d = inspect_defects(margin, edges, corners)
    assert d.eccentricity.value == pytest.approx(0.7, abs=1e-9)
    assert d.eccentricity.vector == pytest.approx((0.0, 0.7), abs=1e-9)
    assert d.eccentricity.distances == pytest.approx((49.3, 50.7), abs=1e-9)
    assert d.departures == ()
    assert [s.verdict for s in d.straightness] == ["certified", "certified"]
    assert max(s.straightness for s in d.straightness) < 1e-9


@pytest.mark.parametrize("key,kind", [("A", "chip"), ("C", "chip"), ("A", "burr"), ("C", "burr")])
def test_exact_notch_depth_length_area_and_straightness(key, kind):
    L, depth = 24.0, 1.5
    margin, edges, corners = _exact_drill(notch=(key, kind, 10.0, L, depth))
    d = inspect_defects(margin, edges, corners)
    assert len(d.departures) == 1
    dep = d.departures[0]
    assert (dep.kind, dep.where) == (kind, "edge " + key)
    assert dep.depth == pytest.approx(depth, abs=1e-6)
    assert dep.point == pytest.approx((10.0, (50.0 if key == "A" else -50.0)
                                       + (1 if key == "A" else -1) * (1 if kind == "burr" else -1)
                                       * depth), abs=1e-6)
    # the region starts and ends where the profile crosses half the threshold (0.15 px):
    # x = +-(L/2) sqrt(1 - (0.15/d)^2); its area is the half ellipse's minus the two tips
    half = 0.5 * d.threshold_px
    assert dep.length == pytest.approx(L * math.sqrt(1 - (half / depth) ** 2), abs=0.1)
    assert dep.area == pytest.approx(math.pi * L * depth / 4, rel=0.02)
    s = next(s for s in d.straightness if s.edge == key)
    assert s.verdict == "certified" and s.straightness == pytest.approx(depth, abs=1e-6)
    other = next(s for s in d.straightness if s.edge != key)
    assert other.straightness < 1e-9


def test_exact_margin_chip_found_and_flute_ends_are_not_chips():
    margin, edges, corners = _exact_drill()
    # a chip of depth 1 on the margin at 90 degrees, 20 px long: r = 100 - h
    t = np.arctan2(margin[:, 1], margin[:, 0])
    h = np.where(np.abs(t - np.pi / 2) < 0.1, np.sqrt(np.clip(1 - ((t - np.pi / 2) / 0.1) ** 2, 0, 1)), 0)
    chipped = margin * ((100 - h) / 100)[:, None]
    d = inspect_defects(chipped, edges, corners)
    assert [(x.kind, x.where) for x in d.departures] == [("chip", "margin")]
    assert d.departures[0].depth == pytest.approx(1.0, abs=2e-3)   # the fit sees the chip's absence
    assert d.departures[0].at == pytest.approx(90.0, abs=0.5)
    assert d.departures[0].area == pytest.approx(math.pi * 20 * 1 / 4, rel=0.03)


def test_decisions_follow_iso_14253_1_on_the_values():
    margin, edges, corners = _exact_drill(ecc=0.4, notch=("A", "chip", 0.0, 24.0, 1.0))
    # at 0.5 um/px: eccentricity 0.2 um, chip 0.5 um, straightness A 0.5 um
    # T = 0.52, U = 0.05: conformance needs <= 0.47, nonconformance > 0.57
    d = inspect_defects(margin, edges, corners, scale=0.5, tolerance="0.52", uncertainty="0.05")
    by = {x.defect: x.result for x in d.decisions}
    assert by["eccentricity"] == CONFORMANCE_PROVED
    assert by["chips"] == NOT_PROVED and by["straightness A"] == NOT_PROVED
    assert "uncertainty zone" in next(x.reason for x in d.decisions if x.defect == "chips")
    assert by["straightness C"] == CONFORMANCE_PROVED
    assert d.overall == NOT_PROVED


def test_decisions_without_scale_prove_nothing():
    margin, edges, corners = _exact_drill(notch=("A", "chip", 0.0, 24.0, 1.0))
    d = inspect_defects(margin, edges, corners)
    assert {x.result for x in d.decisions} == {NOT_PROVED}
    assert all("no scale" in x.reason for x in d.decisions)
    assert d.overall == NOT_PROVED


def test_decisions_conformance_and_nonconformance_proved():
    margin, edges, corners = _exact_drill(notch=("A", "chip", 0.0, 24.0, 1.0))
    ok = inspect_defects(margin, edges, corners, scale=0.1, tolerance="0.5")
    assert ok.overall == CONFORMANCE_PROVED       # 1 px = 0.1 um, every value <= 0.5
    bad = inspect_defects(margin, edges, corners, scale=1.0, tolerance="0.5")
    assert bad.overall == NONCONFORMANCE_PROVED   # the chip is 1 um deep
    by = {x.defect: x for x in bad.decisions}
    assert by["straightness A"].value_proved and by["straightness A"].result == NONCONFORMANCE_PROVED
    assert by["eccentricity"].result == CONFORMANCE_PROVED


def test_measure_drill_points_gains_defects_and_keeps_fields():
    margin, edges, corners = _exact_drill(ecc=0.3, notch=("C", "burr", -5.0, 20.0, 0.8))
    m = measure_drill(margin, edges, method="direct", scale=0.4569)
    doc = m.to_dict()
    assert {"schema", "center", "diameter", "corners", "method", "edges", "defects"} <= set(doc)
    dd = doc["defects"]
    assert dd["eccentricity"]["px"] == pytest.approx(0.3, abs=1e-6)
    assert [(x["kind"], x["where"]) for x in dd["departures"]] == [("burr", "edge C")]
    assert dd["decision_rule"].startswith("ISO 14253-1")
    json.dumps(doc)
    with pytest.raises(InvalidInputError, match="tolerance"):
        measure_drill(margin, edges, tolerance="0")
    assert measure_drill(margin, edges, defects=False).defects is None


# ------------------------------------------------------------------- renderer truth

def test_rendered_notch_area_is_the_truth_area():
    """An independent check of the renderer: the grey level a chip removes (noise, blur and
    light off) is its area times the contrast."""
    base = dict(width=200, height=200, center=(100.0, 100.0), semi_axes=(80.0, 80.0), offset=15.0,
                chisel=6.0, corner_radii=(3.0, 3.0), noise=0.0, blur=0.0, light=0.0)
    ref = render_drill(**base).image.astype(float)
    for nt in (Notch("edge1", 40.0, 20.0, 1.5), Notch("margin", 90.0, 24.0, 1.2, "burr")):
        img = render_drill(**base, notches=(nt,))
        lost = float(np.sum(ref - img.image)) / 160.0     # contrast 200 - 40
        want = nt.area if nt.kind == "chip" else -nt.area
        assert lost == pytest.approx(want, rel=0.03, abs=0.3)
        t = img.truth["defects"]["notches"][0]
        assert t["depth_px"] == nt.depth and t["area_px2"] == pytest.approx(nt.area)


def test_truth_straightness_of_a_chip_and_a_burr_on_one_edge():
    g = DrillGeometry(width=300, height=300, center=(150.0, 150.0), semi_axes=(120.0, 120.0),
                      offset=20.0, chisel=10.0, corner_radii=(3.0, 3.0),
                      notches=(Notch("edge1", 30.0, 20.0, 1.0), Notch("edge1", 90.0, 20.0, 0.6, "burr")))
    lips = render_drill(g).truth["defects"]["lips"]
    st = lips[0]["straightness_px"]
    # the zone holds the chip's bottom and the burr's top: at most their sum; tilting it
    # helps only a little over 60 px: at least the larger of the two
    assert 1.0 <= st <= 1.6 and lips[1]["straightness_px"] == 0.0


@pytest.mark.parametrize("kw,match", [
    (dict(notches=(Notch("edge3", 40.0, 20.0, 1.0),)), "where must be one of"),
    (dict(notches=(Notch("edge1", 40.0, 20.0, 1.0, "dent"),)), "kind must be one of"),
    (dict(notches=(Notch("edge1", 400.0, 20.0, 1.0),)), "straight part of edge 1"),
    (dict(notches=(Notch("margin", 190.0, 20.0, 1.0),)), None),
    (dict(eccentricity=(0.0, 100.0)), "eccentricity"),
    (dict(notches=(Notch("edge1", 40.0, 20.0, float("nan")),)), "finite"),
])
def test_renderer_refuses_defects_that_are_not_on_the_drill(kw, match):
    g = DrillGeometry(**kw)
    if match is None:   # a margin notch in a flute (the default drill: 170-210 degrees)
        with pytest.raises(InvalidInputError, match="visible margin"):
            g.validate()
        return
    with pytest.raises(InvalidInputError, match=match):
        g.validate()


def test_separation_bridges_a_chipped_edge():
    r = render_drill(width=220, height=220, center=(110, 110), semi_axes=(90, 90), offset=18,
                     chisel=8, corner_radii=(4, 4), noise=1.0,
                     notches=(Notch("edge1", 45.0, 24.0, 2.0), Notch("edge2", 40.0, 20.0, 1.5)))
    res = measure_drill_image(r.image)
    p = res.parts.points
    for used, ln in zip(res.edges_used, res.measurement.edges):
        t = (p[used] - np.array(ln.point)) @ np.array(ln.direction)
        assert np.ptp(t) > 70          # both sides of the chip (the lips are ~100 px)
    kinds = sorted((d.where, d.kind) for d in res.measurement.defects.departures)
    assert kinds == [("edge A", "chip"), ("edge C", "chip")]


# ------------------------------------------------------------------------------ CLI

def test_cli_synthesize_notches_then_measure(tmp_path, capsys):
    png, truth = tmp_path / "t.png", tmp_path / "t.json"
    rc = main(["drill", "--synthesize", str(png), "--truth", str(truth), "--size", "220", "220",
               "--center", "110", "110", "--semi-axes", "90", "90", "--offset", "18",
               "--chisel", "8", "--corner-radii", "4", "4", "--eccentricity", "0.5", "1.2",
               "--notch", "edge1", "40", "22", "1.5", "chip", "--notch", "margin", "90", "24",
               "1.0", "burr"])
    assert rc == 0
    capsys.readouterr()
    t = json.loads(truth.read_text())["defects"]
    assert t["eccentricity"]["px"] == 1.2 and len(t["notches"]) == 2
    rc = main(["drill", "--image", str(png), "--scale", "0.4569", "--json"])
    assert rc == 0
    doc = json.loads(capsys.readouterr().out)
    dd = doc["defects"]
    assert sorted((d["where"], d["kind"]) for d in dd["departures"]) == [("edge A", "chip"),
                                                                          ("margin", "burr")]
    assert [x["edge"] for x in dd["lips"]] == ["A", "C"]
    assert abs(dd["eccentricity"]["px"] - 1.2) < 0.05
    for d in dd["departures"]:
        want = 1.5 if d["kind"] == "chip" else 1.0
        assert abs(d["depth_px"] - want) < 0.1
    # the default limit decides but the exit code stays 0; --tolerance given: exit 5
    assert dd["overall"] == NONCONFORMANCE_PROVED
    plot = tmp_path / "o.png"
    assert main(["drill", "--image", str(png), "--scale", "0.4569", "--tolerance", "0.5",
                 "--plot", str(plot)]) == 5
    out = capsys.readouterr().out
    assert "chip 1" in out and "overall           nonconformance proved" in out
    assert plot.stat().st_size > 0
    assert main(["drill", "--image", str(png), "--tolerance", "0.5"]) == 0   # no scale
    capsys.readouterr()


@pytest.mark.parametrize("args,match", [
    (["--uncertainty", "0.1"], "--uncertainty needs --tolerance"),
    (["--tolerance", "0.5", "--uncertainty", "0.5"], "must be less than"),
    (["--chip-threshold", "0"], "chip-threshold"),
])
def test_cli_limit_errors(tmp_path, capsys, args, match):
    png = tmp_path / "t.png"
    r = render_drill(width=120, height=120, center=(60, 60), semi_axes=(50, 50), offset=10,
                     chisel=5, corner_radii=(2, 2), noise=0)
    from tolerance.drill import save_rendered
    save_rendered(r, png)
    with pytest.raises(SystemExit) as exc:
        main(["drill", "--image", str(png), *args])
    assert exc.value.code == 2
    assert match in capsys.readouterr().err


def test_cli_notch_errors(tmp_path, capsys):
    for notch, match in ((["edge1", "x", "20", "1", "chip"], "--notch AT"),
                         (["edge1", "500", "20", "1", "chip"], "--notch: notches[0]")):
        with pytest.raises(SystemExit) as exc:
            main(["drill", "--synthesize", str(tmp_path / "a.png"), "--truth",
                  str(tmp_path / "a.json"), "--notch", *notch])
        assert exc.value.code == 2 and match in capsys.readouterr().err
        assert not (tmp_path / "a.png").exists()


def test_too_small_an_image_reports_why_the_defects_are_not_evaluated(tmp_path, capsys):
    r = render_drill(width=70, height=70, center=(35, 35), semi_axes=(25, 25), offset=6,
                     chisel=3, corner_radii=(1, 1), noise=0.5)
    m = measure_drill_image(r.image).measurement
    assert m.defects is None and "too few outline points" in m.defects_reason
    assert m.to_dict()["defects"]["evaluated"] is False
    from tolerance.drill import save_rendered
    save_rendered(r, tmp_path / "s.png")
    assert main(["drill", "--image", str(tmp_path / "s.png"), "--tolerance", "0.5"]) == 0
    assert "defects: not evaluated (too few" in capsys.readouterr().out
