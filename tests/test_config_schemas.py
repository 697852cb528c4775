"""Field constraints: impossible values are rejected; manoeuvre defaults follow the thesis."""

import math

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from pydantic import TypeAdapter, ValidationError

from awdcli.config import input_dict, load_case, load_soil, load_vehicle
from awdcli.config.schemas.manoeuvre import MANOEUVRE_TYPES, Manoeuvre
from awdcli.config.schemas.solver import SolverConfig
from awdcli.config.schemas.soil import SoilConfig
from awdcli.config.schemas.vehicle import VehicleConfig
from awdcli.errors import InputError


@pytest.fixture(autouse=True)
def _repository_library(monkeypatch):
    """These tests use the library shipped in the repository."""
    monkeypatch.delenv("AWDCLI_LIBRARY", raising=False)

MAN = TypeAdapter(Manoeuvre)


@pytest.fixture(scope="module")
def vehicle_dict():
    return input_dict(load_vehicle("defender110"))


def _set(d, path, value):
    *head, last = path.split(".")
    for k in head:
        d = d[k]
    d[last] = value


@pytest.mark.parametrize(
    "path,value",
    [
        ("mass.front_axle_load_kg", -1200),
        ("mass.unsprung_mass_front_kg", 1300),  # above the axle load
        ("tyre.inflation_pressure_front_bar", 0.0),
        ("tyre.inflation_pressure_rear_bar", 5.0),  # above max_pressure_bar
        ("tyre.free_radius_cm", float("nan")),
        ("dimensions.wheelbase_m", float("inf")),
        ("engine.governed_speed_rpm", 500),  # below idle
        ("engine.torque_curve.speed_rpm", [750, 700, 4600]),
        ("gearbox.efficiencies", [0.9, 0.9]),
        ("gearbox.efficiencies.0", 1.2),
        ("clutch.static_friction", 0.1),  # below kinetic
        ("shafts.axle_FL.stiffness_Nm_per_rad", 0),
        ("suspension.front.damper.force_N", [1, 2]),
        ("steering.ackermann_proportion", 1.5),
        ("transfer_case.range", "medium"),
        ("inertia.Ixx_kgm2", -1),
    ],
)
def test_vehicle_rejects(vehicle_dict, path, value):
    import copy

    d = copy.deepcopy(vehicle_dict)
    if path.endswith(".0"):
        d["gearbox"]["efficiencies"][0] = value
    else:
        _set(d, path, value)
    with pytest.raises(ValidationError):
        VehicleConfig.model_validate(d)


def test_vehicle_unknown_key_rejected(vehicle_dict):
    import copy

    d = copy.deepcopy(vehicle_dict)
    d["tyre"]["pressure"] = 2.0
    with pytest.raises(ValidationError, match="Extra inputs"):
        VehicleConfig.model_validate(d)


@settings(max_examples=30, deadline=None)
@given(n=st.floats(min_value=0.05, max_value=1.5), kphi=st.floats(min_value=0.1, max_value=20))
def test_soil_kphi_conversion_property(n, kphi):
    """kphi_SI = kphi * 100^(n+2) for any valid exponent, and grows with kphi."""
    s = load_soil({"base": "clay", "n": n, "kphi_N_per_cm_n2": kphi})
    assert s.kphi_SI == pytest.approx(kphi * 100 ** (n + 2))
    s2 = load_soil({"base": "clay", "n": n, "kphi_N_per_cm_n2": kphi * 1.5})
    assert s2.kphi_SI > s.kphi_SI


@settings(max_examples=30, deadline=None)
@given(p1=st.floats(min_value=0.2, max_value=3.9), dp=st.floats(min_value=0.01, max_value=0.5))
def test_radial_stiffness_grows_with_pressure(p1, dp):
    t = load_vehicle("defender110").tyre
    assert t.radial_stiffness_N_per_m(min(p1 + dp, 4.0)) > t.radial_stiffness_N_per_m(p1)


def test_soil_wong_law_needs_parameters():
    with pytest.raises(InputError, match="wong_K_w_cm"):
        load_soil({"base": "sand", "shear_law": "wong"})
    s = load_soil({"base": "sand", "shear_law": "wong", "wong_K_w_cm": 1.5, "wong_K_r": 0.6})
    assert s.wong_K_w_m == pytest.approx(0.015)


@pytest.mark.parametrize("field,value", [("n", 0), ("friction_angle_deg", 90), ("cohesion_N_per_cm2", -1),
                                         ("compaction_capability", 1.5), ("density_g_per_cm3", 0),
                                         ("n", True), ("kc_N_per_cm_n1", "35")])
def test_soil_rejects(field, value):
    with pytest.raises(InputError) as e:
        load_soil({"base": "clay", field: value})
    assert e.value.field == field


