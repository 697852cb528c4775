"""Expansion of a study matrix into cases, and readable case ids.

A matrix maps keys to lists of values.  A key is a field of the case (``soil``, ``layout``,
``fluid``, ``vehicle``, ``manoeuvre`` ...) or a dotted path into it
(``manoeuvre.speed_kmh``, ``vehicle.tyre.inflation_pressure_front_bar``).  Keys are combined
as a full product in the order they are declared, except keys listed together in a ``zip``
group, which vary together (their lists must have equal lengths).  ``exclude`` removes every
combination matching all the key/value pairs of one entry (a list value matches any of its
members).
"""

from __future__ import annotations

import copy
import hashlib
import itertools
import json
import re
from dataclasses import dataclass
from typing import Any, Iterable, Mapping, Sequence


class MatrixError(ValueError):
    """A malformed matrix; ``field`` is the dotted position in the study file."""

    def __init__(self, problem: str, field: str):
        super().__init__(problem)
        self.problem = problem
        self.field = field


@dataclass(frozen=True)
class CasePoint:
    """One combination of the matrix: the varied values in declaration order."""

    values: tuple[tuple[str, Any], ...]

    def as_dict(self) -> dict[str, Any]:
        return dict(self.values)


#: Most cases a study may expand to unless the limit is raised (``--max-cases``): every case
#: is resolved and checked before anything runs, and each costs memory and time.
MAX_CASES = 5000


def matrix_size(matrix: Mapping[str, Sequence[Any]] | None, zip_groups: Sequence[Sequence[str]] = ()) -> int:
    """Number of combinations of ``matrix`` before exclusions, counted without expanding it.

    Keys of one ``zip`` group count once (the length of their lists); a malformed matrix is
    counted as far as it can be (:func:`expand` reports its problems).
    """
    matrix = dict(matrix or {})
    zipped: dict[str, int] = {}
    for gi, group in enumerate(zip_groups or ()):
        for k in group if isinstance(group, (list, tuple)) else ():
            zipped.setdefault(k, gi)
    n = 1
    seen_groups: set[int] = set()
    for k, vals in matrix.items():
        size = len(vals) if isinstance(vals, (list, tuple)) else 1
        gi = zipped.get(k)
        if gi is not None:
            if gi in seen_groups:
                continue
            seen_groups.add(gi)
        n *= max(size, 1)
    return n


def check_size(matrix, zip_groups, max_cases: int, field: str = "matrix") -> None:
    """Raise :class:`MatrixError` when the matrix has more than ``max_cases`` combinations."""
    n = matrix_size(matrix, zip_groups)
    if n > max_cases:
        raise MatrixError(f"the matrix has {n:,} combinations, more than the limit of "
                          f"{max_cases:,} cases (raise it with --max-cases)", field)


def _matches(point: Mapping[str, Any], rule: Mapping[str, Any]) -> bool:
    for k, v in rule.items():
        if k not in point:
            return False
        allowed = v if isinstance(v, list) else [v]
        if not any(_canon(point[k]) == _canon(a) for a in allowed):
            return False
    return True


def _canon(value: Any) -> str:
    return json.dumps(value, sort_keys=True, default=str)


def expand(
    matrix: Mapping[str, Sequence[Any]] | None,
    zip_groups: Sequence[Sequence[str]] = (),
    exclude: Sequence[Mapping[str, Any]] = (),
) -> list[CasePoint]:
    """All combinations of ``matrix`` (product, with ``zip`` groups), minus ``exclude``.

    Raises
    ------
    MatrixError
        Empty lists, zip keys not in the matrix or in two groups, zip lists of unequal length,
        exclusions naming keys that are not varied.
    """
    matrix = dict(matrix or {})
    for k, vals in matrix.items():
        if not isinstance(vals, (list, tuple)) or len(vals) == 0:
            raise MatrixError("must be a non-empty list of values", f"matrix.{k}")
    seen: dict[str, int] = {}
    for gi, group in enumerate(zip_groups):
        if len(group) < 2:
            raise MatrixError("a zip group needs at least two keys", f"zip[{gi}]")
        for k in group:
            if k not in matrix:
                raise MatrixError(f"key {k!r} is not in the matrix", f"zip[{gi}]")
            if k in seen:
                raise MatrixError(f"key {k!r} is in two zip groups", f"zip[{gi}]")
            seen[k] = gi
        lengths = {len(matrix[k]) for k in group}
        if len(lengths) > 1:
            raise MatrixError(
                "zipped lists must have the same length ("
                + ", ".join(f"{k}: {len(matrix[k])}" for k in group) + ")", f"zip[{gi}]")
    for ei, rule in enumerate(exclude):
        if not isinstance(rule, Mapping) or not rule:
            raise MatrixError("must be a mapping of matrix keys to values", f"exclude[{ei}]")
        for k in rule:
            if k not in matrix:
                raise MatrixError(f"key {k!r} is not varied in the matrix", f"exclude[{ei}]")

    # factors in declaration order: a zip group sits where its first key is declared
    factors: list[list[tuple[tuple[str, Any], ...]]] = []
    placed: set[int] = set()
    for k in matrix:
        if k in seen:
            gi = seen[k]
            if gi in placed:
                continue
            placed.add(gi)
            keys = list(zip_groups[gi])
            factors.append([tuple((kk, matrix[kk][j]) for kk in keys) for j in range(len(matrix[k]))])
        else:
            factors.append([((k, v),) for v in matrix[k]])
    order = list(matrix)
    points = []
    for combo in itertools.product(*factors):
        flat = dict(kv for part in combo for kv in part)
        if any(_matches(flat, rule) for rule in exclude):
            continue
        points.append(CasePoint(tuple((k, flat[k]) for k in order)))
    return points


