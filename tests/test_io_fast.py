"""The fast CSV path of tolerance.read_points (tolerance/io/_fast.py) against the reference
parser (_parse_text): the same floats, the same decimal text, the same notes, hashes and
errors; the text recovered from the file and guarded by digests; exact decisions kept."""

from __future__ import annotations

import hashlib
import io
import random
from decimal import Decimal
from fractions import Fraction

import numpy as np
import pytest

import reference
from reference import Certificate, InvalidInputError, PointSet, Verdict
from tolerance import read_points
from tolerance.io import _fast
from tolerance.io._text import _parse_text


@pytest.fixture
def fast(monkeypatch):
    """Every file, however small, tries the fast path."""
    monkeypatch.setattr(_fast, "MIN_BYTES", 0)


def slow_read(path):
    """The reference parser's reading of ``path`` (fast path off)."""
    with open(path, "rb") as fh:
        data = fh.read()
    return _parse_text(data, ds=str(path).endswith(".ds"))


def same_as_reference(path, *, expect_fast=True):
    ps = read_points(path)
    fmt, values, text, notes = slow_read(path)
    assert isinstance(ps.text, _fast.DecimalRows) == expect_fast
    np.testing.assert_array_equal(ps.values, values)
    assert tuple(ps.text) == text and ps.text == text
    assert ps.notes == tuple(notes) and ps.format == fmt
    assert ps.sha256() == PointSet(values, text).sha256()  # the certificates' points hash
    with open(path, "rb") as fh:
        assert ps.input_sha256 == hashlib.sha256(fh.read()).hexdigest()
    return ps


CONTENTS = [
    ("1,0\n0,1\n-1,0\n0,-1\n", True),
    ("x,y\n1,0\n0,1\n-1,0\n0,-1\n", True),
    ("X;Y\n1;0\n0;1\n-1;0\n0;-1\n", True),
    ("1;0\n0;1\n-1;0\n0;-1", True),
    ("1, 0\n 0 ,1  \n\n-1,\t0\n\n\n0,-1\n\n", True),
    ("1,0\r\n0,1\r\n\r\n-1,0\r\n0,-1\r\n", True),
    ("\ufeffx,y\n1,0\n0,1\n-1,0\n0,-1\n", True),
    ("\n\n  a , b \n+1.50,-.25\n3.,0.125\n", True),
    ("x,y,z\n1.5,2,3\n4,5.25,6\n", True),
    ("1 0\n0 1\n", False),                      # white space: the reference parser
    ("# c\n1,0\n0,1\n", False),                 # a comment
    ('"x","y"\n"1","0"\n', False),              # quotes
    ("1,2e3\n4,5\n", False),                    # an exponent
    ("3\n1 2 3\n4 5 6\n7 8 9\n", False),        # a .ds point count
    ("1,0\r0,1\r", False),                      # CR alone
]


@pytest.mark.parametrize("content,expect_fast", CONTENTS)
def test_fast_path_reads_what_the_reference_parser_reads(tmp_path, fast, content,
                                                         expect_fast):
    p = tmp_path / "pts.csv"
    p.write_bytes(content.encode("utf-8"))
    same_as_reference(p, expect_fast=expect_fast)


def random_csv(rng: random.Random) -> tuple[str, int]:
    """A CSV of random plain decimals with random layout: separator, blanks, CRLF, blank
    lines, a header, signs, leading/trailing points and zeros."""
    sep = rng.choice([",", ";"])
    ncols = rng.choice([1, 2, 3])
    eol = rng.choice(["\n", "\r\n"])
    lines = [sep.join(["x", "y", "z"][:ncols])] if rng.random() < 0.5 else []
    for _ in range(rng.randint(1, 60)):
        cells = []
        for _ in range(ncols):
            ip = str(rng.randint(0, 10 ** rng.randint(0, 6)))
            fp = "".join(rng.choice("0123456789") for _ in range(rng.randint(0, 18)))
            c = rng.choice([ip, ip + "." + fp, "." + (fp or "5"), ip + "."])
            c = rng.choice(["", "+", "-"]) + c
            cells.append(rng.choice(["", " ", "\t"]) + c + rng.choice(["", " "]))
        lines.append(sep.join(cells))
        if rng.random() < 0.05:
            lines.append("")
    return eol.join(lines) + rng.choice(["", eol, eol + eol]), ncols


def test_fast_path_on_random_layouts(tmp_path, fast):
    rng = random.Random(20261218)
    for k in range(150):
        p = tmp_path / f"r{k}.csv"
        content, ncols = random_csv(rng)
        p.write_bytes(content.encode())
        ps = read_points(p)
        fmt, values, text, notes = slow_read(p)
        np.testing.assert_array_equal(ps.values, values)
        assert tuple(ps.text) == text and ps.notes == tuple(notes)
        assert ps.sha256() == PointSet(values, text).sha256()
        # a one-column file has no separator: white space mode, the reference parser's
        assert isinstance(ps.text, _fast.DecimalRows) == (ncols > 1)


