"""Sample schema: distributions of case parameters, a sampling design and pass criteria.

A study's ``sample`` block turns every cell of its matrix into ``n`` (or, with the Saltelli
design, ``n * (D + 2)``) cases whose parameters are drawn from distributions.  Each entry of
``parameters`` names a dotted path into the case (``soil.cohesion_N_per_cm2``,
``vehicle.tyre.inflation_pressure_front_bar``) and its distribution.  Numbers are in the unit
the field's name declares, or in ``unit`` when given (converted); with ``relative: true``
they are factors [-] on the case's own value of the field.
"""

from __future__ import annotations

import math
import re
from typing import Annotated, Literal, Optional

import numpy as np
from pydantic import AfterValidator, Field, ValidationInfo, field_validator, model_validator

from awdcli.config.schemas.base import Finite, Model, PositiveInt
from awdcli.config.units import UNITS

DISTRIBUTIONS = ("normal", "lognormal", "uniform", "truncnormal")
DESIGNS = ("lhs", "sobol", "saltelli")

#: Parameters each distribution takes (``unit`` and ``relative`` apply to all).
DIST_FIELDS = {
    "normal": ({"mean", "std"}, set()),
    "lognormal": ({"median"}, {"cv", "sigma_ln"}),
    "uniform": ({"low", "high"}, set()),
    "truncnormal": ({"mean", "std"}, {"low", "high"}),
}

#: A pass criterion: ``metric OP number`` with an optional ``W`` (the vehicle's weight [N]).
CRITERION = re.compile(
    r"^\s*(?P<metric>[A-Za-z_][A-Za-z0-9_]*)\s*(?P<op>>=|<=|>|<)\s*"
    r"(?P<value>[-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?)\s*(?P<scale>W)?\s*$"
)


def _criterion(text: str) -> str:
    if not CRITERION.match(text):
        raise ValueError(f"{text!r} is not 'metric OP number' or 'metric OP number W' (OP one of > >= < <=)")
    return text


class Distribution(Model):
    """One sampled parameter.

    normal: ``mean``, ``std``; lognormal: ``median`` and ``cv`` (coefficient of variation)
    or ``sigma_ln`` (standard deviation of the logarithm); uniform: ``low``, ``high``;
    truncnormal: ``mean``, ``std`` (of the untruncated normal) and ``low`` and/or ``high``.
    """

    dist: Literal["normal", "lognormal", "uniform", "truncnormal"]
    mean: Optional[Finite] = Field(None, description="mean (normal, truncnormal) [field unit or unit]")
    std: Optional[Finite] = Field(None, description="standard deviation (normal, truncnormal) [field unit or unit]")
    median: Optional[Finite] = Field(None, description="median (lognormal) [field unit or unit]")
    cv: Optional[Finite] = Field(None, description="coefficient of variation (lognormal) [-]")
    sigma_ln: Optional[Finite] = Field(None, description="standard deviation of ln(value) (lognormal) [-]")
    low: Optional[Finite] = Field(None, description="lower bound (uniform, truncnormal) [field unit or unit]")
    high: Optional[Finite] = Field(None, description="upper bound (uniform, truncnormal) [field unit or unit]")
    unit: Optional[str] = Field(None, description="unit of the numbers; default the unit in the field's name")
    relative: bool = Field(False, description="numbers are factors [-] on the case's own value of the field")

    @field_validator("std", "median", "cv", "sigma_ln")
    @classmethod
    def _positive(cls, v: Optional[float], info) -> Optional[float]:
        if v is not None and not v > 0:
            what = {"std": "a standard deviation must be", "median": "a lognormal median must be"}
            raise ValueError(f"{what.get(info.field_name, 'must be')} > 0, got {v:g}")
        return v

    @field_validator("unit")
    @classmethod
    def _unit(cls, v: Optional[str]) -> Optional[str]:
        if v is not None and v not in UNITS:
            raise ValueError(f"unknown unit {v!r} (one of {', '.join(UNITS)})")
        return v

    @model_validator(mode="after")
    def _fields(self) -> "Distribution":
        required, optional = DIST_FIELDS[self.dist]
        given = {k for k in ("mean", "std", "median", "cv", "sigma_ln", "low", "high") if getattr(self, k) is not None}
        extra = sorted(given - required - optional)
        if extra:
            raise ValueError(f"{extra[0]!r} is not a parameter of a {self.dist} distribution "
                             f"(it takes {', '.join(sorted(required | optional))})")
        missing = sorted(required - given)
        if missing:
            raise ValueError(f"a {self.dist} distribution needs {' and '.join(missing)}")
        if self.dist == "lognormal" and len(given & {"cv", "sigma_ln"}) != 1:
            raise ValueError("a lognormal distribution needs one of cv or sigma_ln")
        if self.dist == "truncnormal" and not given & {"low", "high"}:
            raise ValueError("a truncnormal distribution needs low and/or high")
        if self.low is not None and self.high is not None and not self.high > self.low:
            raise ValueError(f"high ({self.high:g}) must be > low ({self.low:g})")
        if self.relative and self.unit is not None:
            raise ValueError("a relative distribution is a factor [-]; leave out unit")
        return self

    @property
    def log_sigma(self) -> float:
        """Standard deviation of ln(value) of a lognormal [-]."""
        if self.sigma_ln is not None:
            return float(self.sigma_ln)
        return math.sqrt(math.log1p(float(self.cv) ** 2))


