"""Report metadata: part, drawing, operator, instrument, probe, temperature, customer and
free keys, validated once (:func:`check_meta`) and carried by the report as given."""

from __future__ import annotations

import json
import re
from collections.abc import Iterable, Mapping

__all__ = ["META_KEYS", "META_MAX_KEY", "META_MAX_VALUE", "check_meta", "parse_meta_item",
           "read_meta_file"]

#: the keys a form report names (any other key that passes :func:`check_meta` is allowed)
META_KEYS = ("part", "drawing", "operator", "instrument", "probe", "temperature", "customer")
#: longest key and value (characters)
META_MAX_KEY = 32
META_MAX_VALUE = 200
#: most entries
META_MAX_ENTRIES = 50

_KEY = re.compile(r"[A-Za-z][A-Za-z0-9_.-]*\Z")


def check_meta(items) -> tuple[tuple[str, str], ...]:
    """Validated metadata as ``((key, value), ...)`` in the given order.

    A key is a letter followed by letters, digits, ``_``, ``.`` or ``-`` (at most
    :data:`META_MAX_KEY` characters; lower-cased: ``Part`` and ``part`` are one key); a
    value is a non-empty string of printable characters (``str.isprintable``: no control
    characters, tabs or line breaks) of at most :data:`META_MAX_VALUE` characters, with
    surrounding blanks removed.  A number is taken as its ``str``; a key given twice, a
    bool, ``None`` or any other type is a ``ValueError`` that names the entry.

    Parameters
    ----------
    items : mapping or iterable of (key, value)

    Returns
    -------
    tuple of (str, str)

    Examples
    --------
    >>> from tolerance.report import check_meta
    >>> check_meta({"Part": "Shaft 42-A", "temperature": 20.1})
    (('part', 'Shaft 42-A'), ('temperature', '20.1'))
    >>> check_meta([("operator", "line\\nbreak")])
    Traceback (most recent call last):
    ...
    ValueError: meta 'operator': the value must be printable text (no control characters, tabs or line breaks)
    """
    pairs = list(items.items()) if isinstance(items, Mapping) else list(items or ())
    if len(pairs) > META_MAX_ENTRIES:
        raise ValueError(f"meta: at most {META_MAX_ENTRIES} entries; got {len(pairs)}")
    out: dict[str, str] = {}
    for pair in pairs:
        try:
            key, value = pair
        except (TypeError, ValueError):
            raise ValueError(f"meta: an entry must be a (key, value) pair; got {pair!r}") \
                from None
        if not isinstance(key, str) or not _KEY.match(key) or len(key) > META_MAX_KEY:
            raise ValueError(f"meta key {key!r}: a letter then letters, digits, '_', '.' or "
                             f"'-', at most {META_MAX_KEY} characters")
        key = key.lower()
        if isinstance(value, bool) or not isinstance(value, (str, int, float)):
            raise ValueError(f"meta {key!r}: the value must be text or a number; got "
                             f"{type(value).__name__}")
        text = str(value).strip()
        if not text:
            raise ValueError(f"meta {key!r}: the value is empty")
        if not text.isprintable():
            raise ValueError(f"meta {key!r}: the value must be printable text (no control "
                             "characters, tabs or line breaks)")
        if len(text) > META_MAX_VALUE:
            raise ValueError(f"meta {key!r}: the value has {len(text)} characters; at most "
                             f"{META_MAX_VALUE}")
        if key in out:
            raise ValueError(f"meta {key!r}: given twice")
        out[key] = text
    return tuple(out.items())


def parse_meta_item(text: str) -> tuple[str, str]:
    """``"KEY=VALUE"`` as ``(KEY, VALUE)`` (split at the first ``=``; checked later by
    :func:`check_meta`).

    Examples
    --------
    >>> from tolerance.report import parse_meta_item
    >>> parse_meta_item("drawing=D-1234 rev. B=2")
    ('drawing', 'D-1234 rev. B=2')
    """
    key, sep, value = text.partition("=")
    if not sep:
        raise ValueError(f"meta {text!r}: expected KEY=VALUE")
    return key.strip(), value


def read_meta_file(text: str, name: str = "meta file") -> list[tuple[str, str]]:
    """The entries of a metadata sidecar: a JSON object (``{"part": "Shaft 42-A"}``),
    or ``KEY=VALUE`` lines (blank lines and lines starting with ``#`` skipped).

    Parameters
    ----------
    text : str
        The file's content.
    name : str
        The file's name, for the error messages.

    Returns
    -------
    list of (str, value)
        Unchecked entries (:func:`check_meta` checks them).

    Examples
    --------
    >>> from tolerance.report import read_meta_file
    >>> read_meta_file('{"part": "P-7", "temperature": 20.5}')
    [('part', 'P-7'), ('temperature', 20.5)]
    >>> read_meta_file("# shop floor\\noperator = A. Smith\\n\\nprobe=2 mm ruby\\n")
    [('operator', ' A. Smith'), ('probe', '2 mm ruby')]
    """
    if text.lstrip().startswith("{"):
        try:
            doc = json.loads(text, object_pairs_hook=list)
        except ValueError as exc:
            raise ValueError(f"{name}: not valid JSON ({exc})") from None
        if not isinstance(doc, list):
            raise ValueError(f"{name}: a JSON sidecar must be one object of key: value")
        return [(k, v) for k, v in doc]
    out = []
    for number, line in enumerate(text.splitlines(), 1):
        if not line.strip() or line.lstrip().startswith("#"):
            continue
        try:
            out.append(parse_meta_item(line))
        except ValueError:
            raise ValueError(f"{name}, line {number}: expected KEY=VALUE; got "
                             f"{line.strip()[:40]!r}") from None
    return out