def test_manoeuvre_thesis_defaults():
    a = MAN.validate_python({"type": "acceleration"})
    assert (a.duration_s, a.throttle, a.start_gear, a.max_gear, a.upshift_speed_rpm) == (30.0, 1.0, 1, 5, None)
    d = MAN.validate_python({"type": "drawbar_pull"})
    assert (d.speed_kmh, d.gear) == (15.0, 1)
    s = MAN.validate_python({"type": "step_steer"})
    assert (s.speed_kmh, s.steer_deg, s.ramp_time_s) == (60.0, 2.0, 1.0)
    lc = MAN.validate_python({"type": "lane_change"})
    assert (lc.speed_kmh, lc.duration_s) == (60.0, 18.0)
    assert MAN.validate_python({"type": "ramp_steer"}).speed_kmh == 40.0
    assert MAN.validate_python({"type": "steady_state"}).speeds_kmh == [20.0, 40.0, 60.0, 80.0]
    assert set(MANOEUVRE_TYPES) == {"acceleration", "drawbar_pull", "gradeability", "step_steer", "lane_change",
                                    "ramp_steer", "steady_state", "custom"}


@pytest.mark.parametrize(
    "m",
    [
        {"type": "drawbar_pull", "speed_kmh": -5},
        {"type": "drawbar_pull", "speed_kmh": 0},
        {"type": "step_steer", "gear": 6},
        {"type": "step_steer", "gear": 0},
        {"type": "acceleration", "start_gear": 3, "max_gear": 2},
        {"type": "steady_state", "speeds_kmh": []},
        {"type": "custom", "duration_s": 5, "throttle": {"time_s": [0, 1], "value": [0, 2]}},
        {"type": "custom", "duration_s": 5, "gear": {"time_s": [0, 1], "value": [1, 2.5]}},
        {"type": "custom", "duration_s": 5, "steer_deg": {"time_s": [1, 0], "value": [0, 1]}},
        {"type": "teleport"},
        {"type": "acceleration", "duration_s": float("nan")},
    ],
)
def test_manoeuvre_rejects(m):
    with pytest.raises(ValidationError):
        MAN.validate_python(m)


def test_case_cross_checks():
    base = {"vehicle": "defender110", "soil": "clay"}
    with pytest.raises(InputError, match="exceeds the lock of 33 deg"):
        load_case({**base, "manoeuvre": {"type": "step_steer", "steer_deg": 34}})
    with pytest.raises(InputError, match="exceeds the lock"):
        load_case({**base, "manoeuvre": {"type": "ramp_steer", "steer_rate_deg_per_s": 2.0}})
    ok = load_case({**base, "manoeuvre": {"type": "ramp_steer", "steer_rate_deg_per_s": 2.0, "final_steer_deg": 30}})
    assert ok.manoeuvre.max_steer_deg() == 30
    with pytest.raises(InputError, match="gear 5 does not exist"):
        load_case({**base, "manoeuvre": {"type": "drawbar_pull", "gear": 5},
                   "overrides": {"vehicle.gearbox.ratios": [3.3, 2.1, 1.4, 1.0],
                                 "vehicle.gearbox.efficiencies": [0.95] * 4}})
    with pytest.raises(InputError) as e:
        load_case({**base, "manoeuvre": {"type": "drawbar_pull", "speed_kmh": -1}})
    assert e.value.field == "manoeuvre.speed_kmh"


@pytest.mark.parametrize("bad", [{"method": "euler"}, {"step_s": 0}, {"step_s": 0.5}, {"rtol": 2}, {"atol": -1}])
def test_solver_rejects(bad):
    with pytest.raises(ValidationError):
        SolverConfig.model_validate(bad)


def test_soil_schema_direct():
    with pytest.raises(ValidationError):
        SoilConfig.model_validate({"name": "x"})
    assert math.isfinite(load_soil("loam").kc_SI)


def test_counts_are_whole_numbers():
    from awdcli.config import load_device

    with pytest.raises(InputError) as e:
        load_device({"base": "vc", "inner_plate": {"count": 27.5}})
    assert e.value.field == "inner_plate.count"
    assert load_device({"base": "vc", "inner_plate": {"count": 20}, "outer_plate": {"count": 21},
                        "spacer": {"count": 19}}).n_shear_surfaces == 40


def test_road_grade_and_camber_on_every_manoeuvre():
    for kind in MANOEUVRE_TYPES:
        m = MAN.validate_python({"type": kind, "duration_s": 5.0})
        assert (m.road.grade_pct, m.road.camber_deg) == (0.0, 0.0)
    m = MAN.validate_python({"type": "step_steer", "road": {"grade_pct": 10.0, "camber_deg": -3.0}})
    assert m.road.grade_rad == pytest.approx(math.atan(0.1))
    assert m.road.camber_rad == pytest.approx(math.radians(-3.0))
    for bad in ({"grade_pct": 150.0}, {"camber_deg": 40.0}, {"grade": 5.0}):
        with pytest.raises(ValidationError):
            MAN.validate_python({"type": "acceleration", "road": bad})
