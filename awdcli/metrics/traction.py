"""Traction criteria (thesis 6.2.1): drawbar pull, drawbar power, tractive efficiency.

Equations (thesis chapter 6, after Wong):

* eq. 6.28, drawbar pull ``F_d = sum_i F_x,i - sum R``.  The tyre model returns the *net*
  tractive force of each wheel (thrust minus internal and soil rolling resistance), so, as the
  thesis states, the remaining resistance ``sum R`` is the aerodynamic drag and the grade
  resistance only.
* drawbar power ``P_d = F_d * V``.
* eq. 6.29, tractive efficiency ``eta_t = eta_tr * eta_s * eta_m``.
* eq. 6.30, transmission efficiency ``eta_tr = sum_i M_i w_i / (M_e w_e)``: power at the
  wheels over the power the engine delivers to the driveline (channel ``input_power_W``).
* eq. 6.31, slip efficiency.  The OCR prints the two-axle form
  ``eta_s = 1 - (M_f w_f i_f + M_r w_r i_r) / (M_f w_f + M_r w_r)``; here it is applied to the
  four wheels: ``eta_s = 1 - sum_i M_i w_i i_i / sum_i M_i w_i``.
* eq. 6.32, motion efficiency ``eta_m = (sum F_x - sum R) / sum_i (M_i / r_i)``: drawbar pull
  over the thrust the wheel torques would give without losses.

With ``V = r_i w_i (1 - i_i)`` for every wheel the product of the three factors is exactly
``F_d V / (M_e w_e)`` (tested).

The vehicle slip of a drawbar pull curve is the power-weighted wheel slip
``sum M_i w_i i_i / sum M_i w_i`` (= ``1 - eta_s``): equal to the common slip when all wheels
slip alike (locked centre differential) and to the driven axle's slip for FWD/RWD.

Quasi-steady samples (:func:`quasi_steady`): a drawbar pull is a steady-state figure, so the
curves and the maxima are read only where the vehicle's inertia force is small against the
pull, ``|m a_x| < QUASI_STEADY_TOLERANCE |F_d|`` (2 %), with the load applied (towing force
> 0, the test phase after the settle time) and the vehicle moving faster than
``MIN_SPEED_MPS``.  Elsewhere the towing force differs from the pull by ``m a_x`` (a vehicle
that decelerates is pulled back by more than its tyres deliver), which is not a point of the
pull-slip characteristic.

The efficiencies are curves along the drawbar pull (:func:`efficiency_curve`); they are
reported at named points: the maximum tractive efficiency (``max_tractive_efficiency`` and
the three factors there) and declared pull levels (``{name}_at_{x}kN``, the first
quasi-steady crossing of ``x`` kN while the load grows; levels ``ctx.pull_levels_N``).
"""

from __future__ import annotations

import numpy as np
import pandas as pd

from awdcli.metrics.context import MetricContext
from awdcli.metrics.series import FRONT, REAR, WHEELS, col, has, smooth, time

#: Samples below this forward speed [m/s] are ignored by the quasi-steady traction criteria.
MIN_SPEED_MPS = 0.5
#: Largest inertia force ``|m a_x|`` of a quasi-steady sample, as a fraction of the pull [-].
QUASI_STEADY_TOLERANCE = 0.02
#: Names of the efficiencies (eq. 6.29-6.32).
EFFICIENCIES = ("transmission_efficiency", "slip_efficiency", "motion_efficiency", "tractive_efficiency")
#: A quasi-steady sample satisfies the criterion over this window centred on it [s] (a
#: state that oscillates, as a viscous coupling cycling in hump mode, passes the criterion
#: at the turning points of its speed, where the pull may be at a peak).
QUASI_STEADY_WINDOW_S = 1.0
#: Bin width of the tabulated efficiency curve [N].
CURVE_STEP_N = 250.0


