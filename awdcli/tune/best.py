"""``DIR/best/``: the best feasible trial as ready-to-use input files.

* ``fluid_<position>.yaml`` (``kind: fluid``) for every visco position whose fluid a
  variable changes (a fluid field, or the choice of a fluid file);
* ``device_<position>.yaml`` (``kind: device``) likewise for devices;
* ``study.yaml``: the base study with the best values: the written fluid and device files
  referenced per position, a tuned layout (split, unit types) written out in full, every
  other value (manoeuvre, vehicle ...) set in the base case; ``awdcli run best/study.yaml``
  runs it;
* ``best.json``: the trial number, its values, objectives and constraint values.

Every file passes ``awdcli validate``.  When the study's matrix varies the fluid or device
itself, the files hold those of the study's first case.
"""

from __future__ import annotations

import copy
import shutil
from pathlib import Path
from typing import Any, Mapping

import yaml

from awdcli.config import input_dict
from awdcli.config.library import is_path_ref
from awdcli.config.loader import REF_KINDS
from awdcli.outputs import write_json, write_text
from awdcli.study.matrix import CasePoint, apply_point
from awdcli.study.paths import fixed_paths
from awdcli.study.spec import CASE_FIELDS
from awdcli.tune.problem import TuneProblem

BEST = "best"


def row_values(problem: TuneProblem, row: Mapping[str, Any]) -> dict[str, Any]:
    """Path -> value of a trials-table row (categorical labels mapped back to their choices)."""
    out = {}
    for v in problem.variables:
        x = row[v.label]
        if v.type == "categorical":
            x = next((c for c in v.choices or [] if str(c) == str(x)), x)
        elif v.type == "int":
            x = int(x)
        else:
            x = float(x)
        out[v.path] = x
    return out


def _absolute(ref: Any, base_dir: Path | None) -> Any:
    if isinstance(ref, str) and is_path_ref(ref) and base_dir is not None and not Path(ref).is_absolute():
        return str((base_dir / ref).resolve())
    return ref


def _absolute_case(raw: Mapping[str, Any], base_dir: Path | None) -> dict:
    out = copy.deepcopy(dict(raw))
    for k in REF_KINDS:
        if k in out:
            out[k] = _absolute(out[k], base_dir)
    for k in ("fluids", "devices"):
        if isinstance(out.get(k), dict):
            out[k] = {p: _absolute(r, base_dir) for p, r in out[k].items()}
    return out


def _without_none(d: Any) -> Any:
    if isinstance(d, dict):
        return {k: _without_none(v) for k, v in d.items() if v is not None}
    return d


def _touched(values: Mapping[str, Any], section: str, case_key: str, positions: list[str]) -> list[str]:
    if case_key in values or section in values:
        return list(positions)
    return [p for p in fixed_paths(values, section) if p in positions]


def write_best(problem: TuneProblem, row: Mapping[str, Any], out: Path) -> Path:
    """Write ``out/best/`` for the trials-table ``row`` (replacing an older one)."""
    from awdcli.study.load import prepare_study

    values = row_values(problem, row)
    study = problem.source.study
    prepared = prepare_study(study, runner=problem.runner, values=values)
    case = prepared.cases[0].resolved
    positions = list(case.layout.visco_positions())
    tmp = out / f".{BEST}.part"
    shutil.rmtree(tmp, ignore_errors=True)
    tmp.mkdir(parents=True)
    base = _absolute_case(study.base_raw, study.base_dir)
    rest = dict(values)
    trial = int(row["trial"])
    for section, case_key, table in (("fluids", "fluid", case.fluids), ("devices", "device", case.devices)):
        kind = case_key
        for pos in _touched(values, section, case_key, positions):
            doc = input_dict(table[pos])
            doc["name"] = f"{problem.name}-{kind}-{pos}"
            doc["description"] = (f"{kind.capitalize()} at the {pos} found by awdcli tune "
                                  f"{problem.file.name}, trial {trial}")
            fname = f"{kind}_{pos}.yaml"
            write_text(tmp / fname, yaml.safe_dump(doc, sort_keys=False, allow_unicode=True))
            base.setdefault(section, {})
            base[section] = {**dict(base[section] or {}), pos: fname}
            for p in [p for p in rest if p == case_key or p == section or p.startswith(f"{section}.{pos}.")]:
                rest.pop(p)
    laid = [p for p in rest if p == "layout" or p.startswith("layout.")]
    if laid:  # the tuned layout written out in full (split, units, their devices and fluids)
        base["layout"] = _without_none(input_dict(case.layout))
        for p in laid:
            rest.pop(p)
    if rest:
        base = apply_point(base, CasePoint(tuple(rest.items())), CASE_FIELDS)
    doc: dict[str, Any] = {
        "kind": "study",
        "name": f"{problem.name}-best",
        "description": f"The base study of {problem.file.name} with the best feasible values of trial {trial}.",
        "base": base,
    }
    if study.matrix:
        doc["matrix"] = {k: [_absolute(x, study.base_dir) if k in REF_KINDS else x for x in vals]
                         for k, vals in study.matrix.items()}
    if study.zip:
        doc["zip"] = [list(z) for z in study.zip]
    if study.exclude:
        doc["exclude"] = [dict(e) for e in study.exclude]
    if study.metrics:
        doc["metrics"] = list(study.metrics)
    write_text(tmp / "study.yaml", yaml.safe_dump(doc, sort_keys=False, allow_unicode=True))
    summary = {
        "trial": trial,
        "values": values,
        "objectives": {o.label: float(row[o.label]) for o in problem.objectives},
        "constraints": {c.label: float(row[c.label]) for c in problem.constraints},
        "run_dir": str(row.get("run_dir", "")),
    }
    write_json(tmp / "best.json", summary)
    final = out / BEST
    shutil.rmtree(final, ignore_errors=True)
    tmp.rename(final)
    return final
