"""The driver: open-loop input tables, PID speed control and the gear-shift sequence.

A manoeuvre is compiled into one :class:`DriverParams` tuple (tables of break points and
controller settings, SI units).  The simulator calls :func:`driver_commands` inside its
right-hand side and :func:`driver_update` between integration steps (or at events):

* Continuous driver states (``N_DRIVER_STATE``, integrated with the vehicle):
  ``XD_INTEGRAL`` the PID integral of the speed error [m] and ``XD_FILTER`` the first-order
  filtered measured speed [m/s] from which the derivative term is taken (derivative on the
  measurement, no set-point kick); ``XD_LOAD`` the load vehicle's braking capacity [N] and
  ``XD_LOAD_FILTER`` the first-order filtered vehicle speed [m/s] from which the load
  controller reads the deceleration.
* Discrete driver states (``N_DRIVER_DISC``, changed only by :func:`driver_update` and
  :func:`load_update`):
  ``DD_GEAR`` the engaged gear (0 neutral, 1..5), ``DD_PHASE`` the shift phase
  (``PHASE_DRIVE``, ``PHASE_SHIFT`` clutch disengaged and throttle released while the gear is
  changed, ``PHASE_ENGAGE`` clutch re-engaged along a ramp), ``DD_PHASE_T0`` the start of the
  current phase [s], ``DD_NEXT_GEAR`` the gear being selected, ``DD_THROTTLE_T0`` the start of
  the last throttle re-application ramp [s], ``DD_ENGAGE_LEN`` the length of the current
  clutch engagement ramp [s] (the launch from rest may be slower than a shift), and the
  load vehicle's hold states (below).

Thesis 4.2.8 / 4.4.1: at full throttle the gearbox is shifted up when the engine reaches its
maximum (governed) speed; during the shift the throttle is released and the clutch is
disengaged, then the clutch is re-engaged and the throttle re-applied (the saw-tooth engine
speed of fig. 4.11.d).  Thesis 4.2.8 and 6.2.1: constant-speed manoeuvres use a PID
controller acting on the throttle pedal.

Speed control modes (``speed_mode``): ``SPEED_OPEN`` throttle from its table;
``SPEED_VEHICLE`` PID on the vehicle's forward speed; ``SPEED_WHEEL`` PID on the mean
circumferential speed of the driven wheels (``omega * r``), used by the drawbar-pull test so
that the vehicle slows down as the towing force grows and the wheels approach full slip.
A negative controller output is applied as brake when ``brake_control`` is set.

Load vehicle (``load_vehicle``, the drawbar-pull test of 6.2.1, fig. 6.8): behind the test
vehicle a load vehicle brakes with a capacity ``C`` (state ``XD_LOAD``) that is zero until
``load_t0_s``, then starts at ``load_f0_N`` and grows slowly.  A brake can hold the test
vehicle back but never drag it backwards: the towing force is the capacity while the test
vehicle moves at or above ``crawl_speed_mps`` and falls linearly to zero at standstill below
it (a regularised Coulomb brake), ``F_tow = C clip(V / V_crawl, 0, 1)``.  The capacity grows
at ``load_rate_N_per_s`` while the test vehicle keeps its speed, and slower while it
decelerates, like an operator who waits for the test vehicle to settle::

    dC/dt = rate * clip(1 - m max(-a, 0) / (k C + F_0), 0, 1)

with ``m`` the test vehicle's gross mass (``load_mass_kg``), ``a`` its acceleration filtered
over ``LOAD_FILTER_S`` (state ``XD_LOAD_FILTER``), ``k = load_inertia_fraction`` and
``F_0 = LOAD_INERTIA_FLOOR_N``: the load stops growing where the inertia force ``m |a|``
reaches ``k C`` (1 % by default, half the 2 % of a quasi-steady drawbar-pull sample), so the
pull-slip curve stays quasi-steady up to full slip, where the curve flattens and a constant
ramp would make the vehicle decelerate ever faster.  When the driven wheels reach full slip
the programme either ends or, with ``hold_s > 0``, holds the load for ``hold_s``
(:func:`load_update`): at the capacity reached at full slip (``hold_fraction <= 0``; the
vehicle stays at full slip, pulled down to the crawl) or at ``hold_fraction`` times the
drawbar pull at full slip (read as the maximum of the pull-slip curve).  The discrete states
``DD_LOAD_PHASE`` (``LOAD_RAMP``/``LOAD_HOLD``), ``DD_HOLD_T0`` [s] and ``DD_HOLD_F`` [N]
carry the hold.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from awdcli.kernels import kernel
from awdcli.sim.tables import table_hold, table_linear

SPEED_OPEN = 0
SPEED_VEHICLE = 1
SPEED_WHEEL = 2

PHASE_DRIVE = 0
PHASE_SHIFT = 1
PHASE_ENGAGE = 2

XD_INTEGRAL = 0
XD_FILTER = 1
XD_LOAD = 2
XD_LOAD_FILTER = 3
N_DRIVER_STATE = 4

DD_GEAR = 0
DD_PHASE = 1
DD_PHASE_T0 = 2
DD_NEXT_GEAR = 3
DD_THROTTLE_T0 = 4
DD_ENGAGE_LEN = 5
DD_LOAD_PHASE = 6
DD_HOLD_T0 = 7
DD_HOLD_F = 8
N_DRIVER_DISC = 9

LOAD_RAMP = 0
LOAD_HOLD = 1

#: Results of :func:`load_update`.
LOAD_RUN = 0
LOAD_HOLD_STARTED = 1
LOAD_DONE = 2

CMD_THROTTLE = 0
CMD_BRAKE = 1
CMD_CLUTCH = 2
CMD_GEAR = 3
CMD_STEER = 4
CMD_TOW = 5
CMD_TARGET_SPEED = 6
CMD_SPEED_MEAS = 7
CMD_LOAD_CAPACITY = 8
N_CMD = 9

#: Tolerance on the up-shift speed [rad/s] (an event located at the shift point may land a
#: rounding error below it).
UPSHIFT_TOL_RADPS = 1e-6

#: Time constant of the load controller's speed filter [s].
LOAD_FILTER_S = 0.25
#: Inertia force [N] the load controller tolerates at zero capacity (so that the small speed
#: transients of the settle phase do not stop the load from growing).  It is small against
#: the quasi-steady tolerance of the drawbar pull (2 %, ``metrics.traction``): the limit
#: ``k C + F_0`` stays below 2 % of the capacity for every capacity above
#: ``F_0 / (0.02 - k)`` = 1 kN with ``k`` = 1 %.  (A floor of 50 N moved that bound to 5 kN:
#: a vehicle that pulls less, FWD on loam with 3.7 kN, never had a quasi-steady sample.)
LOAD_INERTIA_FLOOR_N = 10.0

#: Start time of "no ramp running" [s].
NO_RAMP_T0 = -1.0e9


class DriverParams(NamedTuple):
    """Driver inputs and controller settings (SI).

    Tables are pairs of break-point arrays: times [s] and values.  ``steer`` values are the
    mean road-wheel angle [rad], ``tow`` the towing force at the hitch [N] (positive pulls
    backwards), ``throttle``/``brake``/``clutch`` fractions 0..1 (clutch 1 = engaged),
    ``gear`` gear numbers (held), ``speed`` the target speed [m/s].  With ``load_vehicle``
    the towing force comes from the load vehicle (module docstring) and the ``tow`` table is
    not used.
    """

    steer_t: np.ndarray
    steer_v: np.ndarray
    tow_t: np.ndarray
    tow_v: np.ndarray
    throttle_t: np.ndarray
    throttle_v: np.ndarray
    brake_t: np.ndarray
    brake_v: np.ndarray
    clutch_t: np.ndarray
    clutch_v: np.ndarray
    gear_t: np.ndarray
    gear_v: np.ndarray
    speed_t: np.ndarray
    speed_v: np.ndarray
    use_gear_table: bool
    speed_mode: int
    kp: float  # [1/(m/s)]
    ki: float  # [1/m]
    kd: float  # [s/m]
    tau_d: float  # derivative filter time constant [s]
    brake_control: bool
    auto_upshift: bool
    upshift_speed_radps: float  # engine speed that triggers an up-shift [rad/s]
    max_gear: int
    shift_time_s: float  # clutch disengaged, throttle released [s]
    engage_time_s: float  # clutch re-engagement ramp [s]
    throttle_ramp_s: float  # throttle re-application ramp [s]
    anti_stall: bool  # the driver slips the clutch rather than stall the engine
    stall_speed_radps: float  # clutch fully open at or below this engine speed [rad/s]
    bite_speed_radps: float  # clutch command no longer limited above this engine speed [rad/s]
    load_vehicle: bool = False  # the towing force is a load vehicle's brake (module docstring)
    load_t0_s: float = 0.0  # the load is applied from this time [s]
    load_f0_N: float = 0.0  # braking capacity when the load is applied [N]
    load_rate_N_per_s: float = 100.0  # growth rate of the capacity while the vehicle keeps its speed [N/s]
    load_inertia_fraction: float = 0.01  # the capacity stops growing at m |a| = this fraction of it [-]
    load_mass_kg: float = 1.0  # gross mass of the test vehicle [kg]
    crawl_speed_mps: float = 0.1  # the load's brake force fades to zero below this speed [m/s]
    hold_s: float = 0.0  # hold the load this long at full slip (0: the test ends there) [s]
    hold_fraction: float = 0.0  # held load / drawbar pull at full slip (<= 0: hold the capacity) [-]


@kernel
def _clip(x: float, lo: float, hi: float) -> float:
    if x < lo:
        return lo
    if x > hi:
        return hi
    return x


@kernel
def pid_output(err: float, integral: float, v_meas: float, v_filter: float, p: DriverParams) -> float:
    """Raw PID output (before saturation) [-].

    ``u = kp e + ki I - kd dv/dt`` with ``dv/dt`` of the measurement estimated by the
    first-order filter ``(v - v_f) / tau_d``.
    """
    deriv = (v_meas - v_filter) / p.tau_d
    return p.kp * err + p.ki * integral - p.kd * deriv


@kernel
def driver_commands(t, xd, dd, v_vehicle, v_wheel, engine_speed_radps, p, cmd, dxd):
    """Driver commands at time ``t`` and the driver state derivatives.

    Parameters
    ----------
    t : float
        Time [s].
    xd : ndarray (N_DRIVER_STATE,)
        Continuous driver states (PID integral [m], filtered speed [m/s]).
    dd : ndarray (N_DRIVER_DISC,)
        Discrete driver states (gear, phase, phase start [s], next gear, ramp start [s]).
    v_vehicle : float
        Vehicle forward speed [m/s].
    v_wheel : float
        Mean circumferential speed of the driven wheels [m/s].
    engine_speed_radps : float
        Engine speed [rad/s] (clutch modulation).
    p : DriverParams
        Driver programme.
    cmd : ndarray (N_CMD,)
        Filled: throttle [-], brake [-], clutch command [-], gear [-], mean steer [rad],
        towing force [N], target speed [m/s], controlled speed measurement [m/s].
    dxd : ndarray (N_DRIVER_STATE,)
        Filled: derivatives of the continuous driver states.
    """
    phase = int(dd[DD_PHASE])
    # open-loop tables
    throttle = table_linear(t, p.throttle_t, p.throttle_v)
    brake = table_linear(t, p.brake_t, p.brake_v)
    clutch = table_linear(t, p.clutch_t, p.clutch_v)
    if p.use_gear_table:
        gear = table_hold(t, p.gear_t, p.gear_v)
    else:
        gear = dd[DD_GEAR]
    target = table_linear(t, p.speed_t, p.speed_v)
    v_meas = v_vehicle
    if p.speed_mode == SPEED_WHEEL:
        v_meas = v_wheel
    dxd[XD_FILTER] = (v_meas - xd[XD_FILTER]) / p.tau_d
    dxd[XD_INTEGRAL] = 0.0
    if p.speed_mode != SPEED_OPEN:
        err = target - v_meas
        u = pid_output(err, xd[XD_INTEGRAL], v_meas, xd[XD_FILTER], p)
        lo = -1.0 if p.brake_control else 0.0
        # conditional integration (anti-windup): stop integrating into saturation
        if not ((u >= 1.0 and err > 0.0) or (u <= lo and err < 0.0)) and phase != PHASE_SHIFT:
            dxd[XD_INTEGRAL] = err
        throttle = _clip(u, 0.0, 1.0)
        if p.brake_control and u < 0.0:
            brake = max(brake, _clip(-u, 0.0, 1.0))
    # shift sequence: clutch out and throttle off, then clutch ramp, then throttle ramp
    if phase == PHASE_SHIFT:
        throttle = 0.0
        clutch = 0.0
    elif phase == PHASE_ENGAGE:
        ramp = _clip((t - dd[DD_PHASE_T0]) / dd[DD_ENGAGE_LEN], 0.0, 1.0)
        clutch = min(clutch, ramp)
    if p.anti_stall:
        span = p.bite_speed_radps - p.stall_speed_radps
        clutch = min(clutch, _clip((engine_speed_radps - p.stall_speed_radps) / span, 0.0, 1.0))
    if p.throttle_ramp_s > 0.0:
        throttle *= _clip((t - dd[DD_THROTTLE_T0]) / p.throttle_ramp_s, 0.0, 1.0)
    cmd[CMD_THROTTLE] = throttle
    cmd[CMD_BRAKE] = _clip(brake, 0.0, 1.0)
    cmd[CMD_CLUTCH] = _clip(clutch, 0.0, 1.0)
    cmd[CMD_GEAR] = gear
    cmd[CMD_STEER] = table_linear(t, p.steer_t, p.steer_v)
    cap = load_capacity(t, xd, dd, p)
    cmd[CMD_TOW] = towing_force(t, xd, dd, v_vehicle, p)
    cmd[CMD_LOAD_CAPACITY] = cap
    dxd[XD_LOAD_FILTER] = (v_vehicle - xd[XD_LOAD_FILTER]) / LOAD_FILTER_S
    dxd[XD_LOAD] = load_growth(t, xd, dd, v_vehicle, p)
    cmd[CMD_TARGET_SPEED] = target
    cmd[CMD_SPEED_MEAS] = v_meas


@kernel
def load_capacity(t, xd, dd, p):
    """The load vehicle's braking capacity [N] at time ``t`` (0 without a load vehicle)."""
    if not p.load_vehicle or t < p.load_t0_s:
        return 0.0
    if int(dd[DD_LOAD_PHASE]) == LOAD_HOLD:
        return dd[DD_HOLD_F]
    return max(xd[XD_LOAD], 0.0)