def resisting_force(ch: pd.DataFrame, ctx: MetricContext) -> np.ndarray:
    """Aerodynamic drag plus grade resistance ``sum R`` of eq. 6.28 [N]."""
    vx = col(ch, "vx_mps")
    r = ctx.drag_factor_N_per_mps2 * vx * np.abs(vx)  # eq. 4.55
    if ctx.grade_rad and ctx.mass_kg:
        r = r + ctx.mass_kg * ctx.g_mps2 * np.sin(ctx.grade_rad)
    return r


def drawbar_pull(ch: pd.DataFrame, ctx: MetricContext) -> np.ndarray:
    """Drawbar pull [N] at every sample (eq. 6.28)."""
    total = sum(col(ch, f"Fx_{w}_N") for w in WHEELS)
    return total - resisting_force(ch, ctx)  # eq. 6.28


def drawbar_power(ch: pd.DataFrame, ctx: MetricContext) -> np.ndarray:
    """Drawbar power ``F_d V`` [W]."""
    return drawbar_pull(ch, ctx) * col(ch, "vx_mps")


def inertia_force(ch: pd.DataFrame, ctx: MetricContext) -> np.ndarray:
    """Inertia force of the vehicle ``m a_x`` [N], ``a_x`` smoothed over ``ctx.smooth_s``.

    With the gross mass from the context; without it, the difference between the drawbar
    pull and the towing force (the same force by the vehicle's longitudinal balance); zero
    when the time history holds neither ``ax_mps2`` nor ``towing_force_N`` (no information:
    every sample counts as quasi-steady).
    """
    t = time(ch)
    if ctx.mass_kg and has(ch, "ax_mps2"):
        return ctx.mass_kg * smooth(col(ch, "ax_mps2"), t, ctx.smooth_s)
    if has(ch, "towing_force_N"):
        return smooth(drawbar_pull(ch, ctx) - col(ch, "towing_force_N"), t, ctx.smooth_s)
    return np.zeros(len(t))


def towed(ch: pd.DataFrame) -> bool:
    """True when the run has a towing force (a drawbar pull test)."""
    return has(ch, "towing_force_N") and bool(np.any(col(ch, "towing_force_N") > 0.0))


def loaded_phase(ch: pd.DataFrame) -> np.ndarray:
    """Samples of the test phase: the towing force is applied (all samples of a run without one)."""
    if towed(ch):
        return col(ch, "towing_force_N") > 0.0
    return np.ones(len(ch), dtype=bool)


def quasi_steady(ch: pd.DataFrame, ctx: MetricContext, tolerance: float = QUASI_STEADY_TOLERANCE,
                 window_s: float = QUASI_STEADY_WINDOW_S) -> np.ndarray:
    """Quasi-steady samples of a drawbar pull test (module docstring).

    ``|m a_x| < tolerance |F_d|`` (both smoothed over ``ctx.smooth_s``), in the
    test phase (:func:`loaded_phase`), at a forward speed above ``MIN_SPEED_MPS``, throughout
    ``window_s`` [s] centred on the sample (``QUASI_STEADY_WINDOW_S``, 1 s).  A run
    without a towing force (:func:`towed`; an acceleration, say) is no drawbar test: there
    every sample above ``MIN_SPEED_MPS`` counts.
    """
    t = time(ch)
    moving = col(ch, "vx_mps") > MIN_SPEED_MPS
    if not towed(ch):
        return moving
    fd = smooth(drawbar_pull(ch, ctx), t, ctx.smooth_s)
    ma = inertia_force(ch, ctx)
    with np.errstate(invalid="ignore"):
        ok = np.abs(ma) < tolerance * np.abs(fd)
    ok &= loaded_phase(ch) & moving
    dt = float(np.median(np.diff(t))) if len(t) > 1 else 0.0
    n = int(round(window_s / dt)) if dt > 0 and window_s > 0 else 1
    if n > 1:  # the criterion must hold over the whole window around the sample
        ok = pd.Series(ok.astype(float)).rolling(n, center=True, min_periods=1).min().to_numpy() > 0.5
    return ok


