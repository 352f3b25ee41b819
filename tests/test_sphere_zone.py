"""Minimum zone and minimum circumscribed spheres: exact brute force, NIST, properties,
degenerate data and forged certificates (docs/spheres.md).

Thresholds written before the runs: a certified MZ width is never below the oracle's
minimum and exceeds it by at most the verifier's slack ``1e-12 w + 64 u D``; the same for
the MC radius.
"""

from __future__ import annotations

from fractions import Fraction
import math

from hypothesis import given, settings, strategies as st
import mpmath
import numpy as np
import pytest

import reference
from reference import (Certificate, CertificateFormatError, InvalidInputError, Verdict,
                       maximum_inscribed_sphere, minimum_circumscribed_sphere,
                       minimum_zone_sphere, verify)
from reference.exact.numbers import exact_number
from reference.verifier.sphere import MAX_MZ_SUBSET
from reference.verifier.sphere_geometry import extent3, mz_candidate_count, mz_candidate_rows

from conftest import NIST
from oracles_sphere import mc_oracle, mi_oracle, mz_oracle, nelder_mead_mz, zone_of

U = 2.0 ** -53
NIST_SPHERE = NIST / "Sphere"  # shipped in conformance/data


def _slack(D, w):
    return 1e-12 * min(w, D) + 64 * U * D


def _mp(q):
    q = Fraction(q)
    return mpmath.mpf(q.numerator) / q.denominator


# ----------------------------------------------------------------- small random cases

def _cases():
    """56 seeded small sets: integer grids, noisy spheres, noisy caps (n = 5..8), two
    lattice layers (n = 6)."""
    rng = np.random.default_rng(20261218)
    out = []
    while len(out) < 14:
        p = rng.integers(-4, 5, size=(int(rng.integers(5, 9)), 3)).astype(float)
        if np.linalg.matrix_rank(p[1:] - p[0]) == 3 and len(np.unique(p, axis=0)) == len(p):
            out.append(("grid", p))
    for k in range(14):
        n = int(rng.integers(6, 9))
        p = rng.normal(size=(n, 3))
        p /= np.linalg.norm(p, axis=1)[:, None]
        off = [0.0, 1e3, -7.5][k % 3]
        out.append(("sphere", p * (2 + 0.02 * rng.normal(size=(n, 1))) + off))
    for k in range(14):
        n = int(rng.integers(6, 9))
        th = rng.uniform(0, 2 * np.pi, n)
        ph = rng.uniform(0, 1.0, n)  # polar angle up to ~57 degrees: a cap
        p = np.column_stack([np.sin(ph) * np.cos(th), np.sin(ph) * np.sin(th), np.cos(ph)])
        out.append(("cap", p * (5 + 0.01 * rng.normal(size=(n, 1)))))
    while len(out) < 56:  # two layers of a lattice: the minimum is sometimes a slab
        p = np.column_stack([rng.integers(-8, 9, size=(6, 2)),
                             rng.integers(0, 2, size=6)]).astype(float)
        if np.linalg.matrix_rank(p[1:] - p[0]) == 3 and len(np.unique(p, axis=0)) == 6:
            out.append(("layers", p))
    return out


CASES = _cases()


@pytest.mark.parametrize("k", range(len(CASES)), ids=[f"{c[0]}{i}" for i, c in enumerate(CASES)])
def test_mz_matches_brute_force(k):
    fam, p = CASES[k]
    w_or, c_or = mz_oracle(p)
    r = minimum_zone_sphere(p)
    D = extent3(r.certificate and reference.PointSet(p))
    assert nelder_mead_mz(p, starts=2, seed=k) >= w_or - 1e-12 * D  # a second method
    if c_or is None:  # the minimum is a slab: no sphere is minimal, never certified
        assert not r.certified
        return
    assert r.certified, r.verification.reason
    assert _mp(r.form) >= w_or - mpmath.mpf(10) ** -40
    assert _mp(r.form) - w_or <= _slack(D, float(w_or))
    # the certified zone holds every point (independent exact check)
    lo, hi = zone_of(p, r.center_exact)
    assert _mp(exact_number(r.certificate.claim["r_inner"], "")) ** 2 <= _mp(lo)
    assert _mp(exact_number(r.certificate.claim["r_outer"], "")) ** 2 >= _mp(hi)


