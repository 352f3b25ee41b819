"""Batch evaluation: many files, one feature, one JSON record per file (docs/batch.md).

Each file is evaluated by the code of its single-file command (``tolerance circle``,
``line``, ``plane``, ``sphere``, ``cylinder``, ``cone``): the record's ``report`` is exactly
the document that command prints with ``--json``, plus the file's path, the SHA-256 of its
bytes, the exit code that command would give and its error, if any.  The same function runs
in this process, in local worker processes or on a ``dask.distributed`` cluster (dask is
imported only for a client or ``--scheduler``).

Evaluating (``_evaluate.py``, ``_run.py``)
    evaluate_file (one record), evaluate_many (an iterator of records; ``jobs`` local
    processes or ``client`` a dask client), local_cluster (a LocalCluster client),
    FEATURES, AUTO_DEFAULT (``feature="auto"``: 2 columns a circle, 3 a plane),
    RECORD_SCHEMA (``"tolerance.batch/1"``), file_sha256
Inputs (``_inputs.py``)
    expand_inputs (globs, folders, a manifest), read_manifest, POINT_SUFFIXES
Results (``_results.py``, ``_summary.py``)
    ResultsFile (atomic appends of whole lines, fsync), read_results (a torn last line of
    a killed run detected and repaired), summary_csv, latest_records

Examples
--------
>>> import os, tempfile
>>> from tolerance.batch import evaluate_many
>>> d = tempfile.mkdtemp()
>>> with open(os.path.join(d, "ring.csv"), "w") as fh:
...     _ = fh.write("2,0\\n0,2.5\\n-2,0\\n0,-2.5\\n")
>>> [r["report"]["references"]["MCC"]["radius"] for r in evaluate_many([fh.name])]
[2.5]
"""

from ._evaluate import AUTO_DEFAULT, FEATURES, RECORD_SCHEMA, evaluate_file, file_sha256
from ._inputs import POINT_SUFFIXES, expand_inputs, read_manifest
from ._results import ResultsFile, read_results
from ._run import evaluate_many, local_cluster
from ._summary import latest_records, summary_csv

__all__ = ["evaluate_file", "evaluate_many", "local_cluster", "FEATURES", "AUTO_DEFAULT",
           "RECORD_SCHEMA", "file_sha256", "expand_inputs", "read_manifest",
           "POINT_SUFFIXES", "ResultsFile", "read_results", "summary_csv", "latest_records"]