def wheel_power(ch: pd.DataFrame) -> np.ndarray:
    """Power delivered to the four wheels ``sum M_i w_i`` [W]."""
    return sum(col(ch, f"drive_torque_{w}_Nm") * col(ch, f"omega_{w}_radps") for w in WHEELS)


def vehicle_slip(ch: pd.DataFrame) -> np.ndarray:
    """Power-weighted slip of the driven wheels [-] (``1 - eta_s``); NaN where no power flows."""
    p = wheel_power(ch)
    ps = sum(
        col(ch, f"drive_torque_{w}_Nm") * col(ch, f"omega_{w}_radps") * col(ch, f"slip_{w}")
        for w in WHEELS
    )
    with np.errstate(invalid="ignore", divide="ignore"):
        return np.where(np.abs(p) > 1e-9, ps / p, np.nan)


def axle_slip(ch: pd.DataFrame, axle: str) -> np.ndarray:
    """Mean longitudinal slip of the two wheels of ``axle`` ('front' or 'rear') [-]."""
    wheels = FRONT if axle == "front" else REAR
    return 0.5 * (col(ch, f"slip_{wheels[0]}") + col(ch, f"slip_{wheels[1]}"))


def axle_force(ch: pd.DataFrame, axle: str) -> np.ndarray:
    """Net tractive force of ``axle`` [N]: its channel, or the sum of its wheels' Fx."""
    name = f"net_tractive_force_{axle}_N"
    if has(ch, name):
        return col(ch, name)
    wheels = FRONT if axle == "front" else REAR
    return col(ch, f"Fx_{wheels[0]}_N") + col(ch, f"Fx_{wheels[1]}_N")


def rolling_radii(ch: pd.DataFrame, ctx: MetricContext) -> np.ndarray:
    """Rolling radius of each wheel [m].

    From the context when given; otherwise estimated from the slip definition
    ``i = 1 - V / (r w)`` as the median of ``V / (w (1 - i))`` over samples with
    ``|i| < 0.5``, ``w > 1 rad/s`` and ``V > 0.5 m/s``.
    """
    if ctx.rolling_radius_m is not None:
        return np.asarray(ctx.rolling_radius_m, dtype=float)
    vx = col(ch, "vx_mps")
    radii = []
    for w in WHEELS:
        om = col(ch, f"omega_{w}_radps")
        sl = col(ch, f"slip_{w}")
        ok = (np.abs(sl) < 0.5) & (om > 1.0) & (vx > MIN_SPEED_MPS)
        if not ok.any():
            radii.append(np.nan)
            continue
        radii.append(float(np.median(vx[ok] / (om[ok] * (1.0 - sl[ok])))))
    return np.asarray(radii)


def efficiencies(ch: pd.DataFrame, ctx: MetricContext) -> pd.DataFrame:
    """Tractive efficiency and its three factors at every sample (eq. 6.29-6.32).

    Returns a DataFrame with ``time_s``, ``drawbar_pull_N``, ``transmission_efficiency``,
    ``slip_efficiency``, ``motion_efficiency``, ``tractive_efficiency`` and ``valid`` (the
    samples where the engine and the wheels deliver positive power and the vehicle moves).
    """
    t = time(ch)
    fd = drawbar_pull(ch, ctx)
    pw = wheel_power(ch)
    pe = col(ch, "input_power_W")
    radii = rolling_radii(ch, ctx)
    thrust = sum(col(ch, f"drive_torque_{w}_Nm") / radii[k] for k, w in enumerate(WHEELS))
    slip_loss = sum(
        col(ch, f"drive_torque_{w}_Nm") * col(ch, f"omega_{w}_radps") * col(ch, f"slip_{w}")
        for w in WHEELS
    )
    vx = col(ch, "vx_mps")
    pe_max = float(np.nanmax(pe)) if len(pe) else 0.0
    valid = (pe > 0.05 * max(pe_max, 1e-12)) & (pw > 0) & (vx > MIN_SPEED_MPS) & (thrust > 0)
    with np.errstate(invalid="ignore", divide="ignore"):
        eta_tr = np.where(valid, pw / pe, np.nan)  # eq. 6.30
        eta_s = np.where(valid, 1.0 - slip_loss / pw, np.nan)  # eq. 6.31
        eta_m = np.where(valid, fd / thrust, np.nan)  # eq. 6.32
    eta_t = eta_tr * eta_s * eta_m  # eq. 6.29
    return pd.DataFrame(
        {
            "time_s": t,
            "drawbar_pull_N": fd,
            "transmission_efficiency": eta_tr,
            "slip_efficiency": eta_s,
            "motion_efficiency": eta_m,
            "tractive_efficiency": eta_t,
            "valid": valid,
        }
    )


