"""Content hashes of fully resolved case inputs.

The hash covers everything a result depends on: the resolved case (every parameter of the
vehicle, soil, layout, devices, fluids, manoeuvre and solver, after references and overrides
are applied), the case runner, the awdcli version and a fingerprint of the package's code
(:func:`code_fingerprint`).  Any change to an input file changes the resolved case and
therefore the hash; any change to the code (an upgrade from source, a local edit) changes the
fingerprint, so a study re-run into the same output folder computes its cases again instead
of reusing results of other code.
"""

from __future__ import annotations

import functools
import hashlib
import json
import math
from pathlib import Path
from typing import Any

from awdcli import __version__

#: The package's source folder (what :func:`code_fingerprint` hashes by default).
PACKAGE_DIR = Path(__file__).resolve().parents[1]


@functools.lru_cache(maxsize=None)
def code_fingerprint(root: Path = PACKAGE_DIR) -> str:
    """SHA-256 hex digest of the Python sources under ``root`` (relative paths and contents,
    in sorted order; compiled caches and data files are not part of it: the data a case
    uses is in its resolved inputs)."""
    h = hashlib.sha256()
    for path in sorted(Path(root).rglob("*.py")):
        if "__pycache__" in path.parts:
            continue
        h.update(path.relative_to(root).as_posix().encode("utf-8") + b"\0")
        h.update(path.read_bytes() + b"\0")
    return h.hexdigest()


def canonical(obj: Any) -> Any:
    """A JSON-ready copy of ``obj`` with sorted keys, floats normalised (``-0.0 -> 0.0``)."""
    if hasattr(obj, "model_dump"):
        obj = obj.model_dump(mode="json", by_alias=True)
    if isinstance(obj, dict):
        return {str(k): canonical(v) for k, v in sorted(obj.items(), key=lambda kv: str(kv[0]))}
    if isinstance(obj, (list, tuple)):
        return [canonical(v) for v in obj]
    if isinstance(obj, float):
        if math.isnan(obj):
            return "nan"
        return 0.0 if obj == 0 else float(repr(obj)) if math.isfinite(obj) else str(obj)
    if hasattr(obj, "item") and callable(obj.item):  # numpy scalar
        return canonical(obj.item())
    if obj is None or isinstance(obj, (bool, int, str)):
        return obj
    return str(obj)


def content_hash(resolved_case: Any, runner: str) -> str:
    """SHA-256 hex digest of the resolved case, the runner name, the awdcli version and the
    code fingerprint (:func:`code_fingerprint`).

    The case's ``name`` and ``description`` are left out (they label, not define, a case).
    """
    case = canonical(resolved_case)
    if isinstance(case, dict):
        # labels only: the same inputs under another name are the same computation
        case = {k: v for k, v in case.items() if k not in ("name", "description")}
    doc = {"awdcli_version": __version__, "code": code_fingerprint(), "runner": runner, "case": case}
    text = json.dumps(doc, sort_keys=True, separators=(",", ":"), ensure_ascii=True)
    return hashlib.sha256(text.encode("utf-8")).hexdigest()
