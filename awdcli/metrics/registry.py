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
class MetricInfo:
    """One metric (or a family of metrics named by a template) as users see it.

    ``name`` is the name as written in a study, with ``{V}`` (a speed in km/h), ``{G}`` (a
    gear), ``{pos}`` (a device position: ``centre``, ``front``, ``rear``), ``{axle}``,
    ``{wheel}``, ``{x}`` (a drawbar pull in kN), ``{kind}`` (an efficiency: transmission,
    slip, motion, tractive), ``{bound}`` (min, max) or ``{cause}`` (a cause of sliding) where
    the family varies; ``pattern`` the regular expression of every name it
    stands for; ``unit`` its unit (``-`` when dimensionless), which the name's suffix states.
    """

    name: str
    pattern: str
    unit: str
    description: str


@dataclass(frozen=True)
class MetricGroup:
    """A function computing several metrics from one time history."""

    name: str
    func: Callable[[pd.DataFrame, MetricContext], dict]
    metrics: tuple[MetricInfo, ...]
    description: str

    @property
    def patterns(self) -> tuple[str, ...]:
        return tuple(m.pattern for m in self.metrics)

    def provides(self, metric: str) -> bool:
        return any(re.fullmatch(p, metric) for p in self.patterns)


_NUM = r"\d+(?:\.\d+)?"
_WHEEL = r"(FL|FR|RL|RR)"
_POS = r".+"


def _m(name: str, pattern: str, unit: str, description: str) -> MetricInfo:
    return MetricInfo(name, pattern, unit, description)