@pytest.mark.parametrize("k", range(len(CASES)), ids=[f"{c[0]}{i}" for i, c in enumerate(CASES)])
def test_mc_matches_brute_force(k):
    fam, p = CASES[k]
    r2, c = mc_oracle(p)
    r = minimum_circumscribed_sphere(p)
    assert r.certified, r.verification.reason
    D = extent3(reference.PointSet(p))
    assert _mp(r.radius) >= mpmath.sqrt(_mp(r2))
    assert _mp(r.radius) - mpmath.sqrt(_mp(r2)) <= _slack(D, r.radius)
    assert r.center_exact == c or zone_of(p, r.center_exact)[1] <= r2


def test_slab_minima_are_exercised():
    # the layer family must contain cases whose minimum zone is a slab (no sphere)
    slabs = [k for k, (fam, p) in enumerate(CASES) if fam == "layers" and mz_oracle(p)[1] is None]
    assert len(slabs) >= 2, slabs


def test_candidate_rows_count_and_shape():
    for s in range(4, 9):
        rows = mz_candidate_rows(s)
        assert rows.shape == (mz_candidate_count(s), 6)
        assert rows.shape[0] == math.comb(s, 4) + math.comb(s, 3) * math.comb(s - 3, 2)


# ----------------------------------------------------------------- published / NIST data

def test_regular_octahedron_stretched():
    # the six points of a stretched octahedron: centre 0 by symmetry, width 1.25 - 1
    pts = [[1, 0, 0], [-1, 0, 0], [0, 1, 0], [0, -1, 0], [0, 0, 1.25], [0, 0, -1.25]]
    r = minimum_zone_sphere(pts)
    assert r.certified and r.center == (0.0, 0.0, 0.0) and r.form == 0.25
    assert sorted(r.contacts_outer) == [4, 5] and sorted(r.contacts_inner) == [0, 1, 2, 3]


def _nist(stem):
    if not NIST_SPHERE.is_dir():
        pytest.fail(f"NIST Sphere data not found at {NIST_SPHERE} (shipped in "
                    "conformance/data)")
    lines = (NIST_SPHERE / f"{stem}.ds").read_text().split("\n")
    n = int(lines[0])
    rows = [ln.split() for ln in lines[1:1 + n]]
    fit = [float(t) for t in (NIST_SPHERE / f"{stem}.fit").read_text().split()]
    return rows, fit


@pytest.mark.parametrize("stem", ["sph11", "sph20", "sph22"])
def test_nist_spheres_certified(stem):
    rows, fit = _nist(stem)
    ps = reference.validate_points(rows, dim=3)
    mz = minimum_zone_sphere(ps)
    mc = minimum_circumscribed_sphere(ps)
    assert mz.certified, mz.verification.reason
    assert mc.certified, mc.verification.reason
    # the NIST least-squares sphere's own zone is never thinner than the minimum zone
    w_ls = reference.sphere_zone_width_bounds(ps, fit[:3])[0]
    assert mz.form <= w_ls * (1 + 1e-12)
    # MC radius <= max distance from any centre, the LS one included
    d_ls = np.sqrt(((ps.values - np.array(fit[:3])) ** 2).sum(axis=1)).max()
    assert mc.radius <= d_ls * (1 + 1e-12)
    assert mc.radius <= mz.r_outer * (1 + 1e-15)


def test_nist_sph20_brute_force():
    rows, _ = _nist("sph20")  # 7 points: the oracle enumerates everything
    ps = reference.validate_points(rows, dim=3)
    w_or, _ = mz_oracle(rows)
    mz = minimum_zone_sphere(ps)
    D = extent3(ps)
    assert 0 <= _mp(mz.form) - w_or <= _slack(D, mz.form)


# ----------------------------------------------------------------- properties

def _noisy(seed, n=40, cap=False, off=0.0):
    rng = np.random.default_rng(seed)
    p = rng.normal(size=(n, 3))
    if cap:
        p[:, 2] = np.abs(p[:, 2]) + 1.0
    p /= np.linalg.norm(p, axis=1)[:, None]
    return p * (3 + 1e-3 * rng.normal(size=(n, 1))) + off


