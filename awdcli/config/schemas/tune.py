"""Tune schema: what may change (variables), what matters (objectives), the limits
(constraints), the search budget and the comparison points (references).

A ``tune:`` block sits in a study file, or in a file of ``kind: tune`` that names its base
study with ``study:``.  The study's cases are evaluated for every trial; a trial sets the
variables on every case of the study (the matrix keeps varying what it varies).

Variables are dotted paths a matrix may vary (``fluids.centre.nominal_viscosity_m2_per_s``,
``layout.centre.split_front_pct``) or case keys (``fluid``: a choice of library files).
"""

from __future__ import annotations

from typing import Any, Literal, Optional, Union

from pydantic import Field, model_validator

from awdcli.config.schemas.base import Finite, Model, PositiveInt, Positive

Scalar = Union[bool, int, float, str]

REDUCTIONS = ("mean", "min", "max", "sum", "weighted_sum", "spread")


class VariableConfig(Model):
    """One tuned quantity: a range (float or integer) or a list of choices."""

    path: str = Field(min_length=1, description="case key or dotted path into the case, as a matrix key")
    name: Optional[str] = Field(None, pattern=r"^[A-Za-z0-9_.-]+$",
                                description="column name in the tables (default: the path)")
    type: Literal["float", "int", "categorical"] = Field(
        "float", description="float or int (with low, high) or categorical (with choices)")
    low: Optional[Finite] = Field(None, description="lower bound, in the unit of the path")
    high: Optional[Finite] = Field(None, description="upper bound, in the unit of the path")
    scale: Literal["linear", "log"] = Field("linear", description="sampling scale of a range")
    step: Optional[Positive] = Field(None, description="grid step of a range (optional)")
    choices: Optional[list[Scalar]] = Field(
        None, description="values of a categorical variable (library names, paths, numbers)")

    @model_validator(mode="before")
    @classmethod
    def _infer_type(cls, data: Any) -> Any:
        if isinstance(data, dict) and "type" not in data and "choices" in data:
            data = {**data, "type": "categorical"}
        return data

    @model_validator(mode="after")
    def _range(self) -> "VariableConfig":
        if self.type == "categorical":
            if not self.choices:
                raise ValueError("choices: a categorical variable needs at least one choice")
            for k in ("low", "high", "step"):
                if getattr(self, k) is not None:
                    raise ValueError(f"{k}: a categorical variable takes choices, not a range")
            if self.scale != "linear":
                raise ValueError("scale: a categorical variable has no scale")
            return self
        if self.choices is not None:
            raise ValueError("choices: only a categorical variable takes choices")
        if self.low is None or self.high is None:
            raise ValueError(f"low, high: a {self.type} variable needs both bounds")
        if not self.low < self.high:
            raise ValueError(f"low, high: bounds the wrong way round (low {self.low:g} >= high {self.high:g})")
        if self.scale == "log" and self.low <= 0:
            raise ValueError(f"low: a log scale needs positive bounds, got {self.low:g}")
        if self.scale == "log" and self.step is not None:
            raise ValueError("step: a log scale takes no step")
        if self.type == "int":
            for k in ("low", "high"):
                v = getattr(self, k)
                if v != int(v):
                    raise ValueError(f"{k}: an int variable needs whole bounds, got {v:g}")
        return self

    @property
    def label(self) -> str:
        """Column name of the variable."""
        return self.name or self.path


class _CaseSelection(Model):
    metric: str = Field(min_length=1, description="metric name (its unit in the name)")
    where: dict[str, Union[Scalar, list[Scalar]]] = Field(
        default_factory=dict,
        description="only the cases whose column (matrix key, soil, layout, manoeuvre, "
        "manoeuvre_type, case_id) has this value (or one of the listed values)")
    weights: Optional[dict[str, Finite]] = Field(
        None, description="weight per case id, for reduce: weighted_sum")


class ObjectiveConfig(_CaseSelection):
    """A metric over the selected cases, reduced to one number, maximised or minimised."""

    name: Optional[str] = Field(None, pattern=r"^[A-Za-z0-9_.-]+$",
                                description="column name (default: <reduce>_<metric>)")
    goal: Literal["maximize", "minimize"]
    reduce: Literal["mean", "min", "max", "sum", "weighted_sum", "spread"] = "mean"

    @model_validator(mode="after")
    def _weights(self) -> "ObjectiveConfig":
        _check_weights(self.reduce, self.weights)
        return self

    @property
    def label(self) -> str:
        return self.name or f"{self.reduce}_{self.metric}"