_TRACTION = (
    _m("max_drawbar_pull_N", r"max_drawbar_pull_N", "N",
       "largest drawbar pull (towing force the vehicle sustains, eq. 6.28) over the quasi-steady "
       "samples (|m a_x| below 2 % of the pull for 1 s), curve smoothed"),
    _m("slip_at_max_drawbar_pull", r"slip_at_max_drawbar_pull", "-",
       "vehicle slip (power-weighted wheel slip) at the largest drawbar pull"),
    _m("slip_{axle}_at_max_drawbar_pull", r"slip_(front|rear)_at_max_drawbar_pull", "-",
       "slip of the front or rear axle at the largest drawbar pull"),
    _m("speed_at_max_drawbar_pull_kmh", r"speed_at_max_drawbar_pull_kmh", "km/h",
       "vehicle speed at the largest drawbar pull"),
    _m("inertia_ratio_at_max_drawbar_pull", r"inertia_ratio_at_max_drawbar_pull", "-",
       "|m a_x| over the drawbar pull at its reported maximum (quasi-steady: below 0.02)"),
    _m("peak_towing_force_N", r"peak_towing_force_N", "N",
       "largest towing force of the load, quasi-steady or not"),
    _m("max_drawbar_power_W", r"max_drawbar_power_W", "W", "largest drawbar power (drawbar pull times speed)"),
    _m("max_net_tractive_force_{axle}_N", r"max_net_tractive_force_(front|rear)_N", "N",
       "largest net tractive force of the front or rear axle"),
    _m("max_net_tractive_force_{wheel}_N", rf"max_net_tractive_force_{_WHEEL}_N", "N",
       "largest net tractive force of one wheel (FL, FR, RL, RR)"),
    _m("slip_{wheel}_at_max_net_tractive_force", rf"slip_{_WHEEL}_at_max_net_tractive_force", "-",
       "slip of one wheel at its largest net tractive force"),
)
_EFFICIENCY = (
    _m("max_tractive_efficiency", r"max_tractive_efficiency", "-",
       "largest tractive efficiency: drawbar power over engine power to the driveline (eq. 6.29)"),
    _m("transmission_efficiency", r"transmission_efficiency", "-",
       "transmission efficiency at the largest tractive efficiency (eq. 6.30)"),
    _m("slip_efficiency", r"slip_efficiency", "-", "slip efficiency at the largest tractive efficiency (eq. 6.31)"),
    _m("motion_efficiency", r"motion_efficiency", "-",
       "motion efficiency at the largest tractive efficiency (eq. 6.32)"),
    _m("drawbar_pull_at_max_tractive_efficiency_N", r"drawbar_pull_at_max_tractive_efficiency_N", "N",
       "drawbar pull at the largest tractive efficiency"),
    _m("{kind}_efficiency_at_{x}kN", rf"(transmission|slip|motion|tractive)_efficiency_at_{_NUM}kN", "-",
       "transmission, slip, motion or tractive efficiency at a drawbar pull of x kN (2, 4, 6, 8 and any x named)"),
)
_GRADEABILITY = (
    _m("max_grade_pct", r"max_grade_pct", "%", "steepest grade climbed at the crawl speed (gradeability test)"),
    _m("limit_grade_pct", r"limit_grade_pct", "%", "first grade not climbed (empty if every grade was climbed)"),
    _m("limit_slip_{axle}", r"limit_slip_(front|rear)", "-",
       "slip of the front or rear axle on the first grade not climbed (which axle limits)"),
    _m("limit_throttle", r"limit_throttle", "-",
       "throttle on the first grade not climbed (near 1: the engine limits)"),
)
_ACCELERATION = (
    _m("time_to_{V}kmh_s", rf"time_to_{_NUM}kmh_s", "s",
       "time from the start until the speed first reaches V km/h (20, 40, 50, 60 and any V named)"),
    _m("distance_to_{V}kmh_m", rf"distance_to_{_NUM}kmh_m", "m", "distance travelled until the speed reaches V km/h"),
    _m("max_speed_kmh", r"max_speed_kmh", "km/h", "highest speed reached"),
    _m("max_acceleration_mps2", r"max_acceleration_mps2", "m/s^2", "largest longitudinal acceleration, smoothed"),
    _m("max_speed_gear{G}_kmh", r"max_speed_gear\d_kmh", "km/h", "highest speed while gear G is engaged"),
    _m("max_acceleration_gear{G}_mps2", r"max_acceleration_gear\d_mps2", "m/s^2",
       "largest longitudinal acceleration while gear G is engaged"),
)
_HANDLING = (
    _m("understeer_gradient_deg_per_g", r"understeer_gradient_deg_per_g", "deg/g",
       "slope of steer angle minus neutral steer angle against lateral acceleration over g, "
       "quasi-steady samples over 0.5-3 m/s^2 (positive: understeer)"),
    _m("understeer_fit_{bound}_lateral_acc_mps2", r"understeer_fit_(min|max)_lateral_acc_mps2", "m/s^2",
       "lowest and highest lateral acceleration of the samples the understeer gradient was fitted over"),
    _m("max_steady_lateral_acc_mps2", r"max_steady_lateral_acc_mps2", "m/s^2",
       "largest lateral acceleration of a quasi-steady sample (the quasi-steady lateral limit)"),
    _m("sliding_onset_lateral_acc_mps2", r"sliding_onset_lateral_acc_mps2", "m/s^2",
       "lateral acceleration at the onset of sliding (speed loss or slip-angle limit, the earlier)"),
    _m("{cause}_lateral_acc_mps2", r"(speed_loss|slip_angle_limit)_lateral_acc_mps2", "m/s^2",
       "lateral acceleration at which each cause of sliding first occurs"),
    _m("max_lateral_acceleration_mps2", r"max_lateral_acceleration_mps2", "m/s^2",
       "largest lateral acceleration up to the handling limit"),
)
_STEADY = (
    _m("yaw_rate_gain_{V}kmh_1ps", rf"yaw_rate_gain_{_NUM}kmh_1ps", "1/s",
       "yaw rate over road-wheel steer angle on the V km/h plateau"),
    _m("yaw_rate_gain_1ps", r"yaw_rate_gain_1ps", "1/s",
       "yaw rate over road-wheel steer angle (steady state: last plateau; step steer: settled value)"),
    _m("lateral_acceleration_gain_{V}kmh_mps2_per_deg", rf"lateral_acceleration_gain_{_NUM}kmh_mps2_per_deg",
       "m/s^2/deg", "lateral acceleration over road-wheel steer angle on the V km/h plateau"),
    _m("lateral_acceleration_gain_mps2_per_deg", r"lateral_acceleration_gain_mps2_per_deg", "m/s^2/deg",
       "lateral acceleration over road-wheel steer angle (steady state: last plateau; step steer: settled)"),
)
_STEP = (
    _m("yaw_rate_response_time_s", r"yaw_rate_response_time_s", "s",
       "time from 50 % of the steer input to 90 % of the steady yaw rate"),
    _m("yaw_rate_rise_time_s", r"yaw_rate_rise_time_s", "s", "yaw rate rise time from 10 % to 90 % of its steady value"),
    _m("yaw_rate_settling_time_s", r"yaw_rate_settling_time_s", "s",
       "time from 50 % of the steer input until the yaw rate stays within 5 % of its steady value"),
    _m("yaw_rate_overshoot_pct", r"yaw_rate_overshoot_pct", "%", "yaw rate peak above its steady value"),
    _m("peak_yaw_rate_degps", r"peak_yaw_rate_degps", "deg/s", "largest yaw rate (magnitude)"),
    _m("steady_yaw_rate_degps", r"steady_yaw_rate_degps", "deg/s", "settled yaw rate after the steer step"),
    _m("steady_lateral_acceleration_mps2", r"steady_lateral_acceleration_mps2", "m/s^2",
       "settled lateral acceleration after the steer step"),
    _m("peak_lateral_acceleration_mps2", r"peak_lateral_acceleration_mps2", "m/s^2",
       "largest lateral acceleration (magnitude)"),
    *(m for m in _STEADY if "{V}" not in m.name),
)
_LANE = (
    _m("peak_yaw_rate_degps", r"peak_yaw_rate_degps", "deg/s", "largest yaw rate (magnitude)"),
    _m("peak_lateral_acceleration_mps2", r"peak_lateral_acceleration_mps2", "m/s^2",
       "largest lateral acceleration (magnitude)"),
    _m("max_lateral_offset_m", r"max_lateral_offset_m", "m", "largest lateral displacement from the start line"),
    _m("max_sideslip_deg", r"max_sideslip_deg", "deg", "largest body sideslip angle (magnitude)"),
    _m("yaw_rate_lag_s", r"yaw_rate_lag_s", "s", "lag of the yaw rate behind the steer input"),
)
_DEVICES = (
    _m("max_device_torque_{pos}_Nm", rf"max_device_torque_{_POS}_Nm", "N m",
       "largest torque (magnitude) of the visco unit at position pos (centre, front, rear)"),
    _m("max_device_core_temp_{pos}_C", rf"max_device_core_temp_{_POS}_C", "°C",
       "highest fluid core temperature of the visco unit at pos"),
    _m("max_device_housing_temp_{pos}_C", rf"max_device_housing_temp_{_POS}_C", "°C",
       "highest housing temperature of the visco unit at pos"),
    _m("max_device_pressure_{pos}_Pa", rf"max_device_pressure_{_POS}_Pa", "Pa",
       "highest absolute bulk pressure in the visco unit at pos"),
    _m("edge_contact_time_{pos}_s", rf"edge_contact_time_{_POS}_s", "s",
       "first time the inner plates of the visco unit at pos touch the outer plates (Coulomb torque; empty if never)"),
    _m("hump_onset_time_{pos}_s", rf"hump_onset_time_{_POS}_s", "s",
       "first time the visco unit at pos is in contact with its voids filled by the fluid's expansion: "
       "the sudden torque rise (empty if it never humps)"),
    _m("wind_up_torque_Nm", r"wind_up_torque_Nm", "N m",
       "largest torque circulating between the propeller shafts: min(|T_front|, |T_rear|) when their signs differ"),
    _m("bias_torque_Nm", r"bias_torque_Nm", "N m",
       "largest-magnitude bias torque (T_rear - T_front) / 2 of the propeller shafts, with its sign"),
    _m("max_circulating_power_W", r"max_circulating_power_W", "W",
       "largest power flowing back through one axle: min(|P_front|, |P_rear|) when their signs differ"),
    _m("torque_reversal_steer_deg", r"torque_reversal_steer_deg", "deg",
       "mean road-wheel steer angle at which a propeller-shaft torque first reverses in a turn"),
)