@settings(max_examples=8)
@given(st.integers(0, 10 ** 6), st.booleans())
def test_properties_motion_permutation_scaling(seed, cap):
    p = _noisy(seed, cap=cap)
    base = minimum_zone_sphere(p)
    assert base.certified
    rng = np.random.default_rng(seed + 1)
    q, _ = np.linalg.qr(rng.normal(size=(3, 3)))
    moved = minimum_zone_sphere(p @ q.T + rng.normal(size=3) * 100)
    assert moved.certified and math.isclose(moved.form, base.form, rel_tol=1e-8)
    perm = minimum_zone_sphere(p[rng.permutation(len(p))])
    assert perm.certified and math.isclose(perm.form, base.form, rel_tol=1e-12)
    scaled = minimum_zone_sphere(p * 2.0 ** -30)  # exact scaling
    assert scaled.certified and math.isclose(scaled.form * 2.0 ** 30, base.form, rel_tol=1e-12)
    mc = minimum_circumscribed_sphere(p)
    assert mc.certified
    # MZ minimises the shell width, MC the outer radius: each beats the other's centre
    assert base.form <= mc.form * (1 + 1e-12)
    assert mc.radius <= base.r_outer * (1 + 1e-15)
    ls = reference.least_squares_sphere(p)
    assert base.form <= reference.sphere_zone_width_bounds(p, ls.center)[1] * (1 + 1e-12)


def test_large_noisy_sphere_far_from_origin():
    p = _noisy(7, n=3000, off=1e6)
    r = minimum_zone_sphere(p)
    assert r.certified, r.verification.reason
    assert r.verification.details["subset_size"] <= MAX_MZ_SUBSET


# ----------------------------------------------------------------- degenerate data

def test_degenerate_inputs_raise():
    with pytest.raises(InvalidInputError, match="coplanar"):
        minimum_zone_sphere([[0, 0, 0], [1, 0, 0], [0, 1, 0], [1, 1, 0], [2, 3, 0]])
    with pytest.raises(InvalidInputError, match="distinct"):
        minimum_zone_sphere([[0, 0, 0]] * 4 + [[1, 0, 0]])
    with pytest.raises(InvalidInputError, match="distinct"):
        minimum_circumscribed_sphere([[1, 2, 3]] * 3)
    with pytest.raises(InvalidInputError):
        minimum_zone_sphere([[0, 0], [1, 1]])
    # coplanar decimals that are not coplanar as floats (0.1 + 0.2 != 0.3 in binary)
    rows = [["0.1", "0.2", "0.3"], ["1", "0", "1"], ["0", "1", "1"], ["0.2", "0.1", "0.3"],
            ["0.5", "0.5", "1"]]
    with pytest.raises(InvalidInputError, match="coplanar"):
        minimum_zone_sphere(rows)


def test_duplicates_and_cospherical_points():
    pts = [[1, 0, 0], [-1, 0, 0], [0, 1, 0], [0, -1, 0], [0, 0, 1], [0, 0, -1]]
    r = minimum_zone_sphere(pts + pts[:3])
    assert r.certified and r.form == 0.0
    mc = minimum_circumscribed_sphere(pts + pts)
    assert mc.certified and mc.radius == 1.0


def test_mc_of_coplanar_points_is_defined():
    r = minimum_circumscribed_sphere([[0, 0, 0], [2, 0, 0], [1, 0.5, 0]])
    assert r.certified and r.center == (1.0, 0.0, 0.0) and r.radius == 1.0


# ----------------------------------------------------------------- forged certificates

def _forge(cert, claim=None, witness=None, **top):
    d = cert.to_dict()
    d["claim"].update(claim or {})
    d["witness"].update(witness or {})
    d.update(top)
    return d


def _verdict(d, pts):
    try:
        return verify(d, pts).verdict
    except CertificateFormatError:
        return None


def _sound(d, pts):
    """A certified forged MZ claim must be a true minimum zone (against the oracle)."""
    v = _verdict(d, pts)
    if v is not Verdict.CERTIFIED:
        return True
    C = tuple(exact_number(t, "") for t in d["claim"]["center"])
    lo, hi = zone_of(pts, C)
    r_in = exact_number(d["claim"]["r_inner"], "")
    r_out = exact_number(d["claim"]["r_outer"], "")
    w_or, _ = mz_oracle(pts)
    D = extent3(reference.PointSet(np.asarray(pts, dtype=float)))
    return (r_in ** 2 <= lo and hi <= r_out ** 2
            and _mp(r_out - r_in) - w_or <= _slack(D, float(r_out - r_in)))


FORGE_PTS = CASES[20][1]


@pytest.mark.parametrize("field, value", [
    ("center", [1e16, 0.0, 0.0]), ("center", [1e300, 1e300, 0.0]),
    ("center", ["1/3", "1e-300", "-2"]), ("r_outer", 1e300), ("r_outer", "1e400"),
    ("r_inner", "1e-999"), ("r_inner", -1.0), ("r_outer", 0.0), ("width", 0.0),
    ("width", 1e-30), ("center", [0.0, 0.0]), ("center", "0"), ("r_outer", float("nan")),
    ("r_outer", True)])