def test_floats_are_correctly_rounded_near_halfway_points():
    """Arrow's conversion against Python's float() (correctly rounded): decimals within
    1e-25 .. 1e-60 (relative) of the midpoint between two doubles, up to 99 digits."""
    rng = random.Random(7)
    cells = []
    for _ in range(20_000):
        x = rng.uniform(-1e3, 1e3)
        mid = (Decimal(x) + Decimal(float(np.nextafter(x, np.inf)))) / 2
        eps = Decimal(rng.choice([-1, 0, 1])) * Decimal(10) ** -rng.randint(25, 60)
        cells.append(format(mid + eps, "f")[:99])
    data = ("\n".join(f"{c},{c[:17]}" for c in cells) + "\n").encode()
    _, values, rows, _ = _fast.parse_fast(data, ds=False)
    want = np.array([[float(c), float(c[:17])] for c in cells])
    np.testing.assert_array_equal(values, want)
    assert rows[123] == (cells[123], cells[123][:17])


def test_resolution_is_the_finest_decimal_place(fast, tmp_path):
    from tolerance.report._circle import _resolution

    for content, want in [("1.5,2\n3.125,4\n", "0.001"), ("1,2\n3,4\n", "1"),
                          ("1.50 ;2.\r\n3;4.0\r\n", "0.01"), ("-.0001,1\n", "0.0001")]:
        p = tmp_path / "r.csv"
        p.write_bytes(content.encode())
        ps = read_points(p)
        assert isinstance(ps.text, _fast.DecimalRows)
        assert _resolution(ps.text) == want == _resolution(tuple(ps.text))


# --------------------------------------------------------------------------- recovery

def test_relative_path_survives_a_chdir(tmp_path, fast, monkeypatch):
    monkeypatch.chdir(tmp_path)
    with open("rel.csv", "w") as fh:
        fh.write("x,y\n1.5,2\n-3,0.25\n")
    ps = read_points("rel.csv")
    monkeypatch.chdir(tmp_path.parent)
    assert ps.source == "rel.csv" and ps.text[1] == ("-3", "0.25")


def test_rows_are_recovered_from_the_file_and_guarded(tmp_path, fast):
    rows = [(f"{k}.{k % 7}", f"-{k * 3}.25") for k in range(30_000)]  # > one digest block
    p = tmp_path / "big.csv"
    p.write_text("\n".join(",".join(r) for r in rows) + "\n")
    ps = read_points(p)
    assert ps.text._data is None and ps.text._path == str(p)  # the bytes are not kept
    assert ps.text[29_999] == rows[29_999] and ps.text[0] == rows[0]
    assert ps.exact(12_345) == (Fraction("12345.4"), Fraction("-37035.25"))
    # the same length, one digit changed: the next block read is refused
    data = bytearray(p.read_bytes())
    k = data.index(b"\n20000.")
    data[k + 1] = ord("3")
    p.write_bytes(bytes(data))
    with pytest.raises(InvalidInputError, match="changed after it was read"):
        ps.text[20_000]
    # removed after its first read: the open file still holds the bytes that were read
    p.unlink()
    assert ps.text[25_000] == rows[25_000] and ps.text[29_990] == rows[29_990]
    q = tmp_path / "gone.csv"  # removed before any row was asked for
    q.write_text("x,y\n1.5,2\n-3,0.25\n")
    qs = read_points(q)
    q.unlink()
    with pytest.raises(InvalidInputError, match="cannot be read again"):
        qs.text[1]


def test_rows_pickle(tmp_path, fast):
    import pickle

    p = tmp_path / "p.csv"
    p.write_text("x,y\n1.5,2\n-3,0.25\n")
    ps = read_points(p)
    back = pickle.loads(pickle.dumps(ps))
    assert back.text == ps.text == (("1.5", "2"), ("-3", "0.25"))
    assert back.sha256() == ps.sha256() and back.exact(1) == (-3, Fraction(1, 4))


def test_stream_input_keeps_its_bytes(fast):
    raw = b"x,y\n" + b"".join(b"%d.5,%d\n" % (k, -k) for k in range(100))
    ps = read_points(io.BytesIO(raw))
    assert isinstance(ps.text, _fast.DecimalRows) and ps.text._data is not None
    assert ps.text[99] == ("99.5", "-99") and ps.input_sha256 == hashlib.sha256(raw).hexdigest()


