"""Run the stages of one case: static equilibrium, integration, channel table.

``run_stages(case, stages, progress=None) -> SimResult``.  The stages come from the
manoeuvre layer (:func:`awdcli.manoeuvres.plan.plan_manoeuvre`;
:func:`awdcli.manoeuvres.simulate.run_case` does both); the caller (the study) writes the
table.

``progress`` (optional) is called as ``progress(done_s, total_s)`` with simulated seconds
(summed over the stages of a steady-state manoeuvre) while the run advances.

A ``steady_state`` manoeuvre runs one stage per speed, each from equilibrium at its speed;
the stages are concatenated in one table with ``time_s`` continuing (stage ``k`` starts
where stage ``k-1`` ended) and the channel ``stage`` giving the stage index; ``meta["stages"]``
lists each stage's label, target speed, gear and time span.
"""

from __future__ import annotations

import time
from typing import Callable, Optional

import numpy as np
import pandas as pd

from awdcli.errors import SimulationError
from awdcli.sim.driver import SPEED_OPEN, XD_INTEGRAL
from awdcli.sim import channels as C
from awdcli.sim.energy import energy_audit
from awdcli.sim.build import Model, build_model
from awdcli.sim.compile_watch import CompileWatch
from awdcli.sim.equilibrium import static_equilibrium
from awdcli.sim.integrate import integrate_ivp, integrate_rk4
from awdcli.sim.model import CONTACT_TERRA, IX_DRIVER, rhs_eval
from awdcli.sim.limits import unit_limit_events
from awdcli.sim.result import SimResult
from awdcli.sim.stage import Stage

RPM = 2.0 * np.pi / 60.0


def cruise_throttle(model: Model, x: np.ndarray, dd: np.ndarray, vehicle) -> float:
    """Throttle that balances the resistance at the initial state (controller preset) [-].

    Resistance: the tyres' net longitudinal forces at free rolling plus aerodynamic drag and
    the grade resistance ``m g sin(grade) cos(camber)``,
    carried to the engine through the overall ratio of the held gear; the throttle follows
    from the engine law of the vehicle file, ``M = u (M_full + M_f) - M_f``.
    """
    _, ch, _ = rhs_eval(0.0, x, dd, model.P, model.n_ch)
    fx = sum(ch[C.CH_WHEEL0 + C.N_W * i + C.CH_W_FX] for i in range(4))
    veh = model.P.veh
    u = float(model.stage.initial_speed_mps)
    m = veh.sprung_mass_kg + float(np.sum(veh.unsprung_mass_kg))
    res = max(0.0, -fx + 0.5 * veh.air_density_kgpm3 * veh.drag_coefficient * veh.frontal_area_m2 * u * u
              + m * veh.g_mps2 * np.sin(model.P.grade) * np.cos(model.P.camber))
    gear = int(model.stage.gear)
    e = vehicle.engine
    tc = vehicle.transfer_case
    rng = model.stage.transfer_range
    tr = tc.ratio if rng is None else (tc.low_ratio if rng == "low" else tc.high_ratio)
    ratio = vehicle.gearbox.ratios[gear - 1] * tr * vehicle.axle_differentials.rear_ratio
    eta = vehicle.gearbox.efficiencies[gear - 1]
    w_e = float(model.stage.initial_speed_mps / vehicle.tyre.dynamic_radius_m * ratio)
    m_need = res * vehicle.tyre.dynamic_radius_m / (ratio * eta)
    m_full = float(np.interp(w_e / RPM, e.torque_curve.speed_rpm, e.torque_curve.torque_Nm))
    m_f = e.friction_torque_Nm + e.friction_viscous_Nms_per_rad * w_e
    if m_full + m_f <= 0:
        return 0.0
    return float(np.clip((m_need + m_f) / (m_full + m_f), 0.0, 1.0))


def prepare(case, stage: Stage, contact: int = CONTACT_TERRA, **kw) -> tuple[Model, np.ndarray, np.ndarray]:
    """Build a stage's model and its initial state at static equilibrium.

    Returns
    -------
    (model, x0, dd0)
    """
    model = build_model(case, stage, contact=contact, **kw)
    x0 = static_equilibrium(model, model.x0, model.dd0)
    dd0 = model.dd0.copy()
    drv = stage.driver
    if drv.speed_mode != SPEED_OPEN and drv.ki > 0 and stage.initial_speed_mps > 0:
        u0 = cruise_throttle(model, x0, dd0, case.vehicle)
        x0[IX_DRIVER + XD_INTEGRAL] = u0 / drv.ki
    return model, x0, dd0


