"""The convex second route (cvxpy + Clarabel) against the exact constructed references, and
``tolerance conformance selfcheck``.

Thresholds written before the run: on the sample (one case per element, criterion and
family: 42 cases) at least 95 % converge, and every converged case agrees with the exact
reference to 1e-9 of the size; the MC bracket holds the exact radius.
"""

import json

import numpy as np
import pytest

from conformance import FAMILIES, MC_FAMILIES, generate
from conformance._convex import convex_reference, have_cvxpy
from tolerance.cli import main

pytestmark = pytest.mark.skipif(not have_cvxpy(), reason="cvxpy with the Clarabel solver is "
                                "not installed (pip install \"tolerance[solvers]\")")


def _sample():
    out = []
    for el in ("circle", "line", "plane", "sphere"):
        for fam, els in FAMILIES.items():
            if el in els:
                out += generate(el, "MZ", fam, 1, seed=13, n_max=200)
    for el in ("circle", "sphere"):
        for fam in MC_FAMILIES:
            out += generate(el, "MC", fam, 1, seed=13, n_max=200)
    return out


def test_convex_route_agrees_with_the_exact_references():
    cases = _sample()
    assert len(cases) == 42
    converged = 0
    for c in cases:
        x = np.array([[float(v) for v in r] for r in c.text])
        r = convex_reference(x, c.element, c.criterion)
        ref = float(c.reference["form" if c.criterion == "MZ" else "radius"])
        if not r.converged:
            assert r.message, c.id
            continue
        converged += 1
        assert abs(r.value - ref) <= 1e-9 * c.size, (c.id, abs(r.value - ref) / c.size)
        if c.criterion == "MC":
            lo, hi = r.bracket
            assert lo - 1e-12 * c.size <= ref <= hi + 1e-12 * c.size, c.id
    assert converged >= 0.95 * len(cases)


def test_non_convergence_is_reported(monkeypatch):
    import conformance._convex as cx
    monkeypatch.setattr(cx, "MAX_ITER", 1)
    c = generate("circle", "MZ", "partial-arc", 1, seed=2)[0]
    x = np.array([[float(v) for v in r] for r in c.text])
    r = convex_reference(x, "circle", "MZ")
    assert not r.converged and r.message == "no fixed point"
    with pytest.raises(ValueError, match="MC applies to circle and sphere"):
        convex_reference(x, "line", "MC")


def test_selfcheck_command(tmp_path, capsys, monkeypatch):
    suite = tmp_path / "s"
    assert main(["conformance", "generate", "--element", "sphere", "--criterion", "MC",
                 "--family", "offset", "--count", "2", "--seed", "1", "--out",
                 str(suite)]) == 0
    capsys.readouterr()
    assert main(["conformance", "selfcheck", str(suite), "--json"]) == 0
    doc = json.loads(capsys.readouterr().out)
    assert doc["passed"] and len(doc["cases"]) == 2
    assert all(c["verdict"] == "certified" and c["agrees"] for c in doc["cases"])
    import conformance._convex as cx
    monkeypatch.setattr(cx, "BRACKET_TOL", -1.0)  # nothing converges: said, not failed
    assert main(["conformance", "selfcheck", str(suite)]) == 0
    out = capsys.readouterr().out
    assert out.count("did not converge: the bracket") == 2 and "0 converged" in out
    monkeypatch.setattr(cx, "have_cvxpy", lambda: False)
    assert main(["conformance", "selfcheck", str(suite)]) == 2
    assert "tolerance[solvers]" in capsys.readouterr().err