@kernel
def load_growth(t, xd, dd, v_vehicle, p):
    """Growth rate of the braking capacity [N/s] (module docstring); 0 before the load is
    applied, during a hold and without a load vehicle."""
    if not p.load_vehicle or t < p.load_t0_s or int(dd[DD_LOAD_PHASE]) == LOAD_HOLD:
        return 0.0
    decel = max(-(v_vehicle - xd[XD_LOAD_FILTER]) / LOAD_FILTER_S, 0.0)
    allowed = p.load_inertia_fraction * max(xd[XD_LOAD], 0.0) + LOAD_INERTIA_FLOOR_N
    return p.load_rate_N_per_s * _clip(1.0 - p.load_mass_kg * decel / allowed, 0.0, 1.0)


@kernel
def towing_force(t, xd, dd, v_vehicle, p):
    """Towing force at the hitch [N] (positive pulls backwards).

    Without a load vehicle the ``tow`` table; with one the braking capacity limited to what
    holds the vehicle at a crawl, ``C clip(V / V_crawl, 0, 1)`` (module docstring): never
    negative, and zero at standstill, so the load cannot drive the vehicle backwards.
    """
    if not p.load_vehicle:
        return table_linear(t, p.tow_t, p.tow_v)
    return load_capacity(t, xd, dd, p) * _clip(v_vehicle / p.crawl_speed_mps, 0.0, 1.0)


