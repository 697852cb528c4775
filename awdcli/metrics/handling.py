"""Handling criteria (thesis 4.4.2 and 6.2.2): handling diagram, understeer gradient, gains,
and the transient figures of step steer and lane change.

Conventions: ``steer_deg`` is the mean road-wheel angle [deg], positive to the left (ISO 8855);
lateral acceleration ``ay_mps2`` and yaw rate ``yaw_rate_radps`` follow the same sign, so a
turn in either direction is evaluated on ``sign(steer) * value``.

Neutral steer line (Wong, 2001): at speed ``V`` a vehicle with wheelbase ``L`` that neither
under- nor oversteers needs the Ackermann angle ``delta_0 = L / R = L a_y / V^2`` [rad].
The understeer gradient is ``K = d(delta - delta_0) / d(a_y / g)`` [deg/g]: positive for
understeer (handling curve steeper than the neutral line), negative for oversteer.

Quasi-steady samples (:func:`quasi_steady_handling`).  A handling diagram is a steady-state
figure: a sample belongs to it only while the vehicle is in a quasi-steady turn at the test
speed.  Each criterion is a parameter with its default (applied where the channels exist):

* speed within ``SPEED_TOLERANCE`` (5 %) of the driver's target (``target_speed_kmh``, else
  the speed at the start);
* sideslip rate ``|d beta / dt| < SIDESLIP_RATE_LIMIT_DEGPS`` (5 deg/s), ``beta = atan(v_y / v_x)``;
* lateral acceleration close to the centripetal one of a steady turn,
  ``|a_y - r V| < AY_RV_TOLERANCE |a_y| + AY_RV_FLOOR_MPS2`` (25 % + 0.2 m/s^2);
* every axle's mean slip angle below ``SLIP_ANGLE_LIMIT_DEG`` (10 deg), the one criterion
  that ends the quasi-steady part together with the speed loss.

The sideslip-rate and ``a_y - r V`` tolerances are wide because on soft soil the sideslip
angle of the steady turn itself grows steeply with the lateral acceleration: on clay at
40 km/h ``beta`` is about -1 deg at 0.5 m/s^2 and -4 deg at 1.6 m/s^2, so a ramp steer of
0.5 deg/s that follows the steady curve has ``d beta / dt`` of 1-2.5 deg/s and
``a_y - r V = V d beta / dt`` of 0.2-0.5 m/s^2 (20-30 % of ``a_y``).  A sliding vehicle
departs far more (``a_y - r V`` of 1 m/s^2 and more, sideslip rates of 5-17 deg/s).

The quasi-steady part ends at the first sample where the speed has dropped below the
tolerance band or an axle's slip angle passes the limit: the onset of sliding, reported with
its cause (``speed_loss_lateral_acc_mps2``, ``slip_angle_limit_lateral_acc_mps2``: the
lateral acceleration where each cause first occurs; ``sliding_onset_lateral_acc_mps2`` the
earlier of the two).  Samples after the onset are never quasi-steady.  The understeer
gradient is the least-squares slope over the quasi-steady samples with ``a_y`` in the
declared range ``AY_RANGE_MPS2`` (0.5 to 3 m/s^2); the metric reports the lateral
acceleration span actually fitted.  ``max_steady_lateral_acc_mps2`` is the largest
quasi-steady lateral acceleration.
"""

from __future__ import annotations

import numpy as np
import pandas as pd

from awdcli.metrics.context import MetricContext
from awdcli.metrics.series import col, first_crossing, has, smooth, time

DEG = 180.0 / np.pi

