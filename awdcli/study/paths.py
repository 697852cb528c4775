"""Values set on every case of a study by case key or dotted path (as a matrix key).

A tuning trial or an uncertainty sample is the study with a few values fixed on all its
cases: ``{"fluids.centre.nominal_viscosity_m2_per_s": 0.3, "fluid": "B"}``.  These
functions check such paths against a loaded study (the check builds the cases, so an
unknown or impossible path is found before anything runs), and prepare the study with the
values set (through :func:`awdcli.study.load.prepare_study`, so a trial's cases are ordinary
cases with content hashes).
"""

from __future__ import annotations

import hashlib
import json
from typing import Any, Iterable, Mapping, Optional

from awdcli.config import StudyConfig
from awdcli.config.loader import CASE_KEYS
from awdcli.errors import InputError
from awdcli.study.spec import CASE_FIELDS

#: Case keys that hold no settable value.
_NOT_SETTABLE = {"kind", "base", "overrides", "name", "description"}


def path_problem(study: StudyConfig, path: str) -> Optional[str]:
    """Why ``path`` cannot be set on the study's cases, judged by its form; None when it may.

    The full check (does the path exist, is the value valid) is :func:`check_values`.
    """
    parts = path.split(".")
    if any(not p for p in parts):
        return f"bad path {path!r}"
    head = parts[0]
    if head not in CASE_FIELDS or head in _NOT_SETTABLE or head not in CASE_KEYS:
        return (f"unknown path {path!r}: it starts with neither a case key nor a case section "
                f"({', '.join(k for k in CASE_FIELDS if k != 'overrides')})")
    if path in study.matrix:
        return f"{path!r} is varied by the study's matrix"
    return None


def check_values(study: StudyConfig, values: Mapping[str, Any], file: object, field: str) -> None:
    """Build every case of ``study`` with ``values`` set; a bad path or value is an InputError.

    The error names ``file`` and ``field`` (the position of the values in the input), the
    path and the reason given by the configuration loader.
    """
    from awdcli.study.matrix import expand

    from awdcli.config.library import resolve_ref
    from awdcli.config.loader import REF_KINDS

    for path, value in values.items():
        why = path_problem(study, path)
        if why:
            raise InputError(why, file, field)
        if path in REF_KINDS and isinstance(value, str):
            # checked on its own too: the study's layout may not use a device or fluid
            try:
                resolve_ref(value, REF_KINDS[path], study.base_dir)
            except InputError as exc:
                raise InputError(f"{path}: {exc.problem}", file, field) from None
    points = expand(study.matrix, study.zip, study.exclude) or []
    for point in points:
        try:
            study.case_with({**dict(values), **point.as_dict()})
        except InputError as exc:
            raise InputError(_explain(exc, values), file, field) from None


def _explain(exc: InputError, values: Mapping[str, Any]) -> str:
    problem = exc.problem
    where = exc.field or ""
    if problem == "unknown field" or "unknown field" in problem:
        hit = next((p for p in values if where and (where == p or where.startswith(p) or p.startswith(where))), None)
        return f"unknown path {hit or where!r} (no such field in the case)"
    return f"{where}: {problem}" if where else problem


def values_digest(values: Mapping[str, Any], n: int = 12) -> str:
    """A short stable digest of a set of values (folder names of trials and samples)."""
    text = json.dumps({str(k): values[k] for k in sorted(values)}, sort_keys=True, default=str)
    return hashlib.sha256(text.encode()).hexdigest()[:n]


def fixed_paths(values: Iterable[str], section: str) -> dict[str, list[str]]:
    """Paths of ``values`` inside a per-position section (``fluids``, ``devices``), by position.

    ``fixed_paths(["fluids.centre.slope_m", "layout"], "fluids") == {"centre": ["slope_m"]}``
    """
    out: dict[str, list[str]] = {}
    for p in values:
        parts = p.split(".")
        if len(parts) >= 3 and parts[0] == section:
            out.setdefault(parts[1], []).append(".".join(parts[2:]))
    return out


def value_at(case: Any, path: str) -> Any:
    """The value at dotted ``path`` of a resolved case (a model or plain data); None if absent."""
    from awdcli.study.hashing import canonical

    node: Any = canonical(case)
    for part in path.split("."):
        if isinstance(node, dict) and part in node:
            node = node[part]
        elif isinstance(node, list) and part.lstrip("-").isdigit() and -len(node) <= int(part) < len(node):
            node = node[int(part)]
        else:
            return None
    return node