@kernel
def load_update(t, dd, full_slip, pull_N, capacity_N, p):
    """Advance the load vehicle's programme at time ``t`` (called between steps).

    Parameters
    ----------
    t : float
        Time [s].
    dd : ndarray (N_DRIVER_DISC,)
        Discrete driver states (the hold states are changed in place).
    full_slip : bool
        The manoeuvre's stop condition holds (full slip of the driven wheels).
    pull_N : float
        Drawbar pull at ``t`` [N] (the held load of ``hold_fraction``).
    capacity_N : float
        Braking capacity at ``t`` [N] (the held load without ``hold_fraction``).
    p : DriverParams

    Returns
    -------
    int
        ``LOAD_RUN`` (go on), ``LOAD_HOLD_STARTED`` (the hold began: the towing force may
        have changed) or ``LOAD_DONE`` (the test is over: full slip without a hold, or the
        hold has lasted ``hold_s``).
    """
    if not p.load_vehicle or p.hold_s <= 0.0:
        return LOAD_DONE if full_slip else LOAD_RUN
    if int(dd[DD_LOAD_PHASE]) == LOAD_HOLD:
        if t >= dd[DD_HOLD_T0] + p.hold_s - 1e-9:
            return LOAD_DONE
        return LOAD_RUN
    if not full_slip:
        return LOAD_RUN
    dd[DD_LOAD_PHASE] = LOAD_HOLD
    dd[DD_HOLD_T0] = t
    if p.hold_fraction > 0.0:
        dd[DD_HOLD_F] = p.hold_fraction * max(pull_N, 0.0)
    else:
        dd[DD_HOLD_F] = capacity_N
    return LOAD_HOLD_STARTED


