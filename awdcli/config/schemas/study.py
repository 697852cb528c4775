"""Study schema: a base case and a matrix of variations.

Matrix keys are case keys (``vehicle``, ``soil``, ``layout``, ``fluid``, ``device``,
``manoeuvre``, ``solver``) or dotted paths into the resolved case
(``vehicle.tyre.inflation_pressure_front_bar``, ``manoeuvre.speed_kmh``). Values are lists.
Keys combine as a full product, except keys named together in one ``zip`` group, which vary
together (lists of equal length). ``exclude`` lists partial assignments; a case matching all
the keys of one entry is dropped.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any, Literal, Optional, Union

from pydantic import Field, PrivateAttr, StrictStr, model_validator

from awdcli.config.schemas.base import Model
from awdcli.config.schemas.case import CaseConfig
from awdcli.config.schemas.sample import SampleConfig
from awdcli.config.schemas.tune import TuneConfig


class RatingConfig(Model):
    """Rate a metric as a percentage of a reference case within each group."""

    metric: str
    reference: Union[StrictStr, dict[str, Any]] = Field(
        description="reference case: a case id or a partial assignment {column: value} (a text or number)")
    group_by: list[str] = Field(default_factory=list, description="matrix keys defining the groups")

    @model_validator(mode="after")
    def _reference_values(self) -> "RatingConfig":
        if isinstance(self.reference, dict):
            for column, value in self.reference.items():
                if not isinstance(value, (str, int, float)):
                    raise ValueError(f"reference.{column}: must be one value (a text or a number) "
                                     f"of the column, not a {type(value).__name__}")
        return self


#: Chart types a study can ask for (rendered by :mod:`awdcli.study.figures`).
FIGURE_TYPES = ("ratings", "drawbar_pull_slip", "tractive_efficiency", "force_slip",
                "handling_diagram", "steady_state_gains", "time_history")

FigureType = Literal["ratings", "drawbar_pull_slip", "tractive_efficiency", "force_slip",
                     "handling_diagram", "steady_state_gains", "time_history"]


class FigureConfig(Model):
    """One chart type of a study, with the groups it splits into and (time histories) channels."""

    type: FigureType
    group_by: Optional[list[str]] = Field(
        None, description="matrix keys: one chart per group of their values; default every varied key but the last")
    channels: list[str] = Field(default_factory=list, description="channels of a time_history chart")
    name: Optional[str] = Field(
        None, pattern=r"^[A-Za-z0-9_.-]+$",
        description="file name stem of the chart in figures/ (default: its type; a later chart "
        "of the same type without a name gets '_N', N its position in the list)")


class OutputConfig(Model):
    """Format of the time-series tables and of the figures."""

    format: Literal["parquet", "csv"] = "parquet"
    figure_format: Literal["png", "svg", "pdf"] = Field(
        "png", description="file type of the figures: png (200 dpi), or svg / pdf (vector, for reports)")


def _canonical(value: Any) -> str:
    import json

    return json.dumps(value, sort_keys=True, default=str)


def _check_exclude_value(value: Any, values: list[Any], where: str) -> None:
    """An exclusion names values of its matrix key: one of them, or a list of them."""
    members = value if isinstance(value, list) else [value]
    if not members:
        raise ValueError(f"{where}: an empty list excludes nothing")
    known = {_canonical(v) for v in values}
    for m in members:
        if isinstance(m, list):
            raise ValueError(f"{where}: must be a matrix value or a list of matrix values, "
                             "not a nested list")
        if _canonical(m) not in known:
            shown = repr(m) if isinstance(m, (str, int, float, bool)) else type(m).__name__
            raise ValueError(f"{where}: {shown[:60]} is not one of the values of matrix.{where.split('.', 1)[1]}")


class StudyConfig(Model):
    """A study."""

    kind: Literal["study"] = "study"
    name: str
    description: str = ""
    base: CaseConfig
    matrix: dict[str, list[Any]] = Field(default_factory=dict)
    zip: list[list[str]] = Field(default_factory=list, description="groups of matrix keys varied together")
    exclude: list[dict[str, Any]] = Field(default_factory=list)
    metrics: list[str] = Field(default_factory=list, description="metric names; empty: the manoeuvre's defaults")
    ratings: list[RatingConfig] = Field(default_factory=list)
    figures: list[Union[FigureType, FigureConfig]] = Field(
        default_factory=list, description="chart types or {type, group_by, channels}; empty: the manoeuvre's defaults")
    output: OutputConfig = OutputConfig()
    sample: Optional[SampleConfig] = Field(
        None, description="sampled parameters: every matrix cell becomes a sample of cases (docs/uncertainty.md)")
    tune: Optional[TuneConfig] = Field(None, description="optimisation of the study (awdcli tune); ignored by awdcli run")

    _base_raw: dict = PrivateAttr(default_factory=dict)
    _base_dir: Optional[Path] = PrivateAttr(default=None)
    _source: Optional[Path] = PrivateAttr(default=None)

    @model_validator(mode="after")
    def _matrix(self) -> "StudyConfig":
        for key, values in self.matrix.items():
            if not values:
                raise ValueError(f"matrix.{key}: needs at least one value")
        seen: set[str] = set()
        for group in self.zip:
            if len(group) < 2:
                raise ValueError("zip: each group names at least two matrix keys")
            lengths = set()
            for key in group:
                if key not in self.matrix:
                    raise ValueError(f"zip: {key!r} is not a matrix key")
                if key in seen:
                    raise ValueError(f"zip: {key!r} is in more than one group")
                seen.add(key)
                lengths.add(len(self.matrix[key]))
            if len(lengths) > 1:
                raise ValueError(f"zip: keys {group} have lists of different lengths")
        for i, entry in enumerate(self.exclude):
            for key, value in entry.items():
                if key not in self.matrix:
                    raise ValueError(f"exclude[{i}]: {key!r} is not a matrix key")
                _check_exclude_value(value, self.matrix[key], f"exclude[{i}].{key}")
        return self

    @property
    def base_raw(self) -> dict:
        """The base case as written (references unresolved), for building variations."""
        return self._base_raw

    @property
    def base_dir(self) -> Optional[Path]:
        """Folder relative paths of the base case resolve against."""
        return self._base_dir

    @property
    def source(self) -> Optional[Path]:
        """The study file."""
        return self._source

    def case_with(self, values: dict[str, Any], name: Optional[str] = None) -> CaseConfig:
        """Build the base case with ``values`` (matrix key -> value) applied.

        Raises
        ------
        awdcli.errors.InputError
            When the varied case is invalid.
        """
        from awdcli.config.loader import build_case

        return build_case(self._base_raw, self._base_dir, values=values, name=name, file=self._source)
