"""Names of the evaluation criteria, their groups, defaults per manoeuvre, and evaluation.

A study's ``metrics`` list may name groups (``traction``), single metrics
(``max_drawbar_pull_N``, ``time_to_50kmh_s``) or ``default`` (the groups for the case's
manoeuvre).  Every metric name ends with its unit (``_N``, ``_s``, ``_kmh``, ``_deg_per_g``)
or is dimensionless (efficiencies, slips).
"""

from __future__ import annotations

import re
import warnings
from dataclasses import dataclass, replace
from typing import Callable, Iterable

import numpy as np
import pandas as pd

from awdcli.metrics import acceleration, devices, gradeability, handling, traction
from awdcli.metrics.context import MetricContext
from awdcli.metrics.series import MissingChannel


@dataclass(frozen=True)
class MetricGroup:
    """A function computing several metrics from one time history."""

    name: str
    func: Callable[[pd.DataFrame, MetricContext], dict]
    patterns: tuple[str, ...]
    description: str

    def provides(self, metric: str) -> bool:
        return any(re.fullmatch(p, metric) for p in self.patterns)


_NUM = r"\d+(?:\.\d+)?"

GROUPS: dict[str, MetricGroup] = {
    g.name: g
    for g in (
        MetricGroup(
            "traction", traction.traction_metrics,
            (r"max_drawbar_pull_N", r"slip_at_max_drawbar_pull", r"slip_(front|rear)_at_max_drawbar_pull",
             r"speed_at_max_drawbar_pull_kmh", r"max_drawbar_power_W",
             r"max_net_tractive_force_(front|rear|FL|FR|RL|RR)_N", r"slip_(FL|FR|RL|RR)_at_max_net_tractive_force"),
            "drawbar pull (eq. 6.28), slip at its maximum, drawbar power, axle and wheel forces",
        ),
        MetricGroup(
            "efficiency", traction.efficiency_metrics,
            (r"max_tractive_efficiency", r"transmission_efficiency", r"slip_efficiency",
             r"motion_efficiency", r"drawbar_pull_at_max_tractive_efficiency_N"),
            "tractive efficiency and its factors (eq. 6.29-6.32)",
        ),
        MetricGroup(
            "gradeability", gradeability.gradeability_metrics,
            (r"max_grade_pct", r"limit_grade_pct", r"limit_slip_(front|rear)", r"limit_throttle"),
            "steepest grade climbed at a crawl, and the axle slips and throttle on the first grade not climbed",
        ),
        MetricGroup(
            "acceleration", acceleration.acceleration_metrics,
            (rf"time_to_{_NUM}kmh_s", rf"distance_to_{_NUM}kmh_m", r"max_speed_kmh",
             r"max_acceleration_mps2", r"max_speed_gear\d_kmh", r"max_acceleration_gear\d_mps2"),
            "time and distance to speeds, maximum speed and acceleration (per gear)",
        ),
        MetricGroup(
            "handling", handling.ramp_steer_metrics,
            (r"understeer_gradient_deg_per_g", r"max_lateral_acceleration_mps2"),
            "understeer gradient against the neutral steer line, maximum lateral acceleration",
        ),
        MetricGroup(
            "steady_state", handling.steady_state_metrics,
            (rf"yaw_rate_gain(_{_NUM}kmh)?_1ps", rf"lateral_acceleration_gain(_{_NUM}kmh)?_mps2_per_deg"),
            "yaw rate and lateral acceleration gains on steady plateaus",
        ),
        MetricGroup(
            "step_steer", handling.step_steer_metrics,
            (r"yaw_rate_(response|rise|settling)_time_s", r"yaw_rate_overshoot_pct",
             r"(peak|steady)_yaw_rate_degps", r"steady_lateral_acceleration_mps2",
             r"peak_lateral_acceleration_mps2"),
            "step-steer transient of yaw rate and lateral acceleration",
        ),
        MetricGroup(
            "lane_change", handling.lane_change_metrics,
            (r"max_lateral_offset_m", r"max_sideslip_deg", r"yaw_rate_lag_s"),
            "lane-change peaks, lateral offset, sideslip, yaw rate lag",
        ),
        MetricGroup(
            "devices", devices.device_metrics,
            (r"max_device_torque_.+_Nm", r"max_device_(core_temp|housing_temp)_.+_C",
             r"max_device_pressure_.+_Pa", r"hump_onset_time_.+_s", r"wind_up_torque_Nm"),
            "device torque, temperatures, pressure, hump onset; driveline wind-up torque",
        ),
    )
}

