"""The trusted base imports nothing it should not, and its size is what docs/architecture.md says.

The trusted base is :mod:`reference._errors`, :mod:`reference.exact` and
:mod:`reference.verifier`: a verdict ``certified`` rests on these files alone.  The rule,
checked on the source (every ``import`` statement, at module level or inside a function,
relative imports resolved):

* ``reference.exact`` may import the standard library modules in ``STDLIB``, numpy and
  ``reference._errors``;
* ``reference.verifier`` may import the same and ``reference.exact`` and itself;
* nothing else: no scipy, no ``reference.solvers``, no ``tolerance``, no dynamic import.

Certificates written by the code before the split into these layers
(``tests/data/certificates_before_split.json``) must still verify with the same verdicts.
"""

from __future__ import annotations

import ast
import json
import re
import sys
from pathlib import Path

import pytest

import reference

ROOT = Path(reference.__file__).resolve().parent
REPO = ROOT.parent
DATA = Path(__file__).resolve().parent / "data" / "certificates_before_split.json"

#: standard-library modules the trusted base may use (pure computation, hashing, JSON;
#: threading only to hash the data in the background while the solver runs)
STDLIB = frozenset({"__future__", "collections", "dataclasses", "decimal", "enum", "fractions",
                    "functools", "hashlib", "itertools", "json", "math", "operator", "re",
                    "threading", "types", "typing", "weakref"})
#: numba compiles the one-pass float filters (strict IEEE arithmetic, the same operations as
#: the numpy blocks; tests/test_kernels.py checks them bit for bit)
THIRD_PARTY = frozenset({"numpy", "numba"})


def trusted_files() -> list[Path]:
    """The trusted base's files, in reading order for an audit (docs/architecture.md)."""
    order = ["_errors.py", "exact/numbers.py", "exact/points.py", "exact/interval.py",
             "exact/passes.py", "verifier/certificate.py", "verifier/circle_radial.py",
             "verifier/circle_geometry.py",
             "verifier/circle.py", "verifier/circle_mic.py", "verifier/flat_claims.py",
             "verifier/flat_geometry.py", "verifier/flat.py", "verifier/line3.py",
             "exact/__init__.py", "verifier/__init__.py",
             "verifier/sphere_geometry.py", "verifier/sphere.py", "verifier/cylinder_cells.py",
             "verifier/cylinder.py",
             "exact/_kernels.py", "verifier/cylinder_lp.py", "verifier/cone.py",
             "verifier/cone_cells.py", "verifier/cylinder_mi_lp.py",
             "verifier/cylinder_mi.py", "verifier/cone_lp.py", "verifier/cone_sharp.py",
             "verifier/cylinder_mi_sharp.py", "verifier/sphere_hull.py"]
    return [ROOT / p for p in order]


def module_name(path: Path) -> str:
    rel = path.relative_to(REPO).with_suffix("")
    parts = list(rel.parts)
    if parts[-1] == "__init__":
        parts.pop()
    return ".".join(parts)


def imported_modules(path: Path) -> list[tuple[int, str]]:
    """``(line, absolute module name)`` of every import in the file; ``from X import y``
    yields ``X`` and, when ``X.y`` is a module of this package, ``X.y`` too."""
    tree = ast.parse(path.read_text(encoding="utf-8"))
    pkg = module_name(path).split(".")
    if path.name != "__init__.py":
        pkg = pkg[:-1]
    out = []
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            out += [(node.lineno, a.name) for a in node.names]
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = pkg[:len(pkg) - node.level + 1]
                mod = ".".join(base + ([node.module] if node.module else []))
            else:
                mod = node.module
            out.append((node.lineno, mod))
            for a in node.names:
                sub = ROOT.parent.joinpath(*f"{mod}.{a.name}".split("."))
                if sub.with_suffix(".py").exists() or (sub / "__init__.py").exists():
                    out.append((node.lineno, f"{mod}.{a.name}"))
        elif (isinstance(node, ast.Call) and isinstance(node.func, (ast.Name, ast.Attribute))
              and getattr(node.func, "id", getattr(node.func, "attr", "")) in
              ("__import__", "import_module")):
            out.append((node.lineno, "<dynamic import>"))
    return out


def allowed(importer: str, mod: str) -> bool:
    root = mod.split(".")[0]
    if root in STDLIB or root in THIRD_PARTY or mod == "reference._errors":
        return True
    if mod == "reference.exact" or mod.startswith("reference.exact."):
        return True
    if importer.startswith("reference.verifier"):
        return mod == "reference.verifier" or mod.startswith("reference.verifier.")
    return False