class Correlation(Model):
    """Rank (Gaussian copula) correlation of two sampled parameters."""

    between: list[str] = Field(min_length=2, max_length=2, description="two parameter paths")
    rho: Finite = Field(description="correlation coefficient of the normal scores [-], -1 < rho < 1")

    @field_validator("rho")
    @classmethod
    def _rho(cls, v: float) -> float:
        if not -1.0 < v < 1.0:
            raise ValueError(f"must be between -1 and 1 (exclusive), got {v:g}")
        return v


class Robustness(Model):
    """Probability that a case beats the reference case of its group on a metric."""

    metric: str
    reference: dict[str, str] = Field(description="matrix values selecting the reference, e.g. {layout: O-L-O}")
    better: Literal["higher", "lower"] = Field("higher", description="which direction of the metric is better")


SampleFigureType = Literal["uncertainty_bars", "rating_bars", "go_probability", "sobol", "tornado", "mobility_map"]


class SampleFigure(Model):
    """A chart of the sampled results (one panel per matrix cell where it applies)."""

    type: SampleFigureType
    metric: Optional[str] = Field(None, description="metric shown (uncertainty_bars, sobol, tornado, mobility_map)")
    x: Optional[str] = Field(None, description="mobility map: sampled parameter on the x axis")
    y: Optional[str] = Field(None, description="mobility map: sampled parameter on the y axis")
    z: Optional[str] = Field(None, description="mobility map: a metric, or 'go' for the probability of go")
    name: Optional[str] = Field(None, pattern=r"^[A-Za-z0-9_.-]+$", description="file name stem in figures/")


class SampleConfig(Model):
    """Sampling of case parameters (uncertainty and sensitivity, docs/uncertainty.md)."""

    design: Literal["lhs", "sobol", "saltelli"] = Field(
        "lhs", description="lhs (Latin hypercube), sobol (scrambled Sobol' points) or saltelli (Sobol' indices)")
    n: PositiveInt = Field(description="samples per matrix cell; saltelli: base count N "
                           "(N*(D+2) cases per cell, N*(2D+2) with second_order)")
    seed: int = Field(0, description="seed of the design")
    second_order: bool = Field(False, description="saltelli: also the second-order indices' cases")
    parameters: dict[str, Distribution] = Field(min_length=1, description="dotted case path -> distribution")
    correlation: list[Correlation] = Field(default_factory=list)
    go: list[Annotated[str, AfterValidator(_criterion)]] = Field(default_factory=list, description="pass criteria 'metric OP number [W]', e.g. "
                          "'max_drawbar_pull_N > 0.3 W' (W: the vehicle's weight [N]); go = all pass")
    robustness: list[Robustness] = Field(
        default_factory=list, description="default: the study's ratings, higher is better")
    figures: list[SampleFigure] = Field(default_factory=list, description="default: bars, indices and a mobility map")

    @field_validator("n")
    @classmethod
    def _n(cls, v: int, info: ValidationInfo) -> int:
        design = info.data.get("design")
        if design in ("sobol", "saltelli") and v & (v - 1):
            lo = 1 << (v.bit_length() - 1)
            what = "base count" if design == "saltelli" else "sample count"
            raise ValueError(f"the {design} design needs a power-of-two {what} (e.g. {lo} or {2 * lo}), got {v}")
        return v

    @field_validator("correlation")
    @classmethod
    def _correlation(cls, v: list[Correlation], info: ValidationInfo) -> list[Correlation]:
        params = info.data.get("parameters") or {}
        for i, c in enumerate(v):
            for p in c.between:
                if p not in params:
                    raise ValueError(f"entry {i}: {p!r} is not a sampled parameter")
            if c.between[0] == c.between[1]:
                raise ValueError(f"entry {i}: names the same parameter twice")
        if v:
            if info.data.get("design") == "saltelli":
                raise ValueError("Sobol' indices (design saltelli) need independent parameters")
            c = correlation_matrix(list(params), v)
            if np.linalg.eigvalsh(c).min() <= 1e-12:
                raise ValueError("the correlation matrix is not positive definite")
        return v


def correlation_matrix(names: list[str], entries: list[Correlation]) -> np.ndarray:
    """The correlation matrix of the normal scores of ``names`` (identity plus ``entries``)."""
    c = np.eye(len(names))
    for e in entries:
        i, j = names.index(e.between[0]), names.index(e.between[1])
        c[i, j] = c[j, i] = float(e.rho)
    return c


def parse_criterion(text: str) -> tuple[str, str, float, bool]:
    """``'max_drawbar_pull_N > 0.3 W' -> ('max_drawbar_pull_N', '>', 0.3, True)``."""
    m = CRITERION.match(text)
    if not m:
        raise ValueError(f"{text!r} is not a pass criterion")
    return m["metric"], m["op"], float(m["value"]), m["scale"] == "W"