#: Metric groups computed when a study asks for ``default``, by manoeuvre type.
DEFAULT_GROUPS: dict[str, tuple[str, ...]] = {
    "acceleration": ("acceleration", "devices"),
    "drawbar_pull": ("traction", "efficiency", "devices"),
    "gradeability": ("gradeability", "devices"),
    "ramp_steer": ("handling", "devices"),
    "steady_state": ("steady_state", "devices"),
    "step_steer": ("step_steer", "devices"),
    "lane_change": ("lane_change", "devices"),
    "custom": ("devices",),
}


@dataclass(frozen=True)
class MetricRequest:
    """What to compute for one case: groups (all their metrics) and single metrics."""

    groups: tuple[str, ...]
    singles: tuple[str, ...]

    def needed_groups(self) -> list[str]:
        names = list(self.groups)
        for m in self.singles:
            g = group_of(m)
            if g not in names:
                names.append(g)
        return names


def group_of(metric: str) -> str:
    """The group that computes ``metric``; ValueError if none."""
    for g in GROUPS.values():
        if g.provides(metric):
            return g.name
    raise ValueError(f"unknown metric {metric!r}")


def parse_request(entries: Iterable[str] | None, manoeuvre_type: str) -> MetricRequest:
    """Turn a study's ``metrics`` list into a :class:`MetricRequest`.

    ``None`` or an empty list means ``default``.  Raises ValueError naming an unknown entry.
    """
    groups: list[str] = []
    singles: list[str] = []
    for e in list(entries or ["default"]):
        e = str(e)
        if e == "default":
            for g in DEFAULT_GROUPS.get(manoeuvre_type, ("devices",)):
                if g not in groups:
                    groups.append(g)
        elif e in GROUPS:
            if e not in groups:
                groups.append(e)
        else:
            group_of(e)
            if e not in singles:
                singles.append(e)
    return MetricRequest(tuple(groups), tuple(singles))


def _speeds_from(singles: Iterable[str]) -> list[float]:
    out = []
    for m in singles:
        mt = re.fullmatch(rf"(?:time|distance)_to_({_NUM})kmh_(?:s|m)", m)
        if mt:
            out.append(float(mt.group(1)))
    return out


def compute_metrics(ch: pd.DataFrame, ctx: MetricContext, request: MetricRequest
                    ) -> tuple[dict[str, float], list[str]]:
    """Evaluate ``request`` on the time history ``ch``.

    Returns the metric values (single metrics that could not be computed are NaN) and a list
    of notes naming groups skipped for a missing channel or a degenerate time history.
    """
    extra = [v for v in _speeds_from(request.singles) if v not in ctx.speeds_kmh]
    if extra:
        ctx = replace(ctx, speeds_kmh=tuple(ctx.speeds_kmh) + tuple(extra))
    values: dict[str, float] = {}
    notes: list[str] = []
    for name in request.needed_groups():
        try:
            with warnings.catch_warnings(), np.errstate(all="ignore"):
                # empty or all-NaN stretches give NaN metrics, not warnings
                warnings.simplefilter("ignore", RuntimeWarning)
                warnings.simplefilter("ignore", getattr(np, "exceptions", np).RankWarning)
                res = GROUPS[name].func(ch, ctx)
        except MissingChannel as exc:
            notes.append(f"{name}: {exc}")
            continue
        except (ValueError, IndexError, ZeroDivisionError, FloatingPointError) as exc:
            # a degenerate time history (too short, constant) must not lose the others
            notes.append(f"{name}: not computable: {exc}")
            continue
        if name in request.groups:
            values.update(res)
        else:
            values.update({k: v for k, v in res.items() if k in request.singles})
    for m in request.singles:
        values.setdefault(m, float("nan"))
    return {k: float(v) if v is not None else float("nan") for k, v in values.items()}, notes


def finite_or_nan(value) -> float:
    """``float(value)`` or NaN for anything not a finite number."""
    try:
        v = float(value)
    except (TypeError, ValueError):
        return float("nan")
    return v if np.isfinite(v) else float("nan")