GROUPS: dict[str, MetricGroup] = {
    g.name: g
    for g in (
        MetricGroup("traction", traction.traction_metrics, _TRACTION,
                    "quasi-steady drawbar pull (eq. 6.28), slip at its maximum, drawbar power, axle and wheel forces"),
        MetricGroup("efficiency", traction.efficiency_metrics, _EFFICIENCY,
                    "tractive efficiency and its factors (eq. 6.29-6.32) at its maximum and at pull levels"),
        MetricGroup("gradeability", gradeability.gradeability_metrics, _GRADEABILITY,
                    "steepest grade climbed at a crawl, and the axle slips and throttle on the first grade not climbed"),
        MetricGroup("acceleration", acceleration.acceleration_metrics, _ACCELERATION,
                    "time and distance to speeds, maximum speed and acceleration (per gear)"),
        MetricGroup("handling", handling.ramp_steer_metrics, _HANDLING,
                    "quasi-steady understeer gradient and lateral limit, onset of sliding and its cause, maximum lateral acceleration"),
        MetricGroup("steady_state", handling.steady_state_metrics, _STEADY,
                    "yaw rate and lateral acceleration gains on steady plateaus"),
        MetricGroup("step_steer", handling.step_steer_metrics, _STEP,
                    "step-steer transient of yaw rate and lateral acceleration"),
        MetricGroup("lane_change", handling.lane_change_metrics, _LANE,
                    "lane-change peaks, lateral offset, sideslip, yaw rate lag"),
        MetricGroup("devices", devices.device_metrics, _DEVICES,
                    "device torque, temperatures, pressure, hump onset; bias torque, circulating power, wind-up"),
    )
}

