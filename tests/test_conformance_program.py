"""Grading programs run per case (conformance.run_program, ``grade --program``) and the HTML
conformance report (``grade --html``).

The programs under test are small Python scripts: a correct one (our own LS or MZ, printed
with repr), one wrong by a known amount (1e-6 added to the radius), one that crashes, one
that hangs beyond the timeout (with a child process of its own), one that answers garbage.
Thresholds written before the run: the correct program passes every case at the default
MPE; the biased one fails exactly the size parameter on every case; crash, timeout and
garbage fail every case with the reason, and the command exits 4, never 3 or a traceback.
"""

import json
import shlex
import sys
import time
from html.parser import HTMLParser

import pytest

from conformance import grade_suite, parse_program_output, run_program
from reference import InvalidInputError
from tolerance.cli import main

PY = shlex.quote(sys.executable)

FIT = r'''
import json, sys
import reference
from tolerance import read_points
inp, out, element, criterion = sys.argv[1:5]
bias = float(sys.argv[5]) if len(sys.argv) > 5 else 0.0
decimals = int(sys.argv[6]) if len(sys.argv) > 6 else None
pts = read_points(inp, dim=2 if element in ("circle", "line") else 3)
if criterion == "LS":
    r = getattr(reference, "least_squares_" + element)(pts)
    form = None
else:
    r = getattr(reference, "minimum_zone_" + element)(pts)
    form = {"circle": "ront", "line": "straightness", "plane": "flatness",
            "sphere": "form"}[element]
    form = getattr(r, form)
fmt = repr if decimals is None else (lambda x: f"{x:.{decimals}f}")
doc = {}
if element in ("circle", "sphere"):
    doc["center"] = [fmt(x) for x in r.center]
    rad = (r.r_inner + r.r_outer) / 2 if form is not None else r.radius
    doc["radius"] = fmt(rad + bias)
else:
    doc["center"] = [fmt(x) for x in r.point]
    doc["direction"] = [fmt(x) for x in (r.direction if element == "line" else r.normal)]
if form is not None:
    doc["form"] = fmt(form)
# numbers written as printed: JSON numbers without quotes
text = "{" + ", ".join(f'"{k}": ' + (f"[{', '.join(v)}]" if isinstance(v, list) else v)
                       for k, v in doc.items()) + "}"
open(out, "w").write(text)
'''
CRASH = "import sys\nprint('segmentation fault (simulated)', file=sys.stderr)\nraise SystemExit(139)\n"
HANG = ("import subprocess, sys, time\n"
        "subprocess.Popen([sys.executable, '-c', 'import time; time.sleep(60)'])\n"
        "time.sleep(60)\n")
GARBAGE = "import sys\nopen(sys.argv[2], 'w').write('the circle looks fine to me')\n"


@pytest.fixture(scope="module")
def suite(tmp_path_factory):
    out = tmp_path_factory.mktemp("suite") / "circle-LS"
    assert main(["conformance", "generate", "--element", "circle", "--criterion", "LS",
                 "--family", "offset", "--count", "3", "--seed", "5", "--out", str(out)]) == 0
    return out


@pytest.fixture(scope="module")
def scripts(tmp_path_factory):
    d = tmp_path_factory.mktemp("programs")
    paths = {}
    for name, text in (("fit", FIT), ("crash", CRASH), ("hang", HANG),
                       ("garbage", GARBAGE)):
        paths[name] = d / f"{name}.py"
        paths[name].write_text(text)
    return paths


def _cmd(script, *extra):
    return " ".join([PY, shlex.quote(str(script)), "{input}", "{output}", "{element}",
                     "{criterion}", *extra])


def test_correct_and_biased_programs(suite, scripts):
    runs = run_program(suite, _cmd(scripts["fit"]))
    assert [r.status for r in runs.values()] == ["ok"] * 3
    good = grade_suite(suite, {k: r.result for k, r in runs.items()})
    assert good["passed"], [g.message for g in good["grades"].values()]
    runs = run_program(suite, _cmd(scripts["fit"], "1e-6"))
    bad = grade_suite(suite, {k: r.result for k, r in runs.items()})
    assert bad["summary"]["size"]["failed"] == bad["summary"]["size"]["graded"] == 3
    assert all(s["failed"] == 0 for k, s in bad["summary"].items() if k != "size")
    for g in bad["grades"].values():
        # charged 1e-6 less the printed digits' allowance (repr: none) and the reference's
        assert g.parameters["size"].value == pytest.approx(1e-6, rel=1e-3)
        assert g.message.startswith("fails size")
    # the correct program printing 6 decimals passes with an MPE of 1e-6
    argv = ["conformance", "grade", str(suite), "--program", _cmd(scripts["fit"], "0", "6")]
    assert main(argv + ["--mpe", "1e-6"]) == 0