def test_forged_mz_claims_never_certified_wrongly(field, value):
    p = FORGE_PTS
    cert = minimum_zone_sphere(p).certificate
    d = _forge(cert, claim={field: value})
    assert _sound(d, p)
    assert _verdict(d, p) is not Verdict.CERTIFIED


def test_forged_mz_moved_centre_narrowed_zone_dropped_contacts():
    p = FORGE_PTS
    r = minimum_zone_sphere(p)
    cert = r.certificate
    C = r.center_exact
    for delta in (1e-12, 1e-9, 1e-3, 1.0, 1e8):
        for axis in range(3):
            c2 = list(C)
            c2[axis] += Fraction(delta)
            lo, hi = zone_of(p, tuple(c2))
            r_in, r_out = reference.exact.numbers.sqrt_bounds(lo)[0], \
                reference.exact.numbers.sqrt_bounds(hi)[1]
            d = _forge(cert, claim={"center": [f"{t.numerator}/{t.denominator}" for t in c2],
                                    "r_inner": f"{r_in.numerator}/{r_in.denominator}",
                                    "r_outer": f"{r_out.numerator}/{r_out.denominator}"})
            assert _sound(d, p)
            if delta >= 1e-9:
                assert _verdict(d, p) is not Verdict.CERTIFIED
    w = exact_number(cert.claim["r_outer"], "") - exact_number(cert.claim["r_inner"], "")
    narrowed = exact_number(cert.claim["r_outer"], "") - w / 1000
    d = _forge(cert, claim={"r_outer": f"{narrowed.numerator}/{narrowed.denominator}"})
    assert _verdict(d, p) is Verdict.REFUTED
    d = _forge(cert, witness={"contacts_outer": list(cert.witness["contacts_outer"])[1:]})
    assert _verdict(d, p) is Verdict.REFUTED
    d = _forge(cert, witness={"contacts_inner": list(cert.witness["contacts_inner"]) + [
        i for i in range(len(p)) if i not in cert.witness["contacts_inner"]][:1]})
    assert _verdict(d, p) is Verdict.REFUTED
    for sub in ([], [0, 1, 2, 3], list(range(len(p))), [0] * 40, [99], [-1], [True]):
        d = _forge(cert, witness={"subset": sub})
        assert _sound(d, p)
    d = _forge(cert, witness={"subset": list(range(len(p)))})
    assert _verdict(d, p) is Verdict.CERTIFIED  # the full set is an essential subset
    d = _forge(cert, n_points=len(p) + 1)
    assert _verdict(d, p) is Verdict.REFUTED
    d = _forge(cert, points_sha256="0" * 64)
    assert _verdict(d, p) is Verdict.REFUTED
    for key in ("center", "r_inner", "r_outer"):
        d = cert.to_dict()
        del d["claim"][key]
        assert _verdict(d, p) is not Verdict.CERTIFIED
    for key in ("subset", "contacts_outer", "contacts_inner"):
        d = cert.to_dict()
        del d["witness"][key]
        assert _verdict(d, p) is not Verdict.CERTIFIED


def test_forged_mz_wider_genuine_zone_is_not_certified():
    # a zone that truly holds every point but is 1 % wider than the minimum
    p = FORGE_PTS
    cert = minimum_zone_sphere(p).certificate
    r_in = exact_number(cert.claim["r_inner"], "")
    r_out = exact_number(cert.claim["r_outer"], "")
    wider = r_out + (r_out - r_in) / 100
    d = _forge(cert, claim={"r_outer": f"{wider.numerator}/{wider.denominator}"},
               witness={"contacts_outer": []})
    assert _verdict(d, p) is not Verdict.CERTIFIED


def test_large_subset_is_undecided_fast():
    p = _noisy(3, n=60)
    cert = minimum_zone_sphere(p).certificate
    d = _forge(cert, witness={"subset": list(range(60))})
    v = verify(d, p)
    assert v.verdict is Verdict.UNDECIDED and "too large" in v.reason


def test_sphere_certificate_on_planar_data_is_refuted():
    cert = minimum_zone_sphere(FORGE_PTS).certificate
    d = cert.to_dict()
    flat = FORGE_PTS[:, :2]
    d["points_sha256"] = reference.PointSet(flat).sha256()
    assert verify(d, flat).verdict is Verdict.REFUTED