#: Speed tolerance of a quasi-steady sample, fraction of the target speed [-].
SPEED_TOLERANCE = 0.05
#: Largest sideslip rate of a quasi-steady sample [deg/s].
SIDESLIP_RATE_LIMIT_DEGPS = 5.0
#: Relative tolerance [-] and floor [m/s^2] of ``|a_y - r V|`` of a quasi-steady sample.
AY_RV_TOLERANCE = 0.25
AY_RV_FLOOR_MPS2 = 0.2
#: Largest axle slip angle of a quasi-steady sample [deg].
SLIP_ANGLE_LIMIT_DEG = 10.0
#: Declared lateral-acceleration range of the understeer gradient fit [m/s^2].
AY_RANGE_MPS2 = (0.5, 3.0)


def _turn_sign(steer_deg: np.ndarray) -> float:
    s = float(np.sign(np.nansum(steer_deg)))
    return s if s != 0 else 1.0


def neutral_steer_deg(ay_mps2: np.ndarray, speed_mps: np.ndarray, wheelbase_m: float) -> np.ndarray:
    """Neutral-steer (Ackermann) road-wheel angle [deg] for lateral acceleration [m/s^2] at speed [m/s]."""
    with np.errstate(divide="ignore", invalid="ignore"):
        return DEG * wheelbase_m * np.asarray(ay_mps2) / np.asarray(speed_mps) ** 2


def limit_index(ay_mps2: np.ndarray) -> int:
    """Index of the largest (sign-normalised, smoothed) lateral acceleration: the handling limit."""
    a = np.where(np.isfinite(ay_mps2), ay_mps2, -np.inf)
    return int(np.argmax(a)) if len(a) else 0


