"""The summary CSV of a batch: one row per file, its form values and verdicts."""

from __future__ import annotations

import csv
import io

__all__ = ["summary_csv", "latest_records"]

#: the form value of a reference entry, by report schema (circle, line, plane, elements)
_FORM_KEYS = ("ront", "straightness", "flatness", "form")

_FIXED = ("path", "feature", "input_sha256", "n_points", "exit_code", "error_kind", "error")


def latest_records(records) -> list[dict]:
    """One record per path, the last one given for it (a file whose content changed
    between runs has a newer record), in the order the paths first appear.

    Examples
    --------
    >>> recs = [{"path": "a", "n": 1}, {"path": "b", "n": 2}, {"path": "a", "n": 3}]
    >>> latest_records(recs)
    [{'path': 'a', 'n': 3}, {'path': 'b', 'n': 2}]
    """
    last = {}
    for rec in records:
        last[rec["path"]] = rec  # a dict keeps the first insertion's place
    return list(last.values())


def _form(entry):
    for key in _FORM_KEYS:
        if key in entry:
            return entry[key]
    return None


def summary_csv(records) -> str:
    """The summary CSV of ``records`` (:func:`latest_records` of them).

    Columns ``path, feature, input_sha256, n_points, exit_code, error_kind, error``, then
    for every reference that appears (in order of appearance: ``LSC, MZC, MCC, MIC`` for
    circles, ``LS, MZ, ...`` for the others) its form value (RONt, straightness,
    flatness or the element's form, full precision, in the input's unit) and
    ``<reference>_verdict``; empty where a file has no such entry or it was not evaluated.

    Parameters
    ----------
    records : iterable of dict
        ``tolerance.batch/1`` records.

    Returns
    -------
    str

    Examples
    --------
    >>> rec = {"path": "a.csv", "feature": "line", "input_sha256": "ab", "exit_code": 0,
    ...        "error": None, "report": {"n_points": 4, "references": {
    ...            "LS": {"evaluated": True, "straightness": 0.5},
    ...            "MZ": {"evaluated": True, "straightness": 0.25, "verdict": "certified"}}}}
    >>> print(summary_csv([rec]), end="")
    path,feature,input_sha256,n_points,exit_code,error_kind,error,LS,LS_verdict,MZ,MZ_verdict
    a.csv,line,ab,4,0,,,0.5,,0.25,certified
    """
    records = latest_records(records)
    refs = {}
    for rec in records:
        for name in ((rec.get("report") or {}).get("references") or {}):
            refs.setdefault(name, None)
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow([*_FIXED, *(c for r in refs for c in (r, f"{r}_verdict"))])
    for rec in records:
        report = rec.get("report") or {}
        err = rec.get("error") or {}
        row = [rec.get("path"), rec.get("feature"), rec.get("input_sha256"),
               report.get("n_points"), rec.get("exit_code"), err.get("kind"),
               err.get("message")]
        entries = report.get("references") or {}
        for name in refs:
            e = entries.get(name) or {}
            ok = e.get("evaluated", False)
            row += [_form(e) if ok else None, e.get("verdict") if ok else None]
        w.writerow(["" if v is None else repr(v) if isinstance(v, float) else v
                    for v in row])
    return buf.getvalue()