def test_forged_mc_claims():
    p = CASES[5][1]
    r = minimum_circumscribed_sphere(p)
    cert = r.certificate
    rad = cert.claim["radius"]
    for claim, wit in [({"radius": rad * (1 - 1e-9)}, None), ({"radius": rad * 1.01}, None),
                       ({"radius": -1.0}, None), ({"center": [1e16, 0, 0]}, None),
                       ({"radius": 1e300}, None), (None, {"support": [0]}),
                       (None, {"support": list(range(len(p)))}), (None, {"contacts": []}),
                       (None, {"support": [int(cert.witness["support"][0])] * 2})]:
        d = _forge(cert, claim=claim, witness=wit)
        assert _verdict(d, p) is not Verdict.CERTIFIED, (claim, wit)
    # a genuine but wrong support: two points that need a smaller ball
    far = [i for i in range(len(p)) if i not in cert.witness["support"]][:2]
    d = _forge(cert, witness={"support": far, "contacts": list(cert.witness["contacts"]) + far})
    assert _verdict(d, p) is not Verdict.CERTIFIED


def test_verifier_kinds_registered():
    assert {"sphere.MZ", "sphere.MC"} <= set(reference.verifier_kinds())
    cert = minimum_zone_sphere(FORGE_PTS).certificate
    again = Certificate.from_json(cert.to_json())
    assert verify(again, FORGE_PTS).certified


@settings(max_examples=25)
@given(st.lists(st.tuples(*[st.integers(-3, 3)] * 3), min_size=5, max_size=7, unique=True),
       st.integers(0, 10 ** 6), st.sampled_from(["best", "candidate", "near", "any"]))
def test_genuine_zones_about_any_centre_certified_only_when_minimal(pts, seed, how):
    """A claim with a genuine zone (exact extremes about the centre) at a candidate centre
    of the data, near one, or anywhere, with a random subset: certified only if its width
    is within the slack of the exact brute-force minimum."""
    from oracles_sphere import candidate_centres, exact_points
    p = np.asarray(pts, dtype=float)
    if np.linalg.matrix_rank(p[1:] - p[0]) < 3:
        return
    rng = np.random.default_rng(seed)
    cands = sorted(candidate_centres(exact_points(p)))
    best = mz_oracle(p)[1] if how == "best" else None
    if best is not None:
        C = best  # the true minimum: certified with a subset holding its configuration
    elif how == "any" or not cands:
        C = tuple(Fraction(int(t), 4) for t in rng.integers(-16, 17, size=3))
    else:
        C = cands[int(rng.integers(len(cands)))]
        if how == "near":
            C = tuple(c + Fraction(int(rng.integers(-3, 4)), 2 ** 40) for c in C)
    lo, hi = zone_of(p, C)
    sq = reference.exact.numbers.sqrt_bounds
    r_in, r_out = sq(lo)[0], sq(hi)[1]
    sub = sorted(set(rng.integers(0, len(p), size=int(rng.integers(1, len(p) + 1))).tolist()))
    if rng.integers(2):
        sub = list(range(len(p)))
    ps = reference.PointSet(p)
    from reference.verifier.sphere_geometry import extremes3
    D = extent3(ps)
    ext = extremes3(ps, C, _slack(D, min(float(r_out - r_in), D)))
    d = {"schema": "tolerance.certificate/1", "kind": "sphere.MZ", "n_points": len(p),
         "points_sha256": ps.sha256(),
         "claim": {"center": [f"{c.numerator}/{c.denominator}" for c in C],
                   "r_inner": f"{r_in.numerator}/{r_in.denominator}",
                   "r_outer": f"{r_out.numerator}/{r_out.denominator}"},
         "witness": {"subset": sub, "contacts_outer": list(ext.outer),
                     "contacts_inner": list(ext.inner)}}
    assert _sound(d, p)
    if best is not None and len(sub) == len(p):
        assert _verdict(d, p) is Verdict.CERTIFIED


# ----------------------------------------------------------------- maximum inscribed sphere

def _octahedra():
    """14 seeded sets that surround their centre: a perturbed octahedron (6 points) plus
    0 to 2 random points on the sphere, at offsets 0, 1e3 and -7.5."""
    rng = np.random.default_rng(12181)
    out = []
    for k in range(14):
        p = np.vstack([np.eye(3), -np.eye(3), rng.normal(size=(k % 3, 3))])
        p /= np.linalg.norm(p, axis=1)[:, None]
        p = p * 2 + 0.1 * rng.normal(size=p.shape) + [0.0, 1e3, -7.5][k % 3]
        out.append(("octa", p))
    return out


MI_SETS = _octahedra() + [c for c in CASES if c[0] in ("sphere", "grid")]


