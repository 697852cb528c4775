"""Manoeuvre configurations compiled into driver programmes (thesis 4.4, 6.2).

:func:`plan_manoeuvre` turns a validated manoeuvre (``awdcli.config`` schema) into one or more
:class:`awdcli.sim.stage.Stage` objects: each stage is one simulation with its own initial speed and gear and
a :class:`awdcli.sim.driver.DriverParams` programme.  Only ``steady_state`` has several
stages (one per speed, each started from equilibrium at that speed); every other manoeuvre is
one stage.

Readings and defaults (the thesis gives the manoeuvres in prose, 4.4 and 6.2):

* ``acceleration``: throttle at its set value from the start; from rest the clutch is engaged
  along a ramp of ``LAUNCH_ENGAGE_S`` while the throttle rises over ``THROTTLE_RAMP_S``
  ("the throttle increases until the engine speed reaches its maximum value", 4.4.1).  An
  up-shift starts when the engine reaches the up-shift speed (default: the governed speed less
  ``UPSHIFT_MARGIN``, so that the shift point is reached even where the cut-off is not a
  step); the clutch is open and the throttle released for the gearbox's ``shift_time_s``, the
  clutch then re-engages over ``ENGAGE_S`` and the throttle is re-applied over
  ``THROTTLE_RAMP_S``.
* ``drawbar_pull`` (6.2.1, fig. 6.8): lowest gear, read as first gear in the transfer box's
  low range (``DRAWBAR_RANGE``; at 15 km/h the engine then turns at about 4100 rpm, below the
  governed speed, and the engine can drive the wheels to full slip; in the high range it lugs
  down at about 7 kN of pull on clay before the wheels slip).  The PID controls the throttle
  so that the driven wheels' mean circumferential speed ``omega r_d`` stays at the set speed
  (15 km/h): with the gear fixed this is the engine speed, as the driver of a real test keeps
  "the engine revolutions and hence the vehicle speed" (6.2.1); the ground speed is not
  controlled and falls as the slip grows.  Behind the vehicle a load vehicle brakes
  (:mod:`awdcli.sim.driver`, ``load_vehicle``): its braking capacity is zero for
  ``settle_time_s``, then grows from ``initial_towing_force_N`` at
  ``towing_force_rate_N_per_s``, slower while the test vehicle decelerates (the capacity
  stops growing where the vehicle's inertia force reaches ``inertia_limit``, 1 %, of it, so
  the curve stays quasi-steady up to full slip); the towing force is that capacity, faded to zero below
  ``crawl_speed_kmh``, so it holds the vehicle back to a crawl but never drags it backwards.
  The slip sweeps from free rolling to full slip: the mean driven-wheel slip reaches
  ``stop_slip``, or the load has pulled the vehicle down to the crawl (one axle at full slip
  while the other still rolls, as with a weak viscous coupling).  There the test ends, or,
  with ``hold_s > 0``, the load is held for ``hold_s`` (at the capacity reached, or at
  ``hold_fraction`` of the drawbar pull at full slip) so that a visco device heats and may
  hump.  The stage lasts at most ``duration_s + hold_s``.  No braking by the controller.
* ``gradeability``: one stage per grade (``grade_step_pct``, twice that, ... up to
  ``max_grade_pct``), each started at the crawl speed on its grade (chassis at equilibrium,
  the controller preset to the throttle that balances the grade resistance) in the lowest gear
  of the transfer box's low range; the PID holds the driven wheels' circumferential speed as
  in the drawbar-pull test.  A grade is not climbed when, after ``GRADE_SETTLE_S``, the mean
  driven-wheel slip reaches ``stop_slip`` or the vehicle comes to a standstill; the run ends
  there (the steeper grades are not tried).
* every manoeuvre: the road grade and camber of ``road`` (eq. 4.53-4.54; the gradeability
  test sets the grade of each stage itself).
* ``step_steer`` (fig. 4.18): mean road-wheel angle ramped from 0 to ``steer_deg`` in
  ``ramp_time_s`` from ``start_time_s``, then held; PID on the vehicle speed.
* ``lane_change`` (fig. 4.19): four triangles of ``triangle_time_s`` each from
  ``start_time_s``: +A, -A, -A, +A (a double lane change at constant steering-wheel rate).
* ``ramp_steer`` (6.2.2): steer increased at ``steer_rate_deg_per_s`` from ``start_time_s``,
  held at ``final_steer_deg`` if given.
* ``steady_state`` (4.4.2.1): one stage per speed of ``speeds_kmh``, each ``duration_s``
  long, with the step-steer input (1 s ramp starting at 1 s) to ``steer_deg``; the gear is the
  configured one, or per speed the highest gear that keeps the engine at or above
  ``MIN_CRUISE_RPM``.
* every manoeuvre except ``custom``: the driver modulates the clutch against engine stall
  between the idle speed and ``BITE_RPM`` (:mod:`awdcli.sim.driver`).
* ``custom``: the tables as given; missing tables hold throttle 0, brake 0, clutch engaged,
  steer 0, towing force 0; without a gear table the gear is 1 from rest or chosen as for
  steady state; from rest without a clutch table the launch ramp is used.

The speed-held manoeuvres start at their target speed (chassis at static equilibrium, wheels
rolling, clutch engaged in the held gear) with the controller integral preset to the
estimated cruise throttle (bumpless start).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from awdcli.errors import InputError
from awdcli.sim.driver import SPEED_OPEN, SPEED_VEHICLE, SPEED_WHEEL, DriverParams
from awdcli.sim.stage import STOP_SLIP, Stage
from awdcli.sim.tables import as_table, breakpoints
from awdcli.vehicle.steering import largest_wheel_angle

DEG = math.pi / 180.0
KMH = 1.0 / 3.6
RPM = 2.0 * math.pi / 60.0

ENGAGE_S = 0.3
THROTTLE_RAMP_S = 0.5
UPSHIFT_MARGIN = 0.01
MIN_CRUISE_RPM = 1500.0
#: Engine speed above which the driver no longer limits the clutch command [rpm].
BITE_RPM = 2000.0
#: Transfer-box range of the drawbar-pull test ("the lowest gear", 6.2.1).
DRAWBAR_RANGE = "low"
DERIVATIVE_FILTER_S = 0.05
#: Time on each grade of the gradeability test before its stop condition is armed [s].
GRADE_SETTLE_S = 0.5
@dataclass
class VehicleFacts:
    """What the driver needs to know about the vehicle (SI)."""

    governed_speed_radps: float
    idle_speed_radps: float
    gear_ratios: tuple[float, ...]  # first to top
    transfer_ratio: float
    transfer_low_ratio: float
    axle_ratio: float
    rolling_radius_m: float
    shift_time_s: float

    def engine_speed(self, v_mps: float, gear: int, low_range: bool = False) -> float:
        """Engine speed [rad/s] at road speed ``v_mps`` [m/s] in ``gear`` without slip."""
        if gear <= 0:
            return 0.0
        tr = self.transfer_low_ratio if low_range else self.transfer_ratio
        return v_mps / self.rolling_radius_m * self.axle_ratio * tr * self.gear_ratios[gear - 1]


def vehicle_facts(vehicle) -> VehicleFacts:
    """Extract :class:`VehicleFacts` from a vehicle configuration."""
    dt = vehicle.drivetrain if hasattr(vehicle, "drivetrain") else vehicle
    engine = dt.engine
    gb = dt.gearbox
    tc = dt.transfer_case
    ax = dt.axle_differentials
    return VehicleFacts(
        governed_speed_radps=float(engine.governed_speed_radps),
        idle_speed_radps=float(engine.idle_speed_radps),
        gear_ratios=tuple(float(r) for r in gb.ratios),
        transfer_ratio=float(tc.ratio),
        transfer_low_ratio=float(tc.low_ratio),
        axle_ratio=float(ax.rear_ratio),
        rolling_radius_m=float(vehicle.tyre.dynamic_radius_m),
        shift_time_s=float(gb.shift_time_s),
    )


def cruise_gear(v_mps: float, facts: VehicleFacts, min_rpm: float = MIN_CRUISE_RPM) -> int:
    """Highest gear keeping the engine at or above ``min_rpm`` (and below the governed speed).

    Parameters
    ----------
    v_mps : float
        Road speed [m/s].
    facts : VehicleFacts
    min_rpm : float
        Lowest engine speed accepted for cruising [rpm].

    Raises
    ------
    InputError
        When the speed exceeds the governed speed in top gear.
    """
    n = len(facts.gear_ratios)
    if v_mps <= 0:
        return 1
    for g in range(n, 0, -1):
        w = facts.engine_speed(v_mps, g)
        if w >= min_rpm * RPM and w < facts.governed_speed_radps:
            return g
    if facts.engine_speed(v_mps, n) >= facts.governed_speed_radps:
        raise InputError(
            f"speed {v_mps / KMH:.4g} km/h exceeds what the engine reaches in top gear", field="manoeuvre.speed_kmh"
        )
    return 1


def check_gear_speed(v_mps: float, gear: int, facts: VehicleFacts, field_name: str,
                     low_range: bool = False) -> None:
    """Reject a held gear in which the target speed is beyond the governed engine speed."""
    w = facts.engine_speed(v_mps, gear, low_range)
    if w >= facts.governed_speed_radps:
        raise InputError(
            f"{v_mps / KMH:.4g} km/h in gear {gear} needs {w / RPM:.0f} rpm, above the governed "
            f"speed {facts.governed_speed_radps / RPM:.0f} rpm",
            field=field_name,
        )


def _const(value: float) -> tuple[np.ndarray, np.ndarray]:
    return np.zeros(1), np.array([float(value)])


def _driver(
    *,
    steer=None,
    tow=None,
    throttle=None,
    brake=None,
    clutch=None,
    gear=None,
    speed=None,
    speed_mode=SPEED_OPEN,
    pid=None,
    brake_control=False,
    auto_upshift=False,
    upshift_speed_radps=1e9,
    max_gear=5,
    shift_time_s=0.5,
    engage_time_s=ENGAGE_S,
    throttle_ramp_s=THROTTLE_RAMP_S,
    anti_stall=True,
    stall_speed_radps=750.0 * RPM,
    bite_speed_radps=BITE_RPM * RPM,
) -> DriverParams:
    steer = steer or _const(0.0)
    tow = tow or _const(0.0)
    throttle = throttle or _const(0.0)
    brake = brake or _const(0.0)
    clutch = clutch or _const(1.0)
    use_gear = gear is not None
    gear = gear or _const(1.0)
    speed = speed or _const(0.0)
    kp, ki, kd = (0.0, 0.0, 0.0) if pid is None else (float(pid.kp), float(pid.ki), float(pid.kd))
    f = lambda tv: (np.ascontiguousarray(tv[0], dtype=np.float64), np.ascontiguousarray(tv[1], dtype=np.float64))  # noqa: E731
    st, sv = f(steer)
    tt, tv = f(tow)
    ht, hv = f(throttle)
    bt, bv = f(brake)
    ct, cv = f(clutch)
    gt, gv = f(gear)
    pt, pv = f(speed)
    return DriverParams(
        st, sv, tt, tv, ht, hv, bt, bv, ct, cv, gt, gv, pt, pv,
        bool(use_gear), int(speed_mode), kp, ki, kd, float(DERIVATIVE_FILTER_S), bool(brake_control),
        bool(auto_upshift), float(upshift_speed_radps), int(max_gear), float(shift_time_s),
        float(engage_time_s), float(throttle_ramp_s), bool(anti_stall), float(stall_speed_radps),
        float(bite_speed_radps),
    )


def _step_table(start: float, ramp: float, value_rad: float):
    return as_table([(0.0, 0.0), (start, 0.0), (start + ramp, value_rad)])


def _stage_breaks(p: DriverParams, extra=()) -> np.ndarray:
    b = breakpoints(
        (p.steer_t, p.steer_v), (p.tow_t, p.tow_v), (p.throttle_t, p.throttle_v), (p.brake_t, p.brake_v),
        (p.clutch_t, p.clutch_v), (p.gear_t, p.gear_v), (p.speed_t, p.speed_v),
    )
    if len(extra):
        b = np.unique(np.concatenate([b, np.asarray(extra, dtype=float)]))
    return b


def plan_manoeuvre(m, vehicle) -> list[Stage]:
    """Compile a manoeuvre configuration into simulation stages (see :func:`_plan`)."""
    facts = vehicle_facts(vehicle)
    stages = _plan(m, vehicle)
    road = getattr(m, "road", None)
    for st in stages:
        st.driver = st.driver._replace(stall_speed_radps=facts.idle_speed_radps)
        if road is not None:
            if m.type != "gradeability":
                st.grade_rad = float(road.grade_rad)
            st.camber_rad = float(road.camber_rad)
    return stages


def _plan(m, vehicle) -> list[Stage]:
    """Compile a manoeuvre configuration into simulation stages.

    Parameters
    ----------
    m : manoeuvre configuration (``awdcli.config`` manoeuvre schema, discriminated on
        ``type``)
    vehicle : VehicleConfig

    Returns
    -------
    list of Stage

    Raises
    ------
    InputError
        For parameters the vehicle cannot drive (gear that does not exist, target speed above
        the governed engine speed in the held gear, steer beyond the lock).
    """
    facts = vehicle_facts(vehicle)
    n_gears = len(facts.gear_ratios)
    lock = float(vehicle.steering.max_road_wheel_angle_rad)
    wheel = float(largest_wheel_angle(m.max_steer_deg() * DEG, vehicle.dimensions.track_front_m,
                                      vehicle.dimensions.wheelbase_m, vehicle.steering.ackermann_proportion))
    if wheel > lock * (1 + 1e-12):
        raise InputError(
            f"steer {m.max_steer_deg():g} deg turns the inner road wheel {wheel / DEG:.3g} deg, beyond the lock "
            f"of {lock / DEG:g} deg", field="manoeuvre.steer_deg"
        )
    for g in m.gears():
        if not 1 <= int(g) <= n_gears:
            raise InputError(f"gear {g} does not exist (1..{n_gears})", field="manoeuvre.gear")
    kind = m.type
    if kind == "acceleration":
        v0 = float(m.initial_speed_kmh) * KMH
        up = m.upshift_speed_rpm * RPM if m.upshift_speed_rpm else facts.governed_speed_radps * (1 - UPSHIFT_MARGIN)
        gear = int(m.start_gear)
        if v0 > 0:
            check_gear_speed(v0, gear, facts, "manoeuvre.initial_speed_kmh")
        p = _driver(
            throttle=_const(m.throttle),
            auto_upshift=True,
            upshift_speed_radps=up,
            max_gear=int(m.max_gear),
            shift_time_s=facts.shift_time_s,
        )
        stage = Stage(p, float(m.duration_s), v0, gear, launch=v0 <= 0)
        stage.breaks = _stage_breaks(p)
        return [stage]
    if kind == "drawbar_pull":
        v = float(m.speed_mps)
        rng = str(getattr(m, "transfer_range", DRAWBAR_RANGE) or DRAWBAR_RANGE)
        check_gear_speed(v, int(m.gear), facts, "manoeuvre.speed_kmh", low_range=rng == "low")
        t0 = float(m.settle_time_s)
        hold = float(m.hold_s)
        T = float(m.duration_s) + hold
        p = _driver(
            speed=_const(v),
            speed_mode=SPEED_WHEEL,
            pid=m.speed_control,
            gear=None,
            shift_time_s=facts.shift_time_s,
        )
        p = p._replace(load_vehicle=True, load_t0_s=t0, load_f0_N=float(m.initial_towing_force_N),
                       load_rate_N_per_s=float(m.towing_force_rate_N_per_s),
                       load_inertia_fraction=float(m.inertia_limit),
                       load_mass_kg=float(vehicle.mass.gross_mass_kg),
                       crawl_speed_mps=float(m.crawl_speed_mps), hold_s=hold,
                       hold_fraction=0.0 if m.hold_fraction is None else float(m.hold_fraction))
        st = Stage(p, T, v, int(m.gear), launch=False, stop_mode=STOP_SLIP, stop_slip=float(m.stop_slip),
                   stop_after_s=t0, target_speed_mps=v, transfer_range=rng)
        st.breaks = _stage_breaks(p)
        return [st]
    if kind == "gradeability":
        v = float(m.speed_mps)
        rng = str(m.transfer_range)
        check_gear_speed(v, int(m.gear), facts, "manoeuvre.speed_kmh", low_range=rng == "low")
        stages = []
        for g_pct in m.grades_pct():
            p = _driver(speed=_const(v), speed_mode=SPEED_WHEEL, pid=m.speed_control,
                        shift_time_s=facts.shift_time_s)
            st = Stage(p, float(m.duration_s), v, int(m.gear), launch=False, stop_mode=STOP_SLIP,
                       stop_slip=float(m.stop_slip), stop_after_s=GRADE_SETTLE_S, target_speed_mps=v,
                       label=f"{g_pct:g} %", transfer_range=rng, grade_rad=math.atan(g_pct / 100.0),
                       last_if_stopped=True)
            st.breaks = _stage_breaks(p)
            stages.append(st)
        return stages
    if kind in ("step_steer", "lane_change", "ramp_steer"):
        v = float(m.speed_mps)
        check_gear_speed(v, int(m.gear), facts, "manoeuvre.speed_kmh")
        if kind == "step_steer":
            steer = _step_table(float(m.start_time_s), float(m.ramp_time_s), float(m.steer_deg) * DEG)
        elif kind == "lane_change":
            a = float(m.steer_amplitude_deg) * DEG
            t0 = float(m.start_time_s)
            h = float(m.triangle_time_s)
            pts = [(0.0, 0.0), (t0, 0.0)]
            for k, sign in enumerate((1.0, -1.0, -1.0, 1.0)):
                pts.append((t0 + (k + 0.5) * h, sign * a))
                pts.append((t0 + (k + 1.0) * h, 0.0))
            steer = as_table(pts)
        else:
            t0 = float(m.start_time_s)
            rate = float(m.steer_rate_deg_per_s) * DEG
            T = float(m.duration_s)
            if m.final_steer_deg is not None and rate != 0.0:
                final = float(m.final_steer_deg) * DEG
                if final * rate < 0:
                    raise InputError("final_steer_deg has the opposite sign of steer_rate_deg_per_s",
                                     field="manoeuvre.final_steer_deg")
                t1 = t0 + final / rate
                pts = [(0.0, 0.0), (t0, 0.0), (t1, final)]
            else:
                pts = [(0.0, 0.0), (t0, 0.0), (max(T, t0 + 1e-6), rate * max(T - t0, 1e-6))]
            steer = as_table(pts)
        p = _driver(
            steer=steer, speed=_const(v), speed_mode=SPEED_VEHICLE, pid=m.speed_control, brake_control=True,
            shift_time_s=facts.shift_time_s,
        )
        st = Stage(p, float(m.duration_s), v, int(m.gear), launch=False, target_speed_mps=v)
        st.breaks = _stage_breaks(p)
        return [st]
    if kind == "steady_state":
        stages = []
        for s_kmh in m.speeds_kmh:
            v = float(s_kmh) * KMH
            gear = int(m.gear) if m.gear is not None else cruise_gear(v, facts)
            check_gear_speed(v, gear, facts, "manoeuvre.speeds_kmh")
            steer = _step_table(1.0, 1.0, float(m.steer_deg) * DEG)
            p = _driver(steer=steer, speed=_const(v), speed_mode=SPEED_VEHICLE, pid=m.speed_control,
                        brake_control=True, shift_time_s=facts.shift_time_s)
            st = Stage(p, float(m.duration_s), v, gear, launch=False, target_speed_mps=v, label=f"{s_kmh:g} km/h")
            st.breaks = _stage_breaks(p)
            stages.append(st)
        return stages
    if kind == "custom":
        v0 = float(m.initial_speed_kmh) * KMH

        def tab(t, scale=1.0):
            return None if t is None else as_table(zip(t.time_s, t.value), scale)

        gear_tab = tab(m.gear)
        if gear_tab is None:
            gear0 = 1 if v0 <= 0 else cruise_gear(v0, facts)
        else:
            gear0 = int(gear_tab[1][0])
        if v0 > 0:
            check_gear_speed(v0, gear0, facts, "manoeuvre.initial_speed_kmh")
        launch = v0 <= 0 and m.clutch is None
        p = _driver(
            steer=tab(m.steer_deg, DEG), tow=tab(m.towing_force_N), throttle=tab(m.throttle), brake=tab(m.brake),
            clutch=tab(m.clutch), gear=gear_tab, shift_time_s=facts.shift_time_s,
            throttle_ramp_s=0.0, anti_stall=False,
        )
        st = Stage(p, float(m.duration_s), v0, gear0, launch=launch)
        st.breaks = _stage_breaks(p)
        return [st]
    raise InputError(f"unknown manoeuvre type {kind!r}", field="manoeuvre.type")