def run_stage(model: Model, x0, dd0, solver, progress=None, offset_s: float = 0.0, total_s: float = 0.0):
    """Integrate one prepared stage with the configured solver.

    Returns
    -------
    (frame, events, t_end, n_rhs)
    """
    st = model.stage
    dur = float(st.duration_s)

    def prog(t, _T):
        if progress is not None:
            progress(offset_s + t, total_s or dur)

    if solver.method == "rk4":
        times, rows, events, t_end, n_rhs = integrate_rk4(model, x0, dd0, dur, float(solver.step_s),
                                                          float(solver.output_step_s), prog)
    else:
        times, rows, events, t_end, n_rhs = integrate_ivp(
            model, x0, dd0, dur, float(solver.output_step_s), method=solver.method, rtol=float(solver.rtol),
            atol=float(solver.atol), max_step_s=solver.max_step_s, breaks=st.breaks, progress=prog,
        )
    if rows.size == 0:
        raise SimulationError("no output samples", 0.0, None)
    bad = ~np.isfinite(rows)
    if bad.any():
        i, j = np.argwhere(bad)[0]
        raise SimulationError("channel became non-finite", float(times[i]), model.spec.names[j])
    frame = C.to_frame(times, rows, model.spec)
    keep = ["time_s"] + [model.spec.names[j] for j in model.extra["keep"]]
    return frame[keep], events, t_end, n_rhs


def run_stages(case, stages: list[Stage], progress: Optional[Callable[[float, float], None]] = None,
               t_wall: Optional[float] = None) -> SimResult:
    """Simulate the stages of one resolved case, one after the other.

    Parameters
    ----------
    case : CaseConfig
        A resolved case (vehicle, soil, layout, devices/fluids, manoeuvre, solver).
    stages : list of Stage
        The case's manoeuvre compiled into stages (one, or one per speed of a steady state).
    progress : callable(done_s, total_s), optional
        Progress callback in simulated seconds.
    t_wall : float, optional
        ``time.perf_counter()`` when the case started (default: now); the wall time in
        ``meta`` counts from it, without the time spent compiling kernels on their first use
        (``meta["compile_s"]``), so that ``wall_time_s`` and ``real_time_factor`` measure the
        simulation.

    Returns
    -------
    SimResult
        ``channels`` (first column ``time_s``) and ``meta``.

    Raises
    ------
    SimulationError
        The integration failed (reason, time, channel or state).
    """
    if t_wall is None:
        t_wall = time.perf_counter()
    with CompileWatch() as compiling:
        result = _run_stages(case, stages, progress)
    wall = max(time.perf_counter() - t_wall - compiling.seconds, 1e-9)
    sim_s = result.meta["duration_s"]
    result.meta.update({"wall_time_s": wall, "compile_s": compiling.seconds,
                        "real_time_factor": sim_s / wall})
    return result


def _run_stages(case, stages: list[Stage], progress) -> SimResult:
    total = float(sum(s.duration_s for s in stages))
    frames = []
    events: list[dict] = []
    info = []
    offset = 0.0
    n_rhs = 0
    terminated = None
    for k, st in enumerate(stages):
        model, x0, dd0 = prepare(case, st)
        frame, ev, t_end, n = run_stage(model, x0, dd0, case.solver, progress, offset, total)
        n_rhs += n
        stopped = t_end < st.duration_s - 1e-9
        if stopped:
            terminated = "stop condition reached"
        if len(stages) > 1:
            frame = frame.copy()
            frame["time_s"] = frame["time_s"] + offset
            frame.insert(1, "stage", k)
            for e in ev:
                e["time_s"] = e["time_s"] + offset
                e["stage"] = k
        frames.append(frame)
        events.extend(ev)
        info.append({"label": st.label, "target_speed_kmh": st.target_speed_mps * 3.6, "gear": st.gear,
                     "start_s": offset, "end_s": offset + t_end})
        offset += t_end
        if stopped and st.last_if_stopped:
            break
    channels = pd.concat(frames, ignore_index=True) if len(frames) > 1 else frames[0]
    limit_events = unit_limit_events(channels, getattr(model.drivetrain, "unit_positions", ()), model.P.visco)
    if limit_events and case.solver.stop_at_limit:
        t_stop = limit_events[0]["time_s"]
        channels = channels[channels["time_s"] <= t_stop].reset_index(drop=True)
        limit_events = [e for e in limit_events if e["time_s"] <= t_stop]
        offset = min(offset, t_stop)
        terminated = "device limit reached"
    audit = energy_audit(channels)
    sim_s = float(offset)
    solver = case.solver
    meta = {
        "manoeuvre": case.manoeuvre.type,
        "solver": {"method": solver.method, "step_s": solver.step_s if solver.method == "rk4" else None,
                   "rtol": solver.rtol if solver.method != "rk4" else None,
                   "atol": solver.atol if solver.method != "rk4" else None,
                   "output_step_s": solver.output_step_s},
        "events": events,
        "duration_s": sim_s,
        "terminated": terminated,
        "limit_events": limit_events,
        "n_rhs": int(n_rhs),
        "stages": info,
        "energy_J": {**audit["terms"], "residual_J": audit["residual_J"], "turnover_J": audit["turnover_J"]},
        "energy_residual_pct": audit["energy_residual_pct"],
    }
    return SimResult(channels=channels, meta=meta)


__all__ = ["run_stages", "prepare", "run_stage", "cruise_throttle"]