def test_dropped_constant_column_keeps_exact_text(tmp_path, fast):
    p = tmp_path / "z.csv"
    p.write_text("x,y,z\n1.5,0,7.0\n0,1.25,7\n-1,0,7.00\n")
    ps = read_points(p, dim=2)
    assert ps.dropped_column == "z" and ps.text == (("1.5", "0"), ("0", "1.25"), ("-1", "0"))
    assert ps.sha256() == PointSet(ps.values, tuple(ps.text)).sha256()
    q = tmp_path / "w.csv"  # equal floats, different decimals: not constant
    q.write_text("x,y,z\n1,0,0.1\n0,1,0.1000000000000000000001\n-1,0,0.1\n")
    assert read_points(q, dim=2).projection is not None


@pytest.mark.parametrize("j", [0, 1, 2])
@pytest.mark.parametrize("sep", [",", ";"])
def test_dropped_column_facts_from_the_bytes(tmp_path, fast, j, sep):
    from tolerance.report._circle import _resolution

    rng = random.Random(j)
    rows = []
    for k in range(3000):
        r = [f"{rng.uniform(-9, 9):.{rng.randint(0, 7)}f}", f"{rng.uniform(-9, 9):.3f}"]
        r.insert(j, "-2.50")
        rows.append(r)
    p = tmp_path / "c.csv"
    p.write_text("\n".join(sep.join(r) for r in rows) + "\n\n")
    ps = read_points(p, dim=2)
    assert ps.dropped_column == "xyz"[j] and ps.text.same_text(0) is None
    assert ps.text.points_sha256 is not None and ps.text.exponent is not None
    full = tuple(ps.text)
    assert full == tuple(tuple(c for i, c in enumerate(r) if i != j) for r in rows)
    assert ps.sha256() == PointSet(ps.values, full).sha256()
    assert _resolution(ps.text) == _resolution(full)


# --------------------------------------------------------------------------- exactness

def test_exact_verdict_on_decimals_that_differ_from_their_floats(tmp_path, fast):
    """(0.6, 0.8) is on the unit circle in decimal, outside it in float64
    (0.6**2 + 0.8**2 = 1 + 4.4e-17 in exact binary): the MCC read from the CSV is the unit
    circle, certified, and the same claim about the floats is refuted."""
    rng = np.random.default_rng(3)
    inner = [(f"{x:.4f}", f"{y:.4f}") for x, y in rng.uniform(-0.6, 0.6, (5000, 2))]
    rows = [("-1", "0"), ("1", "0"), ("0.6", "0.8")] + inner
    p = tmp_path / "mcc.csv"
    p.write_text("x,y\n" + "\n".join(",".join(r) for r in rows) + "\n")
    ps = read_points(p)
    assert isinstance(ps.text, _fast.DecimalRows) and ps.text._data is None
    x, y = ps.exact(2)
    assert x * x + y * y == 1  # the constructed truth: exactly on the circle
    fx, fy = (Fraction(float(c)) for c in ("0.6", "0.8"))
    assert fx * fx + fy * fy > 1  # the floats are outside it
    res = reference.minimum_circumscribed_circle(ps)
    assert res.verification.verdict is Verdict.CERTIFIED
    assert res.center == (0.0, 0.0) and res.radius == 1.0
    floats = PointSet(ps.values)
    claim = Certificate(res.certificate.kind, floats.n, floats.sha256(),
                        res.certificate.claim, res.certificate.witness)
    assert reference.verify(claim, floats).verdict is not Verdict.CERTIFIED


# --------------------------------------------------------------------------- errors

BAD = [
    ("1,2\n3,x\n", "line 2: cell 2 is not a number: 'x'"),
    ("1,2\n3,4,5\n", "line 2: ragged rows"),
    ("1,2\n3,\n", "line 2: cell 2 is empty"),
    ("x,y\n1,2\n3,nan\n", "line 3: cell 2 is 'nan'"),
    ("1,2\n1.2.3,4\n", "line 2: cell 1 is not a number"),
    ("1,2\n3,4e999\n", "line 2"),
    ("x,y\n", "a header line but no points"),
    ("x,y,z\n1,2\n", "the header on line 1 has 3 columns"),
]


@pytest.mark.parametrize("content,message", BAD)
def test_errors_are_the_reference_parsers(tmp_path, monkeypatch, content, message):
    p = tmp_path / "bad.csv"
    p.write_bytes(content.encode())
    with pytest.raises(InvalidInputError) as slow:
        read_points(p)
    monkeypatch.setattr(_fast, "MIN_BYTES", 0)
    with pytest.raises(InvalidInputError) as quick:
        read_points(p)
    assert str(quick.value) == str(slow.value) and message in str(quick.value)
    assert quick.value.row == slow.value.row


def test_error_deep_in_a_large_file_names_its_line(tmp_path):
    rows = [f"{k}.5,{k}.25" for k in range(80_000)]
    rows[54_321] = "1.5,1,5"
    p = tmp_path / "big.csv"
    p.write_text("x,y\n" + "\n".join(rows) + "\n")
    assert p.stat().st_size >= _fast.MIN_BYTES
    with pytest.raises(InvalidInputError, match=r"line 54323: ragged rows"):
        read_points(p)