#: Unit of a metric from its name's suffix (longest suffixes first); no suffix: dimensionless.
UNIT_SUFFIXES: tuple[tuple[str, str], ...] = (
    ("_deg_per_g", "deg/g"), ("_mps2_per_deg", "m/s^2/deg"), ("_1ps", "1/s"), ("_degps", "deg/s"),
    ("_radps", "rad/s"), ("_mps2", "m/s^2"), ("_mps", "m/s"), ("_kmh", "km/h"), ("_rpm", "rpm"),
    ("_Nm", "N m"), ("_N", "N"), ("_W", "W"), ("_Pa", "Pa"), ("_C", "°C"), ("_deg", "deg"),
    ("_rad", "rad"), ("_pct", "%"), ("_m", "m"), ("_s", "s"),
)


def unit_of(name: str) -> str:
    """The unit a metric name states by its suffix (``'-'`` for none)."""
    for suffix, unit in UNIT_SUFFIXES:
        if name.endswith(suffix):
            return unit
    return "-"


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
    """What to compute for one case: groups (all their metrics) and single metrics.

    A single metric that several groups compute (``peak_lateral_acceleration_mps2`` of a step
    steer and of a lane change) comes from a requested group that computes it, else from the
    manoeuvre's default group that does, else from the first group that does.
    """

    groups: tuple[str, ...]
    singles: tuple[str, ...]
    manoeuvre_type: str = ""

    def group_for(self, metric: str) -> str:
        """The group that computes the single ``metric`` for this request."""
        for g in (*self.groups, *DEFAULT_GROUPS.get(self.manoeuvre_type, ())):
            if GROUPS[g].provides(metric):
                return g
        return group_of(metric)

    def needed_groups(self) -> list[str]:
        names = list(self.groups)
        for m in self.singles:
            g = self.group_for(m)
            if g not in names:
                names.append(g)
        return names


def catalogue() -> list[dict]:
    """Every metric a study may request or rate, in group order: ``name``, ``unit``,
    ``description``, ``groups`` that compute it and ``manoeuvres`` whose default metrics
    include it (``awdcli list metrics``)."""
    out: dict[str, dict] = {}
    for g in GROUPS.values():
        users = [m for m, groups in DEFAULT_GROUPS.items() if g.name in groups]
        for info in g.metrics:
            entry = out.setdefault(info.name, {"name": info.name, "unit": info.unit,
                                               "description": info.description, "groups": [],
                                               "manoeuvres": []})
            entry["groups"].append(g.name)
            entry["manoeuvres"] += [m for m in users if m not in entry["manoeuvres"]]
    return list(out.values())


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
    return MetricRequest(tuple(groups), tuple(singles), str(manoeuvre_type))


def _speeds_from(singles: Iterable[str]) -> list[float]:
    out = []
    for m in singles:
        mt = re.fullmatch(rf"(?:time|distance)_to_({_NUM})kmh_(?:s|m)", m)
        if mt:
            out.append(float(mt.group(1)))
    return out


def _pull_levels_from(singles: Iterable[str]) -> list[float]:
    out = []
    for m in singles:
        mt = re.fullmatch(rf"(?:transmission|slip|motion|tractive)_efficiency_at_({_NUM})kN", m)
        if mt:
            out.append(1000.0 * float(mt.group(1)))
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
    levels = [v for v in _pull_levels_from(request.singles) if v not in ctx.pull_levels_N]
    if levels:
        ctx = replace(ctx, pull_levels_N=tuple(ctx.pull_levels_N) + tuple(dict.fromkeys(levels)))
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
            values.update({k: v for k, v in res.items() if k in request.singles and request.group_for(k) == name})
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