@kernel
def driver_event(t, dd, engine_speed_radps, p):
    """Continuous function whose zero crossing asks for :func:`driver_update`.

    In ``PHASE_DRIVE`` with automatic up-shifts: ``engine speed - up-shift speed`` [rad/s]
    (crosses zero upwards at the shift point); otherwise ``-1`` (the end of a shift phase is a
    known time, which the integrator handles as a segment boundary, see
    :func:`driver_next_time`).
    """
    if (
        p.auto_upshift
        and int(dd[DD_PHASE]) == PHASE_DRIVE
        and int(dd[DD_GEAR]) < p.max_gear
    ):
        return engine_speed_radps - p.upshift_speed_radps
    return -1.0


@kernel
def driver_next_time(dd, p):
    """Time [s] at which the current shift phase or load hold ends (``inf`` when none runs)."""
    phase = int(dd[DD_PHASE])
    t_next = np.inf
    if phase == PHASE_SHIFT:
        t_next = dd[DD_PHASE_T0] + p.shift_time_s
    elif phase == PHASE_ENGAGE:
        t_next = dd[DD_PHASE_T0] + dd[DD_ENGAGE_LEN]
    if p.load_vehicle and int(dd[DD_LOAD_PHASE]) == LOAD_HOLD:
        t_next = min(t_next, dd[DD_HOLD_T0] + p.hold_s)
    return t_next


