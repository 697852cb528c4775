"""Reading a study file into a prepared study (the bridge to :mod:`awdcli.config`)."""

from __future__ import annotations

from pathlib import Path
from typing import Any, Optional

from awdcli.config import CaseConfig, StudyConfig, load_study
from awdcli.metrics import MetricContext
from awdcli.study.runner import DEFAULT_RUNNER, Runner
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
        file=None if study.source is None else str(study.source),
        base_dir=None if study.base_dir is None else str(study.base_dir),
    )


def load_study_or_case(path: str | Path) -> StudyConfig:
    """A study file, or a case file run as a study of one case (named after the file)."""
    from awdcli.config import study_from_mapping
    from awdcli.config.files import read_mapping

    p = Path(path)
    data = read_mapping(p)
    if data.get("kind") == "case":
        return study_from_mapping({"kind": "study", "name": str(data.get("name") or p.stem),
                                   "base": p.name}, p.parent, p)
    return load_study(p)


def prepare_study_file(path: str | Path, runner: Runner = DEFAULT_RUNNER,
                       output_format: Optional[str] = None) -> PreparedStudy:
    """Load, validate and prepare every case of a study file (or of a single case file).

    Raises
    ------
    awdcli.errors.InputError
        For any bad input, naming the file and the field (and the case).
    """
    study = load_study_or_case(path)
    spec = spec_from_config(study)
    if output_format:
        from dataclasses import replace

        spec = replace(spec, output_format=output_format)

    def resolve(case_spec: dict, values: dict, case_id: str) -> CaseConfig:
        return study.case_with(values, name=case_id)

    return prepare(spec, resolve, context_from_case, runner)
