"""Test configuration: deterministic hypothesis everywhere unless asked otherwise.

``HYPOTHESIS_PROFILE=explore pytest`` runs randomised searches; every counterexample found
that way is pinned with ``@example`` in the test that found it.

The suite runs on parallel pytest-xdist workers (``pyproject.toml``); every worker loads this
file and registers the same profiles.  The ``ci`` profile is derandomized and keeps no example
database (``database=None``), so the workers draw the same examples as a one-process run; the
``explore`` and ``fuzz`` profiles share ``.hypothesis/`` safely (each test runs on one worker
and the database keys its entries by test).  The session fixtures below are built once per
worker and hold no state (paths).

The NIST reference pairs ship with the package (``conformance/data/nist``, byte-for-byte
copies checked against ``conformance/data/MANIFEST.json``): :data:`NIST` is that folder.  Only
what cannot ship, the seed papers' text, is looked for in ``$TOLERANCE_SHARED`` if set, else
in ``shared/`` beside the checkout, else, for a clone of a local checkout (``.ci/run`` in a
fresh clone), in ``shared/`` beside the checkout it was cloned from (its ``origin``); a test
that needs it is skipped, naming the file and the folder, when it is not there.
"""

import configparser
import os
from pathlib import Path

import pytest
from hypothesis import HealthCheck, settings

import conformance

settings.register_profile(
    "ci", derandomize=True, database=None, deadline=None, max_examples=60, print_blob=True,
    suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large])
settings.register_profile(
    "explore", deadline=None, max_examples=500,
    suppress_health_check=[HealthCheck.too_slow])
# long randomised run of tests/test_fuzz_certificates.py: HYPOTHESIS_PROFILE=fuzz
settings.register_profile(
    "fuzz", derandomize=False, deadline=None, max_examples=10_000, print_blob=True,
    suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large,
                           HealthCheck.filter_too_much])
settings.load_profile(os.environ.get("HYPOTHESIS_PROFILE", "ci"))

ROOT = Path(__file__).resolve().parent.parent


def _origin_checkout(root: Path):
    """The local directory this checkout was cloned from, or None."""
    cfg = configparser.ConfigParser(strict=False, interpolation=None)
    try:
        cfg.read(root / ".git" / "config", encoding="utf-8")
        url = cfg.get('remote "origin"', "url", fallback="")
    except (configparser.Error, OSError, UnicodeDecodeError):
        return None
    if url.startswith("file://"):
        url = url[len("file://"):]
    path = Path(url) if url and "://" not in url and not url.startswith("git@") else None
    return path.resolve() if path is not None and path.is_dir() else None


def _shared_dir() -> Path:
    env = os.environ.get("TOLERANCE_SHARED")
    if env:
        return Path(env)
    beside = ROOT.parent / "shared"
    if beside.is_dir():
        return beside
    origin = _origin_checkout(ROOT)
    if origin is not None and (origin.parent / "shared").is_dir():
        return origin.parent / "shared"
    return beside


SHARED = _shared_dir()
NIST = conformance.data_dir() / "nist"  # shipped: Circle2d, Sphere, Cylinder, Cone, Circle3d
NIST_CIRCLE2D = NIST / "Circle2d"
SEEDS = SHARED / "seeds"


_WHERE = "(set TOLERANCE_SHARED to the folder holding seeds/)"


@pytest.fixture(scope="session")
def nist_circle2d_dir():
    if not NIST_CIRCLE2D.is_dir():  # shipped with the package: its absence is a bug
        pytest.fail(f"NIST Circle2d data not found at {NIST_CIRCLE2D} (conformance/data)")
    return NIST_CIRCLE2D


def seed_paper(number: str) -> Path:
    """The text of seed paper ``number`` (``"002"``: ``seeds/002_*.txt``); the test is
    skipped, naming the file and the folder looked in, when it is not there."""
    found = sorted(SEEDS.glob(f"{number}_*.txt")) if SEEDS.is_dir() else []
    if not found:  # the papers' text cannot ship with the package
        pytest.skip(f"seed paper {number}_*.txt not found in {SEEDS} {_WHERE}")
    return found[0]