def _surrounds(p) -> bool | None:
    """Is the algebraic centre clearly inside (True) or outside (False) the hull?"""
    from scipy.spatial import ConvexHull
    q = p - p.mean(axis=0)
    A = np.column_stack([2 * q, np.ones(len(q))])
    c = np.linalg.lstsq(A, (q * q).sum(axis=1), rcond=None)[0][:3]
    eq = ConvexHull(q).equations
    m = float((eq[:, :3] @ c + eq[:, 3]).max()) / float(np.abs(q).max())
    return True if m < -1e-6 else False if m > 1e-6 else None


@pytest.mark.parametrize("k", range(len(MI_SETS)), ids=[f"{c[0]}{i}" for i, c in enumerate(MI_SETS)])
def test_mi_matches_brute_force(k):
    fam, p = MI_SETS[k]
    inside = _surrounds(p)
    if inside is False:
        with pytest.raises(InvalidInputError, match="surround"):
            maximum_inscribed_sphere(p)
        return
    try:
        r = maximum_inscribed_sphere(p)
    except InvalidInputError:
        assert inside is None  # within rounding of the hull's boundary: refusing is fine
        return
    r2, _ = mi_oracle(p)
    assert r.certified, r.verification.reason
    D = extent3(reference.PointSet(p))
    assert _mp(r.radius) <= mpmath.sqrt(_mp(r2))
    assert mpmath.sqrt(_mp(r2)) - _mp(r.radius) <= _slack(D, r.radius)


def test_mi_cases_mostly_defined():
    assert sum(_surrounds(p) is True for _, p in MI_SETS) >= 20


@pytest.mark.parametrize("stem", ["sph11", "sph22"])
def test_nist_mi_certified(stem):
    rows, _ = _nist(stem)
    ps = reference.validate_points(rows, dim=3)
    mi = maximum_inscribed_sphere(ps)
    mz = minimum_zone_sphere(ps)
    assert mi.certified, mi.verification.reason
    # the MZ centre is in the hull here, so the MI is at least the MZ inner radius
    assert mi.radius >= mz.r_inner * (1 - 1e-15)


def test_nist_sph20_is_a_cap_and_refused():
    rows, _ = _nist("sph20")
    with pytest.raises(InvalidInputError, match="surround"):
        maximum_inscribed_sphere(rows)


def test_mi_refuses_caps():
    th = np.linspace(0, 2 * np.pi, 9)[:-1]
    p = np.column_stack([np.cos(th) * 0.5, np.sin(th) * 0.5, np.full(8, math.sqrt(0.75))])
    with pytest.raises(InvalidInputError, match="surround"):
        maximum_inscribed_sphere(np.vstack([p, [[0, 0, 1.0]]]))


def test_forged_mi_claims():
    p = _noisy(11, n=20)
    r = maximum_inscribed_sphere(p)
    assert r.certified
    cert = r.certificate
    rad = exact_number(cert.claim["radius"], "")
    hull = [list(t) for t in cert.witness["hull"]]
    flipped = [hull[0][::-1]] + hull[1:]
    bigger, smaller = rad * (1 + Fraction(1, 10 ** 6)), rad * (1 - Fraction(1, 100))
    forged = [({"radius": f"{bigger.numerator}/{bigger.denominator}"}, None),
              ({"radius": f"{smaller.numerator}/{smaller.denominator}"}, {"contacts": []}),
              ({"radius": -1.0}, None), ({"center": [10.0, 0.0, 0.0]}, None),
              ({"center": [1e300, 0.0, 0.0]}, None),
              (None, {"hull": hull[1:]}), (None, {"hull": flipped}),
              (None, {"hull": hull + [hull[0]]}), (None, {"hull": [[0, 1, 2]] * 4}),
              (None, {"subset": list(cert.witness["contacts"])[:3]}),
              (None, {"contacts": list(cert.witness["contacts"])[1:]}),
              (None, {"hull": [[0, 1]]}), (None, {"subset": [0] * 50})]
    for claim, wit in forged:
        d = _forge(cert, claim=claim, witness=wit)
        assert _verdict(d, p) is not Verdict.CERTIFIED, (claim, wit)
    # a wrong centre: a data point's neighbourhood (inside the hull, a small empty ball)
    c = p[0] * 0.99
    d = _forge(cert, claim={"center": [float(t) for t in c], "radius": 0.0},
               witness={"contacts": []})
    assert _verdict(d, p) is not Verdict.CERTIFIED


