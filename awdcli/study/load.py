"""Reading a study file into a prepared study (the bridge to :mod:`awdcli.config`)."""

from __future__ import annotations

from pathlib import Path
from typing import Any, Mapping, Optional, Sequence

from awdcli.config import CaseConfig, StudyConfig, load_study
from awdcli.metrics import MetricContext
from awdcli.errors import InputError
from awdcli.study.matrix import MAX_CASES, MatrixError, check_size
from awdcli.study.runner import DEFAULT_RUNNER, Runner, runner_check
from awdcli.study.spec import PreparedStudy, StudySpec, prepare


def context_from_case(case: CaseConfig) -> MetricContext:
    """The vehicle constants the metrics use, from a resolved case (SI)."""
    v = case.vehicle
    aero = v.aero
    return MetricContext(
        wheelbase_m=float(v.dimensions.wheelbase_m),
        mass_kg=float(v.mass.gross_mass_kg),
        drag_factor_N_per_mps2=0.5 * float(aero.air_density_kg_per_m3) * float(aero.drag_coefficient)
        * float(aero.frontal_area_m2),
        grade_rad=float(case.manoeuvre.road.grade_rad),
    )


def _figure_entry(f: Any) -> dict:
    if isinstance(f, str):
        return {"type": f}
    if hasattr(f, "model_dump"):
        return {k: v for k, v in f.model_dump(mode="json").items() if v is not None}
    return dict(f)


def spec_from_config(study: StudyConfig) -> StudySpec:
    """Plain-data view of a validated study."""
    ratings = None
    if "ratings" in study.model_fields_set:
        ratings = [r.model_dump(mode="json") for r in study.ratings]
    figures = None
    if study.figures:
        figures = [_figure_entry(f) for f in study.figures]
    return StudySpec(
        name=study.name,
        description=study.description,
        base=dict(study.base_raw),
        matrix={k: list(v) for k, v in study.matrix.items()},
        zip=[list(z) for z in study.zip],
        exclude=[dict(e) for e in study.exclude],
        metrics=list(study.metrics),
        ratings=ratings,
        figures=figures,
        output_format=study.output.format,
        figure_format=study.output.figure_format,
        file=None if study.source is None else str(study.source),
        base_dir=None if study.base_dir is None else str(study.base_dir),
    )


def load_study_or_case(path: str | Path, max_cases: int = MAX_CASES) -> StudyConfig:
    """A study file, or a case file run as a study of one case (named after the file).

    A matrix of more than ``max_cases`` combinations is refused before anything is resolved.
    """
    from awdcli.config import study_from_mapping
    from awdcli.config.files import read_mapping

    p = Path(path)
    data = read_mapping(p)
    if data.get("kind") == "case":
        return study_from_mapping({"kind": "study", "name": str(data.get("name") or p.stem),
                                   "base": p.name}, p.parent, p)
    matrix, zips = data.get("matrix"), data.get("zip")
    if isinstance(matrix, dict):
        try:
            check_size(matrix, zips if isinstance(zips, list) else (), max_cases)
        except MatrixError as exc:
            raise InputError(exc.problem, p, exc.field) from None
    return load_study(p)


def prepare_study_file(path: str | Path, runner: Runner = DEFAULT_RUNNER,
                       output_format: Optional[str] = None, max_cases: int = MAX_CASES) -> PreparedStudy:
    """Load, validate and prepare every case of a study file (or of a single case file).

    Every check that can be made without simulating is made here, for ``awdcli validate`` and
    ``awdcli run`` alike: the study's own (matrix, exclusions, metrics, ratings, figures), every
    case's configuration and the runner's pre-check of each case (the default simulator plans
    the manoeuvre and builds the physical parameters).

    Raises
    ------
    awdcli.errors.InputError
        For any bad input, naming the file and the field (and the case).
    """
    return prepare_study(load_study_or_case(path, max_cases), runner=runner, output_format=output_format,
                         max_cases=max_cases)


def prepare_study(study: StudyConfig, runner: Runner = DEFAULT_RUNNER, output_format: Optional[str] = None,
                  values: Optional[Mapping[str, Any]] = None, metrics: Sequence[str] = (),
                  max_cases: int = MAX_CASES) -> PreparedStudy:
    """Prepare every case of a loaded study, with ``values`` set on every case (a ``sample``
    block is :mod:`awdcli.sample`'s to expand).

    ``values`` maps case keys or dotted paths (as matrix keys) to values that hold for the
    whole study (a tuning trial, a sample); the matrix then varies what it varies on top.
    ``metrics`` are computed for every case besides the study's own.

    Raises
    ------
    awdcli.errors.InputError
        For any bad input, naming the file and the field (and the case).
    """
    from dataclasses import replace

    from awdcli.study.matrix import CasePoint, apply_point

    spec = spec_from_config(study)
    fixed = dict(values or {})
    if output_format:
        spec = replace(spec, output_format=output_format)
    if fixed:
        spec = replace(spec, base=apply_point(spec.base, CasePoint(tuple(fixed.items())), spec.case_fields))
    if metrics:
        own = list(spec.metrics) or ["default"]
        spec = replace(spec, metrics=own + [m for m in metrics if m not in own])

    def resolve(case_spec: dict, point: dict, case_id: str) -> CaseConfig:
        return study.case_with({**fixed, **point}, name=case_id)

    return prepare(spec, resolve, context_from_case, runner, max_cases=max_cases,
                   check=runner_check(runner))
