"""Driver programmes: time tables, PID speed control, the up-shift sequence, manoeuvre plans."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from awdcli.config import load_case, load_vehicle
from awdcli.config.schemas.manoeuvre import MANOEUVRE_TYPES
from awdcli.errors import InputError
from awdcli.sim import driver as D
from awdcli.manoeuvres.plan import DEG, KMH, RPM, UPSHIFT_MARGIN, plan_manoeuvre, vehicle_facts
from awdcli.sim.tables import as_table, table_hold, table_linear


@pytest.fixture(scope="module")
def vehicle():
    return load_vehicle("defender110")


def _plan(vehicle, **m):
    cfg = MANOEUVRE_TYPES[m["type"]](**m)
    return plan_manoeuvre(cfg, vehicle)


def test_table_linear_interpolates_holds_and_jumps():
    t, v = as_table([(0, 0), (1, 2), (1, 5), (3, 1)])
    assert table_linear(-1.0, t, v) == 0.0
    assert table_linear(0.5, t, v) == pytest.approx(1.0)
    assert table_linear(1.0, t, v) == 5.0  # a repeated time is a jump to the later value
    assert table_linear(2.0, t, v) == pytest.approx(3.0)
    assert table_linear(10.0, t, v) == 1.0


def test_table_hold_is_zero_order():
    t, v = as_table([(0, 1), (2, 2), (5, 3)])
    assert [table_hold(x, t, v) for x in (0.0, 1.99, 2.0, 4.9, 5.0, 9.0)] == [1, 1, 2, 2, 3, 3]


@settings(max_examples=30, deadline=None)
@given(st.lists(st.tuples(st.floats(0, 100), st.floats(-10, 10)), min_size=1, max_size=8), st.floats(-5, 120))
def test_table_linear_stays_within_its_values(points, t):
    points = sorted(points, key=lambda p: p[0])
    tt, vv = as_table(points)
    y = table_linear(t, tt, vv)
    assert min(vv) - 1e-9 <= y <= max(vv) + 1e-9


def _params(vehicle, **m):
    return _plan(vehicle, **m)[0].driver


def test_pid_output_and_anti_windup(vehicle):
    p = _params(vehicle, type="step_steer")  # kp 0.5, ki 0.1, brake control on
    xd = np.array([2.0, 16.0])  # integral 2 m -> 0.2 throttle
    dd = np.zeros(D.N_DRIVER_DISC)
    dd[D.DD_GEAR] = 4
    dd[D.DD_THROTTLE_T0] = D.NO_RAMP_T0
    cmd = np.zeros(D.N_CMD)
    dxd = np.zeros(D.N_DRIVER_STATE)
    v_target = 60 * KMH
    D.driver_commands(0.0, xd, dd, 16.0, 16.0, 500.0, p, cmd, dxd)
    # u = kp e + ki I (filter at the measurement: no derivative term)
    assert cmd[D.CMD_THROTTLE] == pytest.approx(0.5 * (v_target - 16.0) + 0.1 * 2.0)
    assert dxd[D.XD_INTEGRAL] == pytest.approx(v_target - 16.0)
    # far below the target: saturated, integration stops
    D.driver_commands(0.0, xd, dd, 5.0, 5.0, 500.0, p, cmd, dxd)
    assert cmd[D.CMD_THROTTLE] == 1.0
    assert dxd[D.XD_INTEGRAL] == 0.0
    # far above the target: throttle closed, brake applied, integral frozen
    xd[D.XD_FILTER] = 30.0
    D.driver_commands(0.0, xd, dd, 30.0, 30.0, 500.0, p, cmd, dxd)
    assert cmd[D.CMD_THROTTLE] == 0.0
    assert cmd[D.CMD_BRAKE] == 1.0
    assert dxd[D.XD_INTEGRAL] == 0.0


def test_upshift_sequence(vehicle):
    p = _params(vehicle, type="acceleration")
    facts = vehicle_facts(vehicle)
    assert p.upshift_speed_radps == pytest.approx(facts.governed_speed_radps * (1 - UPSHIFT_MARGIN))
    xd, dd = D.initial_driver_state(p, 1, 0.0, 0.0, launch=True, t0=0.0, launch_engage_s=1.0)
    cmd = np.zeros(D.N_CMD)
    dxd = np.zeros(D.N_DRIVER_STATE)
    # launch: clutch ramps over 1 s, throttle over its ramp
    D.driver_commands(0.25, xd, dd, 0.0, 0.0, 500.0, p, cmd, dxd)
    assert cmd[D.CMD_CLUTCH] == pytest.approx(0.25)
    assert cmd[D.CMD_THROTTLE] == pytest.approx(0.25 / p.throttle_ramp_s)
    # the driver slips the clutch rather than stall the engine
    D.driver_commands(0.25, xd, dd, 0.0, 0.0, p.stall_speed_radps, p, cmd, dxd)
    assert cmd[D.CMD_CLUTCH] == 0.0
    mid = 0.5 * (p.stall_speed_radps + p.bite_speed_radps)
    D.driver_commands(0.9, xd, dd, 0.0, 0.0, mid, p, cmd, dxd)
    assert cmd[D.CMD_CLUTCH] == pytest.approx(0.5)
    assert not D.driver_update(0.5, dd, 100.0, p)
    assert D.driver_update(1.0, dd, 100.0, p)  # engagement over
    assert dd[D.DD_PHASE] == D.PHASE_DRIVE
    # below the shift point nothing happens; at it the shift starts
    assert not D.driver_update(3.0, dd, p.upshift_speed_radps - 1.0, p)
    assert D.driver_event(3.0, dd, p.upshift_speed_radps - 1.0, p) == pytest.approx(-1.0)
    assert D.driver_update(3.0, dd, p.upshift_speed_radps, p)
    assert dd[D.DD_PHASE] == D.PHASE_SHIFT and dd[D.DD_NEXT_GEAR] == 2
    D.driver_commands(3.1, xd, dd, 10.0, 10.0, 500.0, p, cmd, dxd)
    assert cmd[D.CMD_THROTTLE] == 0.0 and cmd[D.CMD_CLUTCH] == 0.0  # clutch out, throttle off
    assert D.driver_next_time(dd, p) == pytest.approx(3.0 + p.shift_time_s)
    assert D.driver_update(3.0 + p.shift_time_s, dd, 300.0, p)
    assert dd[D.DD_GEAR] == 2 and dd[D.DD_PHASE] == D.PHASE_ENGAGE
    t_e = 3.0 + p.shift_time_s
    D.driver_commands(t_e + 0.5 * p.engage_time_s, xd, dd, 10.0, 10.0, 500.0, p, cmd, dxd)
    assert cmd[D.CMD_CLUTCH] == pytest.approx(0.5)
    assert D.driver_update(t_e + p.engage_time_s, dd, 300.0, p)
    assert dd[D.DD_PHASE] == D.PHASE_DRIVE
    # top gear: no further shift
    dd[D.DD_GEAR] = p.max_gear
    assert not D.driver_update(20.0, dd, 1e4, p)


def test_step_steer_plan(vehicle):
    (s,) = _plan(vehicle, type="step_steer")
    p = s.driver
    assert s.initial_speed_mps == pytest.approx(60 * KMH) and s.gear == 4
    assert table_linear(0.99, p.steer_t, p.steer_v) == 0.0
    assert table_linear(1.5, p.steer_t, p.steer_v) == pytest.approx(1.0 * DEG)
    assert table_linear(5.0, p.steer_t, p.steer_v) == pytest.approx(2.0 * DEG)
    assert p.speed_mode == D.SPEED_VEHICLE


def test_lane_change_plan_is_four_triangles(vehicle):
    (s,) = _plan(vehicle, type="lane_change", steer_amplitude_deg=3.0, start_time_s=2.0, triangle_time_s=2.0)
    p = s.driver
    f = lambda t: table_linear(t, p.steer_t, p.steer_v) / DEG  # noqa: E731
    assert [round(f(t), 9) for t in (2, 3, 4, 5, 6, 7, 8, 9, 10, 12)] == [0, 3, 0, -3, 0, -3, 0, 3, 0, 0]
    assert f(2.5) == pytest.approx(1.5)
    assert s.duration_s == 18.0 and s.initial_speed_mps == pytest.approx(60 * KMH)


def test_ramp_steer_plan_holds_final_angle(vehicle):
    (s,) = _plan(vehicle, type="ramp_steer", steer_rate_deg_per_s=1.0, final_steer_deg=5.0, start_time_s=2.0)
    p = s.driver
    assert table_linear(4.0, p.steer_t, p.steer_v) == pytest.approx(2.0 * DEG)
    assert table_linear(30.0, p.steer_t, p.steer_v) == pytest.approx(5.0 * DEG)


def test_drawbar_plan_ramps_the_towing_force(vehicle):
    (s,) = _plan(vehicle, type="drawbar_pull", towing_force_rate_N_per_s=500.0, settle_time_s=2.0)
    p = s.driver
    assert p.load_vehicle and p.load_rate_N_per_s == 500.0 and p.load_t0_s == 2.0
    assert p.load_mass_kg == pytest.approx(vehicle.mass.gross_mass_kg)
    xd, dd = D.initial_driver_state(p, 1, 4.0, 0.0, launch=False)
    assert D.load_capacity(1.9, xd, dd, p) == 0.0
    # steady speed: the capacity grows at the set rate; decelerating at m |a| = 1 % of the
    # capacity plus the floor: it stops growing
    assert D.load_growth(3.0, xd, dd, 4.0, p) == pytest.approx(500.0)
    xd[D.XD_LOAD] = 5000.0
    decel = (0.01 * 5000.0 + D.LOAD_INERTIA_FLOOR_N) / p.load_mass_kg
    assert D.load_growth(3.0, xd, dd, 4.0 - decel * D.LOAD_FILTER_S, p) == pytest.approx(0.0, abs=1e-9)
    assert D.load_growth(3.0, xd, dd, 4.0 - 0.5 * decel * D.LOAD_FILTER_S, p) == pytest.approx(250.0)
    assert D.load_growth(3.0, xd, dd, 4.0 + decel * D.LOAD_FILTER_S, p) == pytest.approx(500.0)
    assert p.speed_mode == D.SPEED_WHEEL and not p.brake_control
    assert s.transfer_range == "low" and s.gear == 1
    facts = vehicle_facts(vehicle)
    w = facts.engine_speed(15 * KMH, 1, low_range=True)
    assert w < facts.governed_speed_radps  # 15 km/h is drivable in low first
    assert w / RPM == pytest.approx(15 / 3.6 / 0.379 * 3.321 * 3.320 * 3.54 * 60 / (2 * math.pi), rel=1e-6)


@pytest.mark.parametrize("capacity_N", [1000.0, 2000.0, 3700.0, 5000.0, 15000.0])
def test_load_stops_growing_inside_the_quasi_steady_tolerance(vehicle, capacity_N):
    # Where the load controller lets the capacity grow no more, the vehicle's inertia force
    # must still be inside the 2 % tolerance of a quasi-steady drawbar-pull sample, for every
    # capacity from 1 kN (a FWD pulls 3.7 kN on loam): otherwise the test sweeps the slip
    # too fast for any sample to count.
    from awdcli.metrics.traction import QUASI_STEADY_TOLERANCE

    (s,) = _plan(vehicle, type="drawbar_pull")
    p = s.driver
    xd, dd = D.initial_driver_state(p, 1, 4.0, 0.0, launch=False)
    xd[D.XD_LOAD] = capacity_N
    t = p.load_t0_s + 1.0

    def growth(inertia_N):
        decel = inertia_N / p.load_mass_kg
        return D.load_growth(t, xd, dd, 4.0 - decel * D.LOAD_FILTER_S, p)

    lo, hi = 0.0, 10.0 * QUASI_STEADY_TOLERANCE * capacity_N  # bisect the inertia force of no growth
    assert growth(lo) > 0.0 and growth(hi) == 0.0
    for _ in range(60):
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if growth(mid) > 0.0 else (lo, mid)
    assert hi < QUASI_STEADY_TOLERANCE * capacity_N


def test_drawbar_default_duration_allows_a_slow_sweep(vehicle):
    # FWD on loam: the slip sweeps 0.1 -> 0.95 at m |a| = 1 % C + floor, about 300 s
    (s,) = _plan(vehicle, type="drawbar_pull")
    assert s.duration_s >= 400.0


def test_steady_state_plan_one_stage_per_speed(vehicle):
    stages = _plan(vehicle, type="steady_state", speeds_kmh=[20, 50], steer_deg=1.5)
    assert [round(s.initial_speed_mps * 3.6, 6) for s in stages] == [20, 50]
    facts = vehicle_facts(vehicle)
    for s in stages:
        w = facts.engine_speed(s.initial_speed_mps, s.gear)
        assert 1500 * RPM <= w < facts.governed_speed_radps


def test_custom_plan_tables(vehicle):
    (s,) = _plan(vehicle, type="custom", duration_s=5, throttle={"time_s": [0, 1], "value": [0, 0.5]},
                 gear={"time_s": [0, 3], "value": [1, 2]})
    p = s.driver
    assert p.use_gear_table and table_hold(3.5, p.gear_t, p.gear_v) == 2
    assert table_linear(0.5, p.throttle_t, p.throttle_v) == pytest.approx(0.25)
    assert s.launch  # from rest without a clutch table


@pytest.mark.parametrize(
    "man, field",
    [
        ({"type": "step_steer", "speed_kmh": 150.0, "gear": 1}, "manoeuvre.speed_kmh"),
        ({"type": "drawbar_pull", "speed_kmh": 40.0}, "manoeuvre.speed_kmh"),
    ],
)
def test_undrivable_manoeuvre_is_input_error(vehicle, man, field):
    with pytest.raises(InputError) as e:
        _plan(vehicle, **man)
    assert e.value.field == field


@pytest.mark.parametrize(
    "man",
    [
        {"type": "step_steer", "speed_kmh": -10.0},
        {"type": "step_steer", "steer_deg": 80.0},
        {"type": "lane_change", "gear": 7},
        {"type": "custom", "duration_s": 3, "gear": {"time_s": [0, 1], "value": [1, 9]}},
    ],
)
def test_bad_manoeuvre_parameters_follow_the_error_contract(man):
    with pytest.raises(InputError):
        load_case({"vehicle": "defender110", "soil": "clay", "layout": "O-O-O", "manoeuvre": man})


def test_drawbar_plan_is_a_load_vehicle_with_hold(vehicle):
    (s,) = _plan(vehicle, type="drawbar_pull", hold_s=30.0, hold_fraction=0.9, crawl_speed_kmh=0.36,
                 duration_s=100.0)
    p = s.driver
    assert p.load_vehicle and p.hold_s == 30.0 and p.hold_fraction == 0.9
    assert p.crawl_speed_mps == pytest.approx(0.1)
    assert s.duration_s == pytest.approx(130.0)  # the ramp's limit plus the hold
    xd, dd = D.initial_driver_state(p, 1, 4.0, 0.0, launch=False)
    xd[D.XD_LOAD] = 7000.0
    # the capacity, faded below the crawl speed, never negative
    assert D.towing_force(12.0, xd, dd, 4.0, p) == pytest.approx(7000.0)
    assert D.towing_force(12.0, xd, dd, 0.05, p) == pytest.approx(3500.0)
    assert D.towing_force(12.0, xd, dd, -0.2, p) == 0.0
    # full slip starts the hold at 90 % of the pull, which ends the test after hold_s
    assert D.load_update(20.0, dd, False, 9000.0, 7000.0, p) == D.LOAD_RUN
    assert D.load_update(20.0, dd, True, 10000.0, 11000.0, p) == D.LOAD_HOLD_STARTED
    assert D.towing_force(25.0, xd, dd, 4.0, p) == pytest.approx(9000.0)
    assert D.load_growth(25.0, xd, dd, 3.0, p) == 0.0
    assert D.driver_next_time(dd, p) == pytest.approx(50.0)
    assert D.load_update(49.0, dd, True, 10000.0, 9000.0, p) == D.LOAD_RUN
    assert D.load_update(50.0, dd, False, 10000.0, 9000.0, p) == D.LOAD_DONE


@pytest.mark.parametrize("man, field", [
    ({"hold_fraction": 0.0}, "manoeuvre.hold_fraction"),
    ({"hold_fraction": 1.5}, "manoeuvre.hold_fraction"),
    ({"hold_s": -1.0}, "manoeuvre.hold_s"),
    ({"crawl_speed_kmh": 20.0}, "manoeuvre"),
])
def test_bad_drawbar_hold_is_input_error(man, field):
    with pytest.raises(InputError) as e:
        load_case({"vehicle": "defender110", "soil": "clay", "layout": "O-L-O",
                   "manoeuvre": {"type": "drawbar_pull", **man}})
    assert e.value.field == field