def test_mi_genuine_small_balls_are_refuted_with_a_better_centre():
    p = MI_SETS[1][1]
    cert = maximum_inscribed_sphere(p).certificate
    r2, x = mi_oracle(p)
    # a genuine empty ball about the centroid, smaller than the optimum by far
    C = tuple(Fraction(t) for t in p.mean(axis=0))
    lo, _ = zone_of(p, C)
    r_in = reference.exact.numbers.sqrt_bounds(lo)[0]
    from reference.verifier.sphere_geometry import extremes3
    ext = extremes3(reference.PointSet(p), C, _slack(extent3(reference.PointSet(p)), float(r_in)))
    d = _forge(cert, claim={"center": [f"{t.numerator}/{t.denominator}" for t in C],
                            "radius": f"{r_in.numerator}/{r_in.denominator}"},
               witness={"contacts": list(ext.inner)})
    v = _verdict(d, p)
    assert v is not Verdict.CERTIFIED or mpmath.sqrt(_mp(r2)) - mpmath.sqrt(_mp(lo)) <= 1e-12


def test_mi_certificate_on_coplanar_data_is_never_certified():
    # a closed "surface" of doubly listed triangles in one plane: half-spaces cut out the
    # whole plane, so a far centre would have a huge empty ball; the hull check refuses it
    p = np.array([[0, 0, 0], [4, 0, 0], [0, 4, 0], [4, 4, 0], [2, 1, 0]], dtype=float)
    ps = reference.PointSet(p)
    d = {"schema": "tolerance.certificate/1", "kind": "sphere.MI", "n_points": 5,
         "points_sha256": ps.sha256(),
         "claim": {"center": [100.0, 100.0, 0.0], "radius": 1.0},
         "witness": {"hull": [[0, 1, 2], [0, 2, 1], [1, 3, 4], [1, 4, 3]],
                     "subset": [0, 1, 2, 3], "contacts": []}}
    v = verify(d, p)
    assert v.verdict is Verdict.REFUTED and "coplanar" in v.reason


_MI_CACHE: dict = {}


@settings(max_examples=8)
@given(st.integers(0, 4), st.integers(0, 10 ** 6), st.booleans())
def test_mi_genuine_balls_certified_only_when_maximal(k, seed, optimum):
    """Empty balls about exact convex combinations of the points (or the oracle's optimum),
    with the true hull and the whole set as subset: certified only within the slack of
    the brute-force maximum, and the optimum always certified."""
    p = MI_SETS[k][1]
    if k not in _MI_CACHE:
        _MI_CACHE[k] = (maximum_inscribed_sphere(p).certificate, mi_oracle(p))
    cert, (r2_or, x_or) = _MI_CACHE[k]
    if optimum:
        C = x_or
    else:
        w = np.random.default_rng(seed).integers(0, 5, size=len(p)) + 0
        w[0] += 1
        P = [tuple(Fraction(t) for t in row) for row in p]
        C = tuple(sum(int(wi) * q[d] for wi, q in zip(w, P)) / int(w.sum()) for d in range(3))
    lo, _ = zone_of(p, C)
    r_in = reference.exact.numbers.sqrt_bounds(lo)[0]
    ps = reference.PointSet(p)
    from reference.verifier.sphere_geometry import extremes3
    D = extent3(ps)
    ext = extremes3(ps, C, _slack(D, float(r_in)))
    d = _forge(cert, claim={"center": [f"{t.numerator}/{t.denominator}" for t in C],
                            "radius": f"{r_in.numerator}/{r_in.denominator}"},
               witness={"contacts": list(ext.inner), "subset": list(range(len(p)))})
    v = _verdict(d, p)
    gap = mpmath.sqrt(_mp(r2_or)) - _mp(r_in)
    if v is Verdict.CERTIFIED:
        assert gap <= _slack(D, float(r_in))
    if optimum:
        assert v is Verdict.CERTIFIED


def test_mi_on_many_hull_points_is_refused_not_exhausted():
    # 240,000 points on a sphere are all on the hull (~480,000 facets): the hull check would
    # exceed the verifier's budget (1e11 facet-point pairs), so the solver refuses with the
    # reason (it once tried to allocate a (tetrahedra x facets) matrix: 19 GiB at 20,000
    # points; 8,000 points were refused before the compiled facet scans of
    # tests/test_sphere_hull.py)
    rng = np.random.default_rng(5)
    d = rng.standard_normal((240_000, 3))
    P = 10 * d / np.linalg.norm(d, axis=1)[:, None]
    with pytest.raises(InvalidInputError, match="facet-point tests"):
        reference.maximum_inscribed_sphere(P)


