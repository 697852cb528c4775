"""A sampled study: the design's values of every case and the prepared study that runs them.

:func:`prepare_sampled` adds one key, ``sample`` (the row of the design, 0..rows-1), after the
study's own matrix keys.  The study's :func:`~awdcli.study.spec.prepare` then expands the
product (every matrix cell times every row), and the ``resolve`` callable given to it sets the
row's parameter values by their dotted paths, as a matrix sets its dotted keys (they become
overrides of the resolved case).  Each sampled case is therefore an ordinary case with an id
(``O-L-O_sample7``), a content hash (the cache entry) and a time history.
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any, Optional

import numpy as np
import pandas as pd
import yaml

from awdcli.config import StudyConfig
from awdcli.config.overrides import get_path, paths_overlap
from awdcli.config.schemas.sample import SampleConfig, parse_criterion
from awdcli.config.units import GRAVITY, field_unit
from awdcli.errors import InputError
from awdcli.metrics.registry import group_of
from awdcli.outputs import write_table, write_text
from awdcli.sample.analysis import SAMPLE_KEY
from awdcli.sample.design import unit_points
from awdcli.sample.distributions import quantile, to_field_unit
from awdcli.study.matrix import MAX_CASES
from awdcli.study.load import context_from_case, load_study_or_case, prepare_study, spec_from_config
from awdcli.study.runner import DEFAULT_RUNNER, Runner
from awdcli.study.spec import CASE_FIELDS, HEADLINE_METRIC, PreparedStudy, prepare

#: The resolved sample block in a run directory.
PLAN_FILE = "sample.resolved.yaml"
#: Parameter values of every sampled case.
SAMPLES_FILE = "samples.csv"
#: Tables of the evaluation (written after the cases; removed when a new run starts).
TABLES = ("uncertainty.csv", "go.csv", "robustness.csv", "sensitivity.csv")


@dataclass
class SamplePlan:
    """The design of a sampled study and the values of each row."""

    config: SampleConfig
    names: list[str]
    values: np.ndarray  # (rows, D): field units, or factors of relative parameters
    cell_keys: list[str]
    headline: Optional[str]
    zip: list[list[str]] = field(default_factory=list)
    robustness: list[dict[str, Any]] = field(default_factory=list)
    figures: list[dict[str, Any]] = field(default_factory=list)
    file: str = "<study>"

    @property
    def rows(self) -> int:
        return int(self.values.shape[0])

    def partners(self, keys) -> set[str]:
        """``keys`` and every matrix key zipped with one of them."""
        out = set(keys)
        for group in self.zip:
            if out & set(group):
                out |= set(group)
        return out

    def label_keys(self) -> list[str]:
        """Matrix keys that name a cell in charts: a zip group by its first key."""
        out = []
        for k in self.cell_keys:
            group = next((g for g in self.zip if k in g), None)
            if group is None or group[0] == k:
                out.append(k)
        return out

    def document(self) -> dict[str, Any]:
        """The content of ``sample.resolved.yaml`` (what the evaluation and ``report`` read)."""
        c = self.config
        params = {}
        for name in self.names:
            d = c.parameters[name].model_dump(mode="json", exclude_none=True)
            d["field_unit"] = "-" if d.get("relative") else (field_unit(name) or "as the field's name")
            params[name] = d
        return {
            "design": c.design, "n": c.n, "seed": c.seed, "second_order": c.second_order,
            "rows_per_cell": self.rows, "parameters": params, "names": list(self.names),
            "correlation": [e.model_dump(mode="json") for e in c.correlation],
            "cell_keys": list(self.cell_keys), "label_keys": self.label_keys(),
            "go": list(c.go), "headline": self.headline,
            "robustness": self.robustness, "figures": self.figures,
        }


@dataclass
class SampledStudy:
    """A prepared study whose cases are the sample, with its plan."""

    study: PreparedStudy
    plan: SamplePlan


def _check_paths(cfg: SampleConfig, study: StudyConfig, file: str) -> None:
    for path, dist in cfg.parameters.items():
        where = f"sample.parameters.{path}"
        head = path.split(".")[0]
        if "." not in path or head not in CASE_FIELDS:
            raise InputError(f"not a dotted path into a case (starting with one of {', '.join(CASE_FIELDS)})",
                             file, where)
        for key in study.matrix:
            if paths_overlap(path, key):
                scales_parent = dist.relative and len(key) < len(path)
                if not scales_parent:
                    hint = "" if dist.relative or key == path else \
                        " (a relative distribution may scale a field of a value the matrix varies)"
                    raise InputError(f"the matrix also varies {key!r}: a path is varied by the matrix "
                                     f"or sampled, not both{hint}", file, where)
        try:
            value = get_path(study.base, path)
        except KeyError as exc:
            raise InputError(f"the case has no field {exc.args[0]!r}", file, where) from None
        if isinstance(value, bool) or not isinstance(value, float):
            kind = "an integer" if isinstance(value, int) and not isinstance(value, bool) else "not a number"
            raise InputError(f"the field is {kind}; only real-valued fields can be sampled", file, where)
        if dist.unit is not None and not dist.relative:
            try:
                to_field_unit(np.array([1.0]), dist, path)
            except ValueError as exc:
                raise InputError(str(exc), file, f"{where}.unit") from None


def _check_metric(metric: str, file: str, where: str) -> None:
    try:
        group_of(metric)
    except ValueError as exc:
        raise InputError(str(exc), file, where) from None


def _robustness(cfg: SampleConfig, prepared: PreparedStudy, plan: "SamplePlan", file: str) -> list[dict]:
    """Robustness entries with their groups: the matrix keys neither the reference selects
    nor are zipped with one it selects."""
    cell_keys = plan.cell_keys
    if cfg.robustness:
        entries = []
        for i, r in enumerate(cfg.robustness):
            bad = [k for k in r.reference if k not in cell_keys]
            if bad:
                raise InputError(f"{bad[0]!r} is not a matrix key", file, f"sample.robustness[{i}].reference")
            _check_metric(r.metric, file, f"sample.robustness[{i}].metric")
            entries.append({"metric": r.metric, "reference": dict(r.reference), "better": r.better})
    else:
        entries = [{"metric": r["metric"], "reference": dict(r["reference"]), "better": "higher"}
                   for r in prepared.ratings if isinstance(r["reference"], dict)
                   and all(k in cell_keys for k in r["reference"])]
    for e in entries:
        e["group_by"] = [k for k in cell_keys if k not in plan.partners(e["reference"])]
    return entries


def _figures(cfg: SampleConfig, plan: SamplePlan, file: str) -> list[dict]:
    entries = [f.model_dump(mode="json", exclude_none=True) for f in cfg.figures]
    if not entries:
        for r in plan.robustness:
            entries.append({"type": "rating_bars", "metric": r["metric"]})
        if cfg.go:
            entries.append({"type": "go_probability"})
        if plan.headline:
            entries.append({"type": "uncertainty_bars", "metric": plan.headline})
            entries.append({"type": "sobol" if cfg.design == "saltelli" else "tornado", "metric": plan.headline})
            if len(plan.names) >= 2:
                entries.append({"type": "mobility_map", "x": plan.names[0], "y": plan.names[1],
                                "z": "go" if cfg.go else plan.headline})
    used: set[str] = set()
    out = []
    for i, e in enumerate(entries):
        where = f"sample.figures[{i}]"
        t = e["type"]
        if t in ("uncertainty_bars", "sobol", "tornado", "rating_bars"):
            e.setdefault("metric", plan.headline)
            if not e.get("metric"):
                raise InputError("needs a metric", file, f"{where}.metric")
            _check_metric(e["metric"], file, f"{where}.metric")
        if t == "rating_bars" and not any(r["metric"] == e["metric"] for r in plan.robustness):
            raise InputError(f"no robustness entry rates {e['metric']!r}", file, f"{where}.metric")
        if t == "sobol" and cfg.design != "saltelli":
            raise InputError("Sobol' indices need the saltelli design (use tornado)", file, f"{where}.type")
        if t == "go_probability" and not cfg.go:
            raise InputError("needs go criteria (sample.go)", file, f"{where}.type")
        if t == "mobility_map":
            for axis in ("x", "y"):
                if e.get(axis) not in plan.names:
                    raise InputError(f"must name a sampled parameter ({', '.join(plan.names)})", file,
                                     f"{where}.{axis}")
            if e["x"] == e["y"]:
                raise InputError("x and y must differ", file, f"{where}.y")
            e.setdefault("z", "go" if cfg.go else plan.headline)
            if e["z"] == "go":
                if not cfg.go:
                    raise InputError("z: go needs go criteria (sample.go)", file, f"{where}.z")
            elif not e["z"]:
                raise InputError("needs z (a metric or go)", file, f"{where}.z")
            else:
                _check_metric(e["z"], file, f"{where}.z")
        name = e.get("name") or (t if t not in used else f"{t}_{i + 1}")
        if name in used:
            raise InputError(f"figure name {name!r} is used by an earlier figure", file, f"{where}.name")
        used.add(name)
        e["name"] = name
        out.append(e)
    return out


def prepare_sampled(study: StudyConfig, runner: Runner = DEFAULT_RUNNER,
                    output_format: Optional[str] = None) -> SampledStudy:
    """The sampled cases of a study with a ``sample`` block, resolved and checked.

    Raises
    ------
    InputError
        For a bad sample block (paths, units, metrics, figures), a path the matrix also
        varies, or a sampled value outside its field's valid range.
    """
    cfg = study.sample
    if cfg is None:
        raise InputError("the study has no sample block", study.source or "<study>", "sample")
    spec = spec_from_config(study)
    file = spec.file or "<study>"
    if output_format:
        spec = replace(spec, output_format=output_format)
    if cfg.design == "saltelli":
        try:
            import SALib  # noqa: F401
        except ImportError:
            raise InputError("the saltelli design needs SALib (pip install 'awdcli[sample]')", file,
                             "sample.design") from None
    _check_paths(cfg, study, file)
    names = list(cfg.parameters)
    u = unit_points(cfg)
    cols = []
    for j, name in enumerate(names):
        dist = cfg.parameters[name]
        cols.append(to_field_unit(quantile(dist, u[:, j]), dist, name))
    values = np.column_stack(cols)
    cell_keys = list(spec.matrix)

    metrics = list(spec.metrics) or ["default"]
    for i, text in enumerate(cfg.go):
        metric = parse_criterion(text)[0]
        _check_metric(metric, file, f"sample.go[{i}]")
        if metric not in metrics:
            metrics.append(metric)
    for i, r in enumerate(cfg.robustness):
        _check_metric(r.metric, file, f"sample.robustness[{i}].metric")
        if r.metric not in metrics:
            metrics.append(r.metric)
    ratings = None if spec.ratings is None else [
        {**r, "group_by": [*r["group_by"], SAMPLE_KEY]} for r in spec.ratings]
    sampled_spec = replace(spec, matrix={**spec.matrix, SAMPLE_KEY: list(range(values.shape[0]))},
                           metrics=metrics, ratings=ratings, figures=spec.figures or [])

    nominal_cache: dict[tuple, Any] = {}

    def nominal(cell: dict, path: str) -> float:
        key = tuple(sorted((k, repr(v)) for k, v in cell.items()))
        if key not in nominal_cache:
            nominal_cache[key] = study.case_with(cell)
        return float(get_path(nominal_cache[key], path))

    def resolve(case_spec: dict, point: dict, case_id: str):
        cell = dict(point)
        row = int(cell.pop(SAMPLE_KEY))
        sampled = {}
        for j, name in enumerate(names):
            v = float(values[row, j])
            sampled[name] = v * nominal(cell, name) if cfg.parameters[name].relative else v
        try:
            return study.case_with({**cell, **sampled}, name=case_id)
        except InputError as exc:
            hit = next((p for p in names if exc.field and paths_overlap(exc.field, p)), None)
            if hit is None:
                raise
            raise InputError(f"the sampled value {sampled[hit]:g} is outside the field's valid range "
                             f"({exc.problem}); narrow or truncate the distribution", exc.file,
                             f"sample.parameters.{hit}") from None

    prepared = prepare(sampled_spec, resolve, context_from_case, runner)
    mtypes = {c.manoeuvre_type for c in prepared.cases}
    plan = SamplePlan(cfg, names, values, cell_keys, headline=None, zip=[list(z) for z in spec.zip], file=file)
    plan.robustness = _robustness(cfg, prepared, plan, file)
    if plan.robustness:
        plan.headline = plan.robustness[0]["metric"]
    elif cfg.go:
        plan.headline = parse_criterion(cfg.go[0])[0]
    elif len(mtypes) == 1:
        plan.headline = HEADLINE_METRIC.get(next(iter(mtypes)))
    plan.figures = _figures(cfg, plan, file)
    return SampledStudy(prepared, plan)


def prepare_file(path: str | Path, runner: Runner = DEFAULT_RUNNER,
                 output_format: Optional[str] = None,
                 max_cases: int = MAX_CASES) -> tuple[PreparedStudy, Optional[SamplePlan]]:
    """A study file prepared for running: sampled when it has a ``sample`` block.

    Returns the prepared study and its sample plan (None for a study without ``sample``).
    """
    study = load_study_or_case(path, max_cases)
    if study.sample is None:
        return prepare_study(study, runner, output_format, max_cases=max_cases), None
    s = prepare_sampled(study, runner, output_format)
    return s.study, s.plan


def samples_table(prepared: PreparedStudy, plan: SamplePlan) -> pd.DataFrame:
    """One row per sampled case: id, matrix values, design row, applied parameter values
    (field units) and the vehicle's weight ``weight_N`` [N]."""
    rows = []
    for c in prepared.cases:
        row: dict[str, Any] = {"case_id": c.case_id}
        row.update({k: c.varied.get(k) for k in plan.cell_keys})
        row[SAMPLE_KEY] = int(c.varied[SAMPLE_KEY])
        for name in plan.names:
            row[name] = float(get_path(c.resolved, name))
        mass = c.context.mass_kg
        row["weight_N"] = float("nan") if mass is None else float(mass) * GRAVITY
        rows.append(row)
    return pd.DataFrame(rows)


def write_plan(prepared: PreparedStudy, plan: SamplePlan, out: str | Path) -> None:
    """Store ``sample.resolved.yaml`` and ``samples.csv`` in the run directory, and remove the
    evaluation tables of an earlier run (so that an interrupted run leaves none that look
    complete)."""
    root = Path(out)
    root.mkdir(parents=True, exist_ok=True)
    for name in TABLES:
        if (root / name).exists():
            (root / name).unlink()
    write_text(root / PLAN_FILE, yaml.safe_dump(plan.document(), sort_keys=False, allow_unicode=True))
    write_table(samples_table(prepared, plan), root / SAMPLES_FILE)