def _argmax_valid(values: np.ndarray, valid: np.ndarray) -> int | None:
    v = np.where(valid & np.isfinite(values), values, -np.inf)
    if not np.isfinite(v).any():
        return None
    return int(np.argmax(v))


def traction_metrics(ch: pd.DataFrame, ctx: MetricContext) -> dict[str, float]:
    """Drawbar pull criteria of a drawbar pull (or any straight-line) time history.

    Returns ``max_drawbar_pull_N`` (the largest quasi-steady drawbar pull, :func:`quasi_steady`),
    ``slip_at_max_drawbar_pull`` (power-weighted vehicle slip), ``slip_front_at_max_drawbar_pull``,
    ``slip_rear_at_max_drawbar_pull``, ``speed_at_max_drawbar_pull_kmh``,
    ``inertia_ratio_at_max_drawbar_pull`` (``|m a_x| / F_d`` there, below the 2 % tolerance),
    ``peak_towing_force_N`` (the largest towing force of the run, quasi-steady or not),
    ``max_drawbar_power_W``, ``max_net_tractive_force_front_N``,
    ``max_net_tractive_force_rear_N`` and, per wheel ``{w}``, ``max_net_tractive_force_{w}_N``
    and ``slip_{w}_at_max_net_tractive_force`` (all maxima over the quasi-steady samples).
    Curves are smoothed over ``ctx.smooth_s`` first.  A time history without a towing force
    channel or a quasi-steady sample gives NaN.
    """
    t = time(ch)
    vx = col(ch, "vx_mps")
    fd = smooth(drawbar_pull(ch, ctx), t, ctx.smooth_s)
    slip = smooth(vehicle_slip(ch), t, ctx.smooth_s)
    steady = quasi_steady(ch, ctx)
    nan = float("nan")
    out = {
        "max_drawbar_pull_N": nan,
        "slip_at_max_drawbar_pull": nan,
        "slip_front_at_max_drawbar_pull": nan,
        "slip_rear_at_max_drawbar_pull": nan,
        "speed_at_max_drawbar_pull_kmh": nan,
        "inertia_ratio_at_max_drawbar_pull": nan,
        "peak_towing_force_N": float(np.max(col(ch, "towing_force_N"))) if has(ch, "towing_force_N") else nan,
        "max_drawbar_power_W": nan,
        "max_net_tractive_force_front_N": nan,
        "max_net_tractive_force_rear_N": nan,
    }
    k = _argmax_valid(fd, steady)
    if k is None:
        return out
    out["max_drawbar_pull_N"] = float(fd[k])
    out["slip_at_max_drawbar_pull"] = float(slip[k])
    out["slip_front_at_max_drawbar_pull"] = float(smooth(axle_slip(ch, "front"), t, ctx.smooth_s)[k])
    out["slip_rear_at_max_drawbar_pull"] = float(smooth(axle_slip(ch, "rear"), t, ctx.smooth_s)[k])
    out["speed_at_max_drawbar_pull_kmh"] = float(vx[k] * 3.6)
    out["inertia_ratio_at_max_drawbar_pull"] = float(abs(inertia_force(ch, ctx)[k]) / abs(fd[k]))
    power = smooth(drawbar_power(ch, ctx), t, ctx.smooth_s)
    out["max_drawbar_power_W"] = float(np.max(np.where(steady, power, -np.inf)))
    for axle in ("front", "rear"):
        f = smooth(axle_force(ch, axle), t, ctx.smooth_s)
        out[f"max_net_tractive_force_{axle}_N"] = float(np.max(np.where(steady, f, -np.inf)))
    for w in WHEELS:
        f = smooth(col(ch, f"Fx_{w}_N"), t, ctx.smooth_s)
        kw = _argmax_valid(f, steady)
        out[f"max_net_tractive_force_{w}_N"] = float(f[kw])
        out[f"slip_{w}_at_max_net_tractive_force"] = float(smooth(col(ch, f"slip_{w}"), t, ctx.smooth_s)[kw])
    return out