def violations(files) -> list[str]:
    bad = []
    for f in files:
        me = module_name(f)
        for line, mod in imported_modules(f):
            if not allowed(me, mod):
                bad.append(f"{f.relative_to(REPO)}:{line}: {me} imports {mod}")
    return bad


def trusted_size() -> tuple[int, int]:
    """``(lines, files)`` of the trusted base (every line, docstrings and comments included)."""
    files = trusted_files()
    return sum(len(f.read_text(encoding="utf-8").splitlines()) for f in files), len(files)


def test_every_trusted_file_is_listed():
    listed = set(trusted_files())
    actual = {ROOT / "_errors.py"} | set((ROOT / "exact").glob("*.py")) | \
        set((ROOT / "verifier").glob("*.py"))
    assert listed == actual, ("add the new file to trusted_files() and to the reading order "
                              "in docs/architecture.md", sorted(map(str, actual ^ listed)))


def test_the_trusted_base_imports_no_solver():
    assert violations(trusted_files()) == []


def test_the_rule_catches_a_solver_import(tmp_path, monkeypatch):
    # the check itself can fail: a verifier module importing a solver, scipy, or tolerance
    fake = ROOT / "verifier" / "circle.py"
    text = fake.read_text(encoding="utf-8")
    for line in ("from reference.solvers.circle.mzc import minimum_zone_circle",
                 "from ..solvers import line", "import scipy.optimize",
                 "from tolerance import report", "import importlib",
                 "x = __import__('scipy')"):
        probe = tmp_path / "reference" / "verifier" / "circle.py"
        probe.parent.mkdir(parents=True, exist_ok=True)
        probe.write_text(text + "\n" + line + "\n", encoding="utf-8")
        monkeypatch.setattr(sys.modules[__name__], "REPO", tmp_path)
        assert violations([probe]), line


def test_exact_layer_may_not_import_the_verifier(tmp_path, monkeypatch):
    probe = tmp_path / "reference" / "exact" / "numbers.py"
    probe.parent.mkdir(parents=True)
    probe.write_text("from reference.verifier.certificate import verify\n", encoding="utf-8")
    monkeypatch.setattr(sys.modules[__name__], "REPO", tmp_path)
    assert violations([probe])


def test_the_documented_size_is_the_measured_size():
    lines, files = trusted_size()
    doc = (REPO / "docs" / "architecture.md").read_text(encoding="utf-8")
    m = re.search(r"the trusted base is ([0-9,]+) lines in ([0-9]+) files", doc)
    assert m, "docs/architecture.md must state 'the trusted base is N lines in K files'"
    stated = int(m.group(1).replace(",", ""))
    assert int(m.group(2)) == files
    # within 3 %: small edits need not touch the docs, a new verifier does
    assert abs(stated - lines) <= 0.03 * lines, f"measured: {lines} lines in {files} files"


def test_no_module_is_over_600_lines():
    long = [(str(p.relative_to(REPO)), n) for p in sorted(ROOT.rglob("*.py"))
            if (n := len(p.read_text(encoding="utf-8").splitlines())) > 600]
    assert long == []


@pytest.fixture(scope="module")
def before_split():
    return json.loads(DATA.read_text(encoding="utf-8"))


def test_certificates_written_before_the_split_still_verify(before_split):
    cases = before_split["cases"]
    kinds = set()
    for case in cases:
        pts = case["points"]
        ps = reference.validate_points(pts, dim=len(pts[0]))
        for cert, verdict in zip(case["certificates"], case["verdicts"], strict=True):
            kinds.add(cert["kind"])
            ver = reference.verify(cert, ps)
            assert ver.verdict.value == verdict, (case["name"], cert["kind"], ver.reason)
            # and tampering with the data is still noticed
            assert reference.verify(cert, reference.validate_points(
                [list(r) for r in pts[1:]] + [list(pts[0])], dim=len(pts[0]))).verdict \
                is reference.Verdict.REFUTED
    # one certificate of every kind there was at the split; later kinds have their own tests
    assert kinds == {"circle.MZC", "circle.MCC", "circle.MIC", "line.MZ", "line.MZ.fixed",
                     "plane.MZ", "plane.MZ.fixed", "line3.MZ"}
    assert kinds <= set(reference.verifier_kinds())