@kernel
def driver_update(t, dd, engine_speed_radps, p):
    """Advance the discrete driver state at time ``t``; True when something changed.

    ``PHASE_DRIVE`` -> ``PHASE_SHIFT`` when the engine reaches the up-shift speed (automatic
    up-shifts only, below the top gear); ``PHASE_SHIFT`` -> ``PHASE_ENGAGE`` after
    ``shift_time_s`` (the next gear is engaged then); ``PHASE_ENGAGE`` -> ``PHASE_DRIVE``
    after ``engage_time_s``.  The throttle ramp starts when the clutch starts to re-engage.
    """
    phase = int(dd[DD_PHASE])
    changed = False
    tol = 1e-9
    if phase == PHASE_DRIVE:
        if (
            p.auto_upshift
            and int(dd[DD_GEAR]) < p.max_gear
            and engine_speed_radps >= p.upshift_speed_radps - UPSHIFT_TOL_RADPS
        ):
            dd[DD_PHASE] = PHASE_SHIFT
            dd[DD_PHASE_T0] = t
            dd[DD_NEXT_GEAR] = dd[DD_GEAR] + 1.0
            changed = True
    elif phase == PHASE_SHIFT:
        if t >= dd[DD_PHASE_T0] + p.shift_time_s - tol:
            dd[DD_GEAR] = dd[DD_NEXT_GEAR]
            dd[DD_PHASE] = PHASE_ENGAGE
            dd[DD_PHASE_T0] = t
            dd[DD_THROTTLE_T0] = t
            dd[DD_ENGAGE_LEN] = p.engage_time_s
            changed = True
    elif phase == PHASE_ENGAGE:
        if t >= dd[DD_PHASE_T0] + dd[DD_ENGAGE_LEN] - tol:
            dd[DD_PHASE] = PHASE_DRIVE
            dd[DD_PHASE_T0] = t
            changed = True
    return changed