def _smoothed_efficiencies(ch: pd.DataFrame, ctx: MetricContext) -> tuple[dict, np.ndarray, np.ndarray]:
    """Smoothed efficiencies, drawbar pull and the samples where they are read.

    The factors are smoothed over ``ctx.smooth_s`` and the tractive efficiency is their
    product (eq. 6.29); the samples are the valid (:func:`efficiencies`), quasi-steady ones.
    """
    eff = efficiencies(ch, ctx)
    t = eff["time_s"].to_numpy()
    sm = {n: smooth(eff[n].to_numpy(), t, ctx.smooth_s) for n in EFFICIENCIES[:3]}
    sm["tractive_efficiency"] = sm[EFFICIENCIES[0]] * sm[EFFICIENCIES[1]] * sm[EFFICIENCIES[2]]  # eq. 6.29
    fd = smooth(eff["drawbar_pull_N"].to_numpy(), t, ctx.smooth_s)
    use = eff["valid"].to_numpy() & quasi_steady(ch, ctx)
    for n in EFFICIENCIES:
        use &= np.isfinite(sm[n])
    return sm, fd, use


def efficiency_at_pull(fd: np.ndarray, values: np.ndarray, use: np.ndarray, level_N: float) -> float:
    """``values`` where the drawbar pull first reaches ``level_N`` [N] on the samples ``use``.

    Linear interpolation between the two quasi-steady samples around the first crossing
    (while the load grows); NaN when the pull never reaches the level there.
    """
    idx = np.flatnonzero(use)
    if idx.size == 0:
        return float("nan")
    f = fd[idx]
    hit = np.flatnonzero(f >= level_N)
    if hit.size == 0:
        return float("nan")
    j = int(hit[0])
    if j == 0 or f[j] == f[j - 1]:
        return float(values[idx[j]])
    a, b = idx[j - 1], idx[j]
    w = (level_N - fd[a]) / (fd[b] - fd[a])
    return float(values[a] + w * (values[b] - values[a]))


def pull_level_name(name: str, level_N: float) -> str:
    """Metric name of ``name`` at a pull level: ``('motion_efficiency', 6000) -> 'motion_efficiency_at_6kN'``."""
    return f"{name}_at_{level_N / 1000.0:g}kN"


def efficiency_metrics(ch: pd.DataFrame, ctx: MetricContext) -> dict[str, float]:
    """Tractive efficiency and its factors at named points (eq. 6.29-6.32).

    Returns ``max_tractive_efficiency``, ``transmission_efficiency``, ``slip_efficiency``,
    ``motion_efficiency`` (all at the quasi-steady sample of maximum smoothed tractive
    efficiency, the point the thesis comparison uses), ``drawbar_pull_at_max_tractive_efficiency_N``
    and, for every level ``x`` of ``ctx.pull_levels_N``, ``{name}_at_{x}kN`` for the four
    efficiencies (:func:`efficiency_at_pull`).  NaN where the drawbar pull never becomes
    positive or never reaches the level.
    """
    sm, fd, use = _smoothed_efficiencies(ch, ctx)
    names = EFFICIENCIES[:3]
    nan = float("nan")
    out = {"max_tractive_efficiency": nan, **{n: nan for n in names},
           "drawbar_pull_at_max_tractive_efficiency_N": nan}
    k = _argmax_valid(sm["tractive_efficiency"], use & (fd > 0))  # a vehicle that pulls nothing has no efficiency
    if k is not None:
        out["max_tractive_efficiency"] = float(sm["tractive_efficiency"][k])
        out.update({n: float(sm[n][k]) for n in names})
        out["drawbar_pull_at_max_tractive_efficiency_N"] = float(fd[k])
    for level in ctx.pull_levels_N:
        for n in EFFICIENCIES:
            out[pull_level_name(n, float(level))] = efficiency_at_pull(fd, sm[n], use, float(level))
    return out