def _target_speed(ch: pd.DataFrame, speed: np.ndarray) -> np.ndarray:
    n = max(len(speed) // 50, 1)
    start = float(np.median(speed[:n])) if len(speed) else 0.0
    if has(ch, "target_speed_kmh"):
        target = col(ch, "target_speed_kmh") / 3.6
        return np.where(np.isfinite(target) & (target > 0), target, start)
    return np.full_like(speed, start)


def _first(mask: np.ndarray) -> int | None:
    idx = np.flatnonzero(mask)
    return int(idx[0]) if idx.size else None


def sliding_onset(ch: pd.DataFrame, ctx: MetricContext, speed_tolerance: float = SPEED_TOLERANCE,
                  slip_angle_limit_deg: float = SLIP_ANGLE_LIMIT_DEG) -> dict[str, int | None]:
    """First sample of each cause of sliding: ``{'speed_loss': k, 'slip_angle': k}`` (None: never).

    Speed loss: the smoothed speed below ``(1 - speed_tolerance)`` times the target.  Slip
    angle: an axle's mean slip angle (magnitude, channels ``slip_angle_{w}_deg``) beyond
    ``slip_angle_limit_deg``.
    """
    t = time(ch)
    speed = smooth(col(ch, "speed_kmh") / 3.6, t, ctx.smooth_s)
    out: dict[str, int | None] = {"speed_loss": _first(speed < (1.0 - speed_tolerance) * _target_speed(ch, speed)),
                                  "slip_angle": None}
    names = [f"slip_angle_{w}_deg" for w in ("FL", "FR", "RL", "RR")]
    if has(ch, *names):
        a = [np.abs(0.5 * (col(ch, names[i]) + col(ch, names[i + 1]))) for i in (0, 2)]
        out["slip_angle"] = _first(np.maximum(a[0], a[1]) > slip_angle_limit_deg)
    return out


def quasi_steady_handling(
    ch: pd.DataFrame, ctx: MetricContext, speed_tolerance: float = SPEED_TOLERANCE,
    sideslip_rate_limit_degps: float = SIDESLIP_RATE_LIMIT_DEGPS, ay_rv_tolerance: float = AY_RV_TOLERANCE,
    ay_rv_floor_mps2: float = AY_RV_FLOOR_MPS2, slip_angle_limit_deg: float = SLIP_ANGLE_LIMIT_DEG,
) -> np.ndarray:
    """Quasi-steady samples of a handling test (module docstring); each criterion is applied
    where its channels exist, and no sample after the onset of sliding qualifies."""
    t = time(ch)
    n = len(t)
    speed = smooth(col(ch, "speed_kmh") / 3.6, t, ctx.smooth_s)
    ok = np.abs(speed - _target_speed(ch, speed)) <= speed_tolerance * _target_speed(ch, speed)
    ok &= speed > 1.0
    if has(ch, "vx_mps", "vy_mps") and n > 2:
        beta = np.arctan2(col(ch, "vy_mps"), np.maximum(col(ch, "vx_mps"), 1e-6)) * DEG
        ok &= np.abs(np.gradient(smooth(beta, t, ctx.smooth_s), t)) < sideslip_rate_limit_degps
    if has(ch, "yaw_rate_radps"):
        ay = smooth(col(ch, "ay_mps2"), t, ctx.smooth_s)
        rv = smooth(col(ch, "yaw_rate_radps"), t, ctx.smooth_s) * speed
        ok &= np.abs(ay - rv) < ay_rv_tolerance * np.abs(ay) + ay_rv_floor_mps2
    onset = sliding_onset(ch, ctx, speed_tolerance, slip_angle_limit_deg)
    ks = [k for k in onset.values() if k is not None]
    if ks:
        ok &= np.arange(n) < min(ks)
    return ok


def handling_curve(ch: pd.DataFrame, ctx: MetricContext) -> pd.DataFrame:
    """Handling diagram data: ``ay_mps2``, ``steer_deg``, ``neutral_steer_deg`` and
    ``quasi_steady`` (:func:`quasi_steady_handling`), sign-normalised.

    Lateral acceleration is smoothed over ``ctx.smooth_s``; the neutral steer column is NaN
    without a wheelbase.
    """
    t = time(ch)
    steer = col(ch, "steer_deg")
    s = _turn_sign(steer)
    ay = s * smooth(col(ch, "ay_mps2"), t, ctx.smooth_s)
    speed = col(ch, "speed_kmh") / 3.6
    if ctx.wheelbase_m:
        neutral = neutral_steer_deg(ay, speed, ctx.wheelbase_m)
    else:
        neutral = np.full_like(ay, np.nan)
    return pd.DataFrame({"time_s": t, "ay_mps2": ay, "steer_deg": s * steer,
                         "neutral_steer_deg": neutral, "quasi_steady": quasi_steady_handling(ch, ctx)})


def _gradient_fit(ch: pd.DataFrame, ctx: MetricContext, ay_range_mps2=AY_RANGE_MPS2):
    """``(slope [deg/g], a_y min, a_y max [m/s^2])`` of the understeer gradient fit; NaN when
    fewer than 3 quasi-steady samples lie in the range or without a wheelbase."""
    nan = float("nan")
    if not ctx.wheelbase_m:
        return nan, nan, nan
    hc = handling_curve(ch, ctx)
    ay = hc["ay_mps2"].to_numpy()
    sel = (ay >= ay_range_mps2[0]) & (ay <= ay_range_mps2[1]) & hc["quasi_steady"].to_numpy()
    sel &= np.arange(len(ay)) <= limit_index(ay)  # past the limit the vehicle may spin back into the range
    sel &= np.isfinite(hc["neutral_steer_deg"].to_numpy())
    if sel.sum() < 3:
        return nan, nan, nan
    y = hc["steer_deg"].to_numpy()[sel] - hc["neutral_steer_deg"].to_numpy()[sel]
    slope, _ = np.polyfit(ay[sel] / ctx.g_mps2, y, 1)
    return float(slope), float(np.min(ay[sel])), float(np.max(ay[sel]))


def understeer_gradient(ch: pd.DataFrame, ctx: MetricContext, ay_range_mps2=AY_RANGE_MPS2) -> float:
    """Understeer gradient [deg/g] by least squares of ``delta - delta_0`` on ``a_y / g``.

    Uses the quasi-steady samples (:func:`quasi_steady_handling`) with ``a_y`` in
    ``ay_range_mps2`` [m/s^2] (default 0.5 to 3), before the maximum lateral acceleration.
    NaN without a wheelbase or with fewer than 3 such samples.
    """
    return _gradient_fit(ch, ctx, ay_range_mps2)[0]


def ramp_steer_metrics(ch: pd.DataFrame, ctx: MetricContext) -> dict[str, float]:
    """Handling criteria of a ramp steer (module docstring).

    ``understeer_gradient_deg_per_g`` with the span of lateral acceleration it was fitted over
    (``understeer_fit_min_lateral_acc_mps2``, ``understeer_fit_max_lateral_acc_mps2``),
    ``max_steady_lateral_acc_mps2`` (largest quasi-steady lateral acceleration),
    ``sliding_onset_lateral_acc_mps2``, ``speed_loss_lateral_acc_mps2`` and
    ``slip_angle_limit_lateral_acc_mps2`` (lateral acceleration at the onset of sliding and at
    the first occurrence of each cause; NaN when it does not occur), and
    ``max_lateral_acceleration_mps2`` (largest smoothed lateral acceleration, steady or not).
    """
    t = time(ch)
    s = _turn_sign(col(ch, "steer_deg"))
    ay = s * smooth(col(ch, "ay_mps2"), t, ctx.smooth_s)
    k, lo, hi = _gradient_fit(ch, ctx)
    steady = quasi_steady_handling(ch, ctx)
    onset = sliding_onset(ch, ctx)
    nan = float("nan")
    at = {c: (float(ay[i]) if i is not None else nan) for c, i in onset.items()}
    first = [i for i in onset.values() if i is not None]
    return {
        "understeer_gradient_deg_per_g": k,
        "understeer_fit_min_lateral_acc_mps2": lo,
        "understeer_fit_max_lateral_acc_mps2": hi,
        "max_steady_lateral_acc_mps2": float(np.max(ay[steady])) if steady.any() else nan,
        "sliding_onset_lateral_acc_mps2": float(ay[min(first)]) if first else nan,
        "speed_loss_lateral_acc_mps2": at["speed_loss"],
        "slip_angle_limit_lateral_acc_mps2": at["slip_angle"],
        "max_lateral_acceleration_mps2": float(np.max(ay)),
    }


def steady_state_metrics(ch: pd.DataFrame, ctx: MetricContext, min_duration_s: float = 0.5
                         ) -> dict[str, float]:
    """Steady-state gains on every quasi-steady plateau of speed and steer.

    A sample is quasi-steady when the smoothed speed changes by less than 0.2 m/s^2 and the
    steer by less than 0.1 deg/s and the steer is not zero.  Plateaus are grouped by the
    driver's target speed (channel ``target_speed_kmh``) or else the speed, rounded to
    1 km/h; a plateau must last ``min_duration_s``.  For each, with ``v`` its speed:
    ``yaw_rate_gain_{v}kmh_1ps`` (yaw rate over road-wheel angle, [(rad/s)/rad] = [1/s]) and
    ``lateral_acceleration_gain_{v}kmh_mps2_per_deg``.  The gains of the last plateau are also
    given without the speed: ``yaw_rate_gain_1ps``, ``lateral_acceleration_gain_mps2_per_deg``.
    """
    t = time(ch)
    steer = col(ch, "steer_deg")
    s = _turn_sign(steer)
    speed = smooth(col(ch, "speed_kmh") / 3.6, t, ctx.smooth_s)
    yaw = s * smooth(col(ch, "yaw_rate_radps"), t, ctx.smooth_s)
    ay = s * smooth(col(ch, "ay_mps2"), t, ctx.smooth_s)
    st = s * steer
    dspeed = np.gradient(speed, t) if len(t) > 2 else np.zeros_like(t)
    dsteer = np.gradient(st, t) if len(t) > 2 else np.zeros_like(t)
    steady = (np.abs(dspeed) < 0.2) & (np.abs(dsteer) < 0.1) & (np.abs(st) > 1e-3)
    dt = float(np.median(np.diff(t))) if len(t) > 1 else 0.0
    out: dict[str, float] = {}
    last: tuple[float, float] | None = None
    bins = np.rint(speed * 3.6)
    if has(ch, "target_speed_kmh"):  # the speed the driver holds names the plateau
        target = col(ch, "target_speed_kmh")
        bins = np.where(np.isfinite(target) & (target > 0), np.rint(target), bins)
    for v in sorted(set(bins[steady].tolist())):
        sel = steady & (bins == v)
        if sel.sum() * dt < min_duration_s:
            continue
        g_yaw = float(np.mean(yaw[sel]) / np.mean(st[sel] / DEG))
        g_ay = float(np.mean(ay[sel]) / np.mean(st[sel]))
        out[f"yaw_rate_gain_{v:g}kmh_1ps"] = g_yaw
        out[f"lateral_acceleration_gain_{v:g}kmh_mps2_per_deg"] = g_ay
        t_last = float(t[sel][-1])
        if last is None or t_last >= last[0]:
            last = (t_last, v)
            out["yaw_rate_gain_1ps"] = g_yaw
            out["lateral_acceleration_gain_mps2_per_deg"] = g_ay
    out.setdefault("yaw_rate_gain_1ps", float("nan"))
    out.setdefault("lateral_acceleration_gain_mps2_per_deg", float("nan"))
    return out


def step_response(t: np.ndarray, u: np.ndarray, y: np.ndarray, steady_fraction: float = 0.1,
                  band: float = 0.05) -> dict[str, float]:
    """Transient figures of the response ``y`` to a step (or ramp-step) input ``u``.

    The steady values are the means over the last ``steady_fraction`` of the record.  Times
    are counted from the instant the input reaches 50 % of its final value (ISO 7401).

    Returns ``response_time_s`` (to 90 % of the steady response), ``rise_time_s`` (10 % to
    90 %), ``peak_time_s``, ``peak`` (largest response), ``overshoot_pct`` (``100 (peak -
    steady) / steady``), ``settling_time_s`` (after which ``y`` stays within ``band`` of the
    steady value), ``steady`` and ``gain`` (steady response over steady input).
    """
    t = np.asarray(t, float)
    n = len(t)
    k0 = max(int(n * (1.0 - steady_fraction)), 0)
    u_ss = float(np.mean(u[k0:]))
    y_ss = float(np.mean(y[k0:]))
    s = 1.0 if y_ss >= 0 else -1.0
    ys = s * np.asarray(y, float)
    us = np.sign(u_ss) * np.asarray(u, float) if u_ss != 0 else np.asarray(u, float)
    t50 = first_crossing(t, us, 0.5 * abs(u_ss))
    i50 = int(np.searchsorted(t, t50)) if np.isfinite(t50) else 0
    a = abs(y_ss)
    t10 = first_crossing(t, ys, 0.1 * a, start=i50)
    t90 = first_crossing(t, ys, 0.9 * a, start=i50)
    kp = int(np.argmax(ys))
    outside = np.nonzero(np.abs(ys - a) > band * a)[0]
    if outside.size and outside[-1] + 1 < n:
        t_settle = float(t[outside[-1] + 1]) - t50
    elif outside.size:
        t_settle = float("nan")
    else:
        t_settle = 0.0
    return {
        "response_time_s": t90 - t50,
        "rise_time_s": t90 - t10,
        "peak_time_s": float(t[kp]) - t50,
        "peak": float(s * ys[kp]),
        "overshoot_pct": 100.0 * (float(ys[kp]) - a) / a if a > 0 else float("nan"),
        "settling_time_s": t_settle,
        "steady": y_ss,
        "gain": y_ss / u_ss if u_ss != 0 else float("nan"),
    }


def step_steer_metrics(ch: pd.DataFrame, ctx: MetricContext) -> dict[str, float]:
    """Step-steer transient (thesis fig. 4.18) of the yaw rate [deg/s] to the steer [deg].

    Returns ``yaw_rate_response_time_s``, ``yaw_rate_rise_time_s``, ``yaw_rate_overshoot_pct``,
    ``yaw_rate_settling_time_s`` (5 % band), ``peak_yaw_rate_degps``, ``steady_yaw_rate_degps``,
    ``yaw_rate_gain_1ps`` ((deg/s)/deg), ``steady_lateral_acceleration_mps2``,
    ``lateral_acceleration_gain_mps2_per_deg`` and ``peak_lateral_acceleration_mps2``.
    """
    t = time(ch)
    steer = col(ch, "steer_deg")
    r = step_response(t, steer, col(ch, "yaw_rate_radps") * DEG)
    ay = step_response(t, steer, smooth(col(ch, "ay_mps2"), t, ctx.smooth_s))
    return {
        "yaw_rate_response_time_s": r["response_time_s"],
        "yaw_rate_rise_time_s": r["rise_time_s"],
        "yaw_rate_overshoot_pct": r["overshoot_pct"],
        "yaw_rate_settling_time_s": r["settling_time_s"],
        "peak_yaw_rate_degps": r["peak"],
        "steady_yaw_rate_degps": r["steady"],
        "yaw_rate_gain_1ps": r["gain"],
        "steady_lateral_acceleration_mps2": ay["steady"],
        "lateral_acceleration_gain_mps2_per_deg": ay["gain"],
        "peak_lateral_acceleration_mps2": ay["peak"],
    }


def lane_change_metrics(ch: pd.DataFrame, ctx: MetricContext) -> dict[str, float]:
    """Lane-change figures (thesis fig. 4.19).

    ``peak_yaw_rate_degps`` and ``peak_lateral_acceleration_mps2`` (largest magnitudes),
    ``max_lateral_offset_m`` (largest ``|y - y(0)|``), ``max_sideslip_deg`` (largest
    ``|atan(vy / vx)|`` while ``vx > 1 m/s``) and ``yaw_rate_lag_s`` (delay of the yaw rate
    behind the steer input at the maximum of their cross-correlation).
    """
    t = time(ch)
    steer = col(ch, "steer_deg")
    yaw = col(ch, "yaw_rate_radps") * DEG
    ay = smooth(col(ch, "ay_mps2"), t, ctx.smooth_s)
    out = {
        "peak_yaw_rate_degps": float(np.max(np.abs(yaw))),
        "peak_lateral_acceleration_mps2": float(np.max(np.abs(ay))),
    }
    if has(ch, "y_m"):
        y = col(ch, "y_m")
        out["max_lateral_offset_m"] = float(np.max(np.abs(y - y[0])))
    if has(ch, "vx_mps", "vy_mps"):
        vx, vy = col(ch, "vx_mps"), col(ch, "vy_mps")
        mov = vx > 1.0
        out["max_sideslip_deg"] = float(np.max(np.abs(np.arctan2(vy[mov], vx[mov])) * DEG)) if mov.any() else float("nan")
    out["yaw_rate_lag_s"] = response_lag(t, steer, yaw)
    return out


def response_lag(t: np.ndarray, u: np.ndarray, y: np.ndarray) -> float:
    """Delay [s] of ``y`` behind ``u`` at the peak of their cross-correlation (>= 0)."""
    if len(t) < 4 or np.allclose(u, u[0]) or np.allclose(y, y[0]):
        return float("nan")
    dt = float(np.median(np.diff(t)))
    a = np.asarray(u, float) - np.mean(u)
    b = np.asarray(y, float) - np.mean(y)
    corr = np.correlate(b, a, mode="full")[len(a) - 1:]
    return float(np.argmax(corr) * dt)