def test_crash_timeout_and_garbage_are_graded_failures(suite, scripts):
    runs = run_program(suite, _cmd(scripts["crash"]), cases=[])
    assert runs == {}
    runs = run_program(suite, _cmd(scripts["crash"]))
    assert {r.status for r in runs.values()} == {"crashed"}
    assert all(r.message == "exit status 139: segmentation fault (simulated)"
               for r in runs.values())
    t0 = time.monotonic()
    one = sorted(runs)[:1]
    hung = run_program(suite, _cmd(scripts["hang"]), timeout=1.0, cases=one)
    # killed with its child at the timeout (a generous bound: the machine is shared)
    assert time.monotonic() - t0 < 30
    assert hung[one[0]].status == "timeout" and "1 s" in hung[one[0]].message
    runs = run_program(suite, _cmd(scripts["garbage"]), cases=one)
    assert runs[one[0]].status == "bad-output"
    assert "unreadable answer" in runs[one[0]].message
    runs = run_program(suite, "/nonexistent/fitter {input}", cases=one)
    assert runs[one[0]].status == "not-started"
    g = grade_suite(suite, {}, failures={one[0]: "timeout: no answer"})
    assert not g["passed"] and g["grades"][one[0]].message == "timeout: no answer"
    assert g["grades"][sorted(g["grades"])[1]].message == "no result"


def test_program_arguments_are_checked():
    with pytest.raises(InvalidInputError, match=r"must contain \{input\}"):
        run_program(".", "fit {output}")
    with pytest.raises(InvalidInputError, match="timeout must be"):
        run_program(".", "fit {input}", timeout=0)


def test_answer_layouts():
    assert parse_program_output("id,center_x,center_y,radius,form\nc,1,2.0,3.5,\n") == \
        {"center": ["1", "2.0"], "radius": "3.5"}
    assert parse_program_output('{"direction": [0.6, 0.8], "form": 1E-3}') == \
        {"direction": ["0.6", "0.8"], "form": "1E-3"}
    for bad, msg in (("", "empty"), ("[1, 2]", "must be an object"),
                     ('{"radius": [1]}', "radius must be a number"),
                     ('{"center": 1}', "center must be a list"),
                     ("radius\n1\n2\n", "one row"), ("colour\nred\n", "unknown columns"),
                     ('{"name": "x"}', "none of center")):
        with pytest.raises(InvalidInputError, match=msg):
            parse_program_output(bad)


def test_unusable_values_fail_the_case_not_the_run(suite):
    ids = sorted(read_ids(suite))
    res = {ids[0]: {"radius": "1e999999999"}, ids[1]: {"center": ["1"], "radius": "1"},
           ids[2]: {"radius": "nan"}}
    g = grade_suite(suite, res)
    assert all(g["grades"][k].message.startswith("unusable result") for k in ids)


def read_ids(suite):
    return [c["id"] for c in json.loads((suite / "manifest.json").read_text())["cases"]]


class _Rows(HTMLParser):
    def __init__(self):
        super().__init__()
        self.tables, self.summary, self.fails, self.links, self.external = [], 0, 0, [], []
        self.plots, self.dots = 0, 0

    def handle_starttag(self, tag, attrs):
        a = dict(attrs)
        if tag == "table" and a.get("class") == "cases":
            self.tables.append([a["data-program"], a["data-element"], 0, 0])
        if tag == "tr" and (a.get("class") or "").startswith("case"):
            self.tables[-1][2] += 1
            self.tables[-1][3] += "failed" in a["class"]
        if tag == "tr" and a.get("class") == "program":
            self.summary += 1
        if tag == "a":
            self.links.append(a["href"])
        if tag == "svg":
            self.plots += 1
        if tag == "circle":
            self.dots += 1
        if tag in ("script", "link", "img") or (a.get("src") or "").startswith("http"):
            self.external.append(tag)


def test_html_report_structure_and_output_safety(suite, scripts, tmp_path, capsys):
    good = tmp_path / "good.json"
    good.write_text(json.dumps([{"id": k, "radius": "1"} for k in read_ids(suite)]))
    report = tmp_path / "report.html"
    argv = ["conformance", "grade", str(suite), "--program", _cmd(scripts["fit"]),
            "--program", _cmd(scripts["crash"]), "--results", str(good),
            "--html", str(report)]
    assert main(argv) == 4  # the crash and the results file fail
    out = capsys.readouterr().out
    assert "3 of 3 cases passed" in out and "crashed: exit status 139" in out
    p = _Rows()
    p.feed(report.read_text())
    assert p.summary == 3 and not p.external
    # the offset family varies n, the offset and the form: three plots per program, one
    # dot per case in each
    assert p.plots == 9 and p.dots == 27
    # one table per program (one element), one row per case; results file first
    assert [(t[0], t[1], t[2]) for t in p.tables] == [(str(i), "circle", 3) for i in range(3)]
    assert [t[3] for t in p.tables] == [3, 0, 3]
    assert sum(h.endswith(".csv") for h in p.links) == 9
    assert all((tmp_path / h).resolve().parent == suite.resolve()
               for h in p.links if h.endswith(".csv"))
    before = report.read_bytes()
    # never over an existing file without --force; never over a suite file at all
    assert main(argv) == 3
    assert "give --force" in capsys.readouterr().err and report.read_bytes() == before
    fit_only = ["conformance", "grade", str(suite), "--program", _cmd(scripts["fit"])]
    assert main(fit_only + ["--html", str(report), "--force"]) == 0
    assert report.read_bytes() != before and "FAIL" not in report.read_text().split(
        "<h2>Program 1")[1].replace("FAIL</span> 0", "")
    assert main(["conformance", "grade", str(suite), "--results", str(good), "--html",
                 str(suite / "manifest.json"), "--force"]) == 2
    assert "unknown file extension '.json'" in capsys.readouterr().err
    with pytest.raises(SystemExit) as e:
        main(["conformance", "grade", str(suite)])
    assert e.value.code == 2