def test_mi_on_points_exactly_on_one_sphere_is_undecided_in_seconds():
    # 8,000 points on one sphere to rounding: every point is a contact of the centre's
    # ball, far beyond the verifier's 40-point subsets (undecided, the honest answer), and
    # the Delaunay start is skipped (qhull took 8.5 s on them; minutes at 40,000, where
    # the subset cover once built an n x n distance matrix)
    rng = np.random.default_rng(5)
    d = rng.standard_normal((8000, 3))
    P = 10 * d / np.linalg.norm(d, axis=1)[:, None]
    res = reference.maximum_inscribed_sphere(P)
    assert res.verdict.value == "undecided"
    assert "4 to 40 distinct points" in res.verification.reason
    assert res.radius == pytest.approx(10.0, rel=1e-12)


# ----------------------------------------------------------------- one-pass extremes

def _brute_extremes(ps, C, band):
    """Exact extremes and band contacts by evaluating every point in rationals (mpmath
    square roots at 200 digits for the band tests)."""
    d2 = [sum((ps.exact(i)[k] - C[k]) ** 2 for k in range(3)) for i in range(ps.n)]
    M, m = max(d2), min(d2)
    with mpmath.workdps(200):
        RM, Rm, b = mpmath.sqrt(_mp(M)), mpmath.sqrt(_mp(m)), _mp(Fraction(band))
        outer = tuple(i for i, q in enumerate(d2) if mpmath.sqrt(_mp(q)) + b >= RM)
        inner = tuple(i for i, q in enumerate(d2) if mpmath.sqrt(_mp(q)) - b <= Rm)
    return M, m, outer, inner


@settings(max_examples=30)
@given(st.integers(0, 10 ** 6), st.sampled_from([1, 3, 7, 64]), st.booleans(),
       st.sampled_from([0.0, 1e-3, 0.5]))
def test_one_pass_extremes_match_brute_force(seed, chunk, text, band):
    # blocks of `chunk` rows exercise the running thresholds of radial_pass3: data sorted by
    # radius (ascending or descending) make every block's running extreme change
    import reference.exact.passes as passes
    import reference.verifier.sphere_geometry as sg
    rng = np.random.default_rng(seed)
    n = int(rng.integers(1, 40))
    d = rng.normal(size=(n, 3))
    p = np.round(d / np.linalg.norm(d, axis=1)[:, None] * (2 + 0.3 * rng.random((n, 1))), 2)
    p = p + rng.integers(-3, 4)
    if seed % 3:
        p = p[np.argsort(np.linalg.norm(p, axis=1))[:: 1 if seed % 2 else -1]]
    ps = reference.PointSet(p, text=tuple(tuple(repr(float(c)) for c in row) for row in p)
                            if text else None)
    C = tuple(Fraction(int(rng.integers(-30, 31)), 7) for _ in range(3))
    old = passes.CHUNK, sg.CHUNK
    passes.CHUNK = sg.CHUNK = chunk
    try:
        ext = sg.extremes3(ps, C, band)
    finally:
        passes.CHUNK, sg.CHUNK = old
    M, m, outer, inner = _brute_extremes(ps, C, band)
    assert (ext.max_d2, ext.min_d2) == (M, m)
    assert ext.outer == outer and ext.inner == inner


def test_large_data_paths_sample_and_pool():
    # beyond 40,000 points the solvers start from a sample and the MZ exchange runs on the
    # pool of near-extreme points; the verifier still checks every point, and permuting
    # the points (other samples, other pools) gives the same certified zone and ball
    p = _noisy(11, n=45_000, off=-250.0)
    perm = np.random.default_rng(3).permutation(len(p))
    mz, mz_p = minimum_zone_sphere(p), minimum_zone_sphere(p[perm])
    assert mz.certified and mz_p.certified, (mz.verification.reason, mz_p.verification.reason)
    D = extent3(reference.PointSet(p))
    assert abs(mz.form - mz_p.form) <= _slack(D, mz.form)
    assert mz.verification.details["subset_size"] <= 12
    mc, mc_p = minimum_circumscribed_sphere(p), minimum_circumscribed_sphere(p[perm])
    assert mc.certified and mc_p.certified
    assert mc.center_exact == mc_p.center_exact  # the smallest ball is unique
    # the MZ width is no wider than the zone about the MC centre, and the MC radius no
    # larger than the MZ outer radius (each optimum beats the other's centre)
    assert mz.form <= mc.form * (1 + 1e-12) and mc.radius <= mz.r_outer * (1 + 1e-15)