def initial_driver_state(
    p: DriverParams,
    gear: int,
    v0_mps: float,
    throttle0: float,
    launch: bool,
    t0: float = 0.0,
    launch_engage_s: float = 1.0,
) -> tuple[np.ndarray, np.ndarray]:
    """Initial continuous and discrete driver states.

    Parameters
    ----------
    p : DriverParams
        Driver programme.
    gear : int
        Gear engaged at the start [-].
    v0_mps : float
        Initial speed of the controlled measurement [m/s].
    throttle0 : float
        Initial throttle of the speed controller (integral pre-set, bumpless start) [-].
    launch : bool
        Start with the clutch engagement and throttle ramps (a standing start).
    t0 : float
        Start time [s].
    launch_engage_s : float
        Length of the clutch engagement ramp of a standing start [s].

    Returns
    -------
    (ndarray, ndarray)
        ``xd`` (N_DRIVER_STATE,) and ``dd`` (N_DRIVER_DISC,).
    """
    xd = np.zeros(N_DRIVER_STATE)
    xd[XD_FILTER] = v0_mps
    xd[XD_LOAD] = p.load_f0_N
    xd[XD_LOAD_FILTER] = v0_mps
    if p.speed_mode != SPEED_OPEN and p.ki > 0.0:
        xd[XD_INTEGRAL] = throttle0 / p.ki
    dd = np.zeros(N_DRIVER_DISC)
    dd[DD_GEAR] = float(gear)
    dd[DD_NEXT_GEAR] = float(gear)
    dd[DD_PHASE_T0] = t0
    dd[DD_ENGAGE_LEN] = launch_engage_s if launch else p.engage_time_s
    dd[DD_LOAD_PHASE] = LOAD_RAMP
    dd[DD_HOLD_T0] = NO_RAMP_T0
    if launch:
        dd[DD_PHASE] = PHASE_ENGAGE
        dd[DD_THROTTLE_T0] = t0
    else:
        dd[DD_PHASE] = PHASE_DRIVE
        dd[DD_THROTTLE_T0] = NO_RAMP_T0
    return xd, dd