# --- applying values to a case --------------------------------------------------------------

def apply_point(base: Mapping[str, Any], point: CasePoint, top_level: Iterable[str]) -> dict:
    """The base case (a plain mapping) with the point's values set.

    A key naming a top-level case field replaces it.  A dotted key walks into nested
    mappings; where the walk meets a reference (a library name or a path string, e.g.
    ``vehicle: defender110``) the remaining path goes into the case's ``overrides`` mapping
    under the full dotted key, which the configuration loader applies before validation.
    """
    case = copy.deepcopy(dict(base))
    top = set(top_level)
    for key, value in point.values:
        parts = key.split(".")
        if len(parts) == 1:
            case[key] = copy.deepcopy(value)
            continue
        if parts[0] not in top:
            raise MatrixError(f"{parts[0]!r} is not a field of a case", f"matrix.{key}")
        node: Any = case
        for i, p in enumerate(parts[:-1]):
            nxt = node.get(p) if isinstance(node, dict) else None
            if isinstance(nxt, dict):
                node = nxt
                continue
            if nxt is None and i > 0:
                node[p] = {}
                node = node[p]
                continue
            case.setdefault("overrides", {})
            case["overrides"] = dict(case["overrides"] or {})
            case["overrides"][key] = copy.deepcopy(value)
            break
        else:
            node[parts[-1]] = copy.deepcopy(value)
    return case


# --- ids --------------------------------------------------------------------------------------

_SAFE = re.compile(r"[^A-Za-z0-9.@+-]+")


def value_label(value: Any) -> str:
    """A short readable label of a matrix value (``'O-L-O'``, ``'1.9'``, ``'ramp_steer-40'``)."""
    if isinstance(value, bool):
        return "on" if value else "off"
    if isinstance(value, float):
        return f"{value:g}"
    if isinstance(value, (int, str)):
        return str(value)
    if isinstance(value, Mapping):
        items = [str(value["type"])] if "type" in value else []
        items += [f"{k}{value_label(v)}" for k, v in value.items() if k != "type"]
        text = "-".join(items) or "{}"
    elif isinstance(value, (list, tuple)):
        text = "-".join(value_label(v) for v in value) or "[]"
    else:
        text = str(value)
    if len(text) > 40:
        digest = hashlib.sha256(_canon(value).encode()).hexdigest()[:6]
        text = f"{text[:32]}~{digest}"
    return text


def _part(key: str, value: Any) -> str:
    label = value_label(value)
    if "." in key or not isinstance(value, (str, Mapping)):
        label = f"{key.rsplit('.', 1)[-1]}{label}"
    return safe_label(label) or "x"


def safe_label(text: str) -> str:
    """``text`` as a file name part: characters other than letters, digits and ``.@+-`` become
    ``-``, no leading or trailing ``-``; a text of dots only (``.``, ``..``: the folder itself or
    its parent as a path) becomes empty."""
    out = _SAFE.sub("-", text).strip("-")
    return "" if not out.strip(".") else out


def case_ids(points: Sequence[CasePoint], base_name: str = "base") -> list[str]:
    """Stable readable ids: the varied values joined by ``_`` (``clay_O-L-O``).

    A name key with a string value contributes the value alone; a dotted or numeric key
    contributes ``<last path part><value>`` (``inflation_pressure_front_bar1.9``).  Without
    varied values the id is ``base_name``.  Ids made equal by sanitising get a suffix of the
    point's content digest.
    """
    raw = ["_".join(_part(k, v) for k, v in p.values) or base_name for p in points]
    counts: dict[str, int] = {}
    for r in raw:
        counts[r] = counts.get(r, 0) + 1
    out = []
    for r, p in zip(raw, points):
        if counts[r] > 1:
            r = f"{r}~{hashlib.sha256(_canon(p.values).encode()).hexdigest()[:6]}"
        out.append(r)
    return out