def efficiency_curve(ch: pd.DataFrame, ctx: MetricContext, step_N: float = CURVE_STEP_N) -> pd.DataFrame:
    """The efficiencies as curves against the drawbar pull (the table of fig. 6.10/6.11).

    One row per ``step_N`` bin of the quasi-steady drawbar pull while the load grows (the test
    up to the first sample of maximum quasi-steady pull; a hold is not part of the curve):
    ``drawbar_pull_N`` (bin centre), the mean ``slip`` and the mean of each efficiency over
    the bin, and ``samples``.  Empty when no sample is quasi-steady.
    """
    sm, fd, use = _smoothed_efficiencies(ch, ctx)
    t = time(ch)
    slip = smooth(vehicle_slip(ch), t, ctx.smooth_s)
    cols = ["drawbar_pull_N", "slip", *EFFICIENCIES, "samples"]
    k = _argmax_valid(fd, use)
    if k is None:
        return pd.DataFrame(columns=cols)
    sel = use & (np.arange(len(fd)) <= k)
    df = pd.DataFrame({"bin": np.floor(fd[sel] / step_N), "slip": slip[sel],
                       **{n: sm[n][sel] for n in EFFICIENCIES}})
    g = df.groupby("bin", sort=True)
    out = g.mean()
    out["samples"] = g.size()
    out.insert(0, "drawbar_pull_N", (out.index.to_numpy() + 0.5) * step_N)
    return out.reset_index(drop=True)[cols]


def traction_curves(ch: pd.DataFrame, ctx: MetricContext) -> pd.DataFrame:
    """Force-slip and efficiency curves (for the fig. 6.9-6.12 charts), one row per sample.

    Columns: ``time_s``, ``drawbar_pull_N``, ``slip`` (vehicle), ``slip_front``,
    ``slip_rear``, ``force_front_N``, ``force_rear_N``, ``slip_{w}``, ``Fx_{w}_N`` for each
    wheel, the efficiencies and ``quasi_steady`` (:func:`quasi_steady`); only the test phase
    (:func:`loaded_phase`) at forward speeds above 0.5 m/s; smoothed over ``ctx.smooth_s``.
    """
    t = time(ch)
    eff = efficiencies(ch, ctx)
    data = {
        "time_s": t,
        "drawbar_pull_N": drawbar_pull(ch, ctx),
        "slip": vehicle_slip(ch),
        "slip_front": axle_slip(ch, "front"),
        "slip_rear": axle_slip(ch, "rear"),
        "force_front_N": axle_force(ch, "front"),
        "force_rear_N": axle_force(ch, "rear"),
    }
    for w in WHEELS:
        data[f"slip_{w}"] = col(ch, f"slip_{w}")
        data[f"Fx_{w}_N"] = col(ch, f"Fx_{w}_N")
    for n in EFFICIENCIES:
        data[n] = eff[n].to_numpy()
    out = pd.DataFrame(data)
    for c in out.columns:
        if c != "time_s":
            out[c] = smooth(out[c].to_numpy(), t, ctx.smooth_s)
    out["quasi_steady"] = quasi_steady(ch, ctx)
    keep = (col(ch, "vx_mps") > MIN_SPEED_MPS) & loaded_phase(ch)
    return out[keep].reset_index(drop=True)