class ConstraintConfig(_CaseSelection):
    """Bounds on a metric: every selected case (reduce: all) or a reduction of them."""

    name: Optional[str] = Field(None, pattern=r"^[A-Za-z0-9_.-]+$",
                                description="column name (default: <metric>)")
    reduce: Literal["all", "mean", "min", "max", "sum", "weighted_sum", "spread"] = Field(
        "all", description="all: every selected case within the bounds; else the reduced value")
    min: Optional[Finite] = Field(None, description="lower bound, in the metric's unit")
    max: Optional[Finite] = Field(None, description="upper bound, in the metric's unit")

    @model_validator(mode="after")
    def _bounds(self) -> "ConstraintConfig":
        if self.min is None and self.max is None:
            raise ValueError("min, max: a constraint needs at least one bound")
        if self.min is not None and self.max is not None and not self.min < self.max:
            raise ValueError(f"min, max: bounds the wrong way round (min {self.min:g} >= max {self.max:g})")
        _check_weights(self.reduce, self.weights)
        return self

    @property
    def label(self) -> str:
        return self.name or self.metric


def _check_weights(reduce: str, weights: Optional[dict]) -> None:
    if reduce == "weighted_sum" and not weights:
        raise ValueError("weights: reduce weighted_sum needs a weight per case id")
    if reduce != "weighted_sum" and weights is not None:
        raise ValueError("weights: only reduce weighted_sum takes weights")


class BudgetConfig(Model):
    """When the search stops: trials (finished ones count, over every worker), wall time, seed."""

    trials: PositiveInt = Field(20, description="number of finished trials of the study")
    wall_time_s: Optional[Positive] = Field(
        None, description="no new trial starts after this wall time of one tune command [s]")
    seed: int = Field(0, strict=True, description="seed of the sampler")


class SamplerConfig(Model):
    """The Optuna sampler: TPE for one objective, NSGA-II for several (default by count)."""

    type: Optional[Literal["tpe", "nsga2"]] = Field(None, description="default: tpe for one objective, else nsga2")
    startup_trials: Optional[PositiveInt] = Field(
        None, description="random trials before TPE models the results (default: max(5, 2 x variables))")
    population_size: Optional[PositiveInt] = Field(None, description="NSGA-II population (default 10)")


class TuneConfig(Model):
    """The ``tune:`` block."""

    variables: list[VariableConfig] = Field(min_length=1)
    objectives: list[ObjectiveConfig] = Field(min_length=1)
    constraints: list[ConstraintConfig] = Field(default_factory=list)
    budget: BudgetConfig = BudgetConfig()
    sampler: SamplerConfig = SamplerConfig()
    start: list[dict[str, Scalar]] = Field(
        default_factory=list,
        description="points evaluated first (a current design), each {variable name or path: value}; "
        "queued when the search is created")
    references: dict[str, dict[str, Any]] = Field(
        default_factory=dict,
        description="named comparison points: case keys or dotted paths set on the base study "
        "(e.g. A: {fluid: A}); evaluated on the same objectives and marked in the figures")

    @model_validator(mode="after")
    def _names(self) -> "TuneConfig":
        for what, items in (("variables", self.variables), ("objectives", self.objectives),
                            ("constraints", self.constraints)):
            seen: set[str] = set()
            for i, item in enumerate(items):
                if item.label in seen:
                    raise ValueError(f"{what}[{i}]: name {item.label!r} is used twice")
                seen.add(item.label)
        paths = [v.path for v in self.variables]
        for i, p in enumerate(paths):
            if p in paths[:i]:
                raise ValueError(f"variables[{i}].path: {p!r} is tuned twice")
        names = {v.label for v in self.variables} | set(paths)
        for i, point in enumerate(self.start):
            bad = [k for k in point if k not in names]
            if bad:
                raise ValueError(f"start[{i}]: {bad[0]!r} is not a variable")
        return self


class TuneFileConfig(Model):
    """A tune file: a base study and its tune block."""

    kind: Literal["tune"] = "tune"
    name: Optional[str] = Field(None, description="name of the tune (default: the study's name)")
    description: str = ""
    study: str = Field(min_length=1, description="the base study file (path relative to this file)")
    tune: TuneConfig
