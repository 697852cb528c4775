"""Gradeability on hard ground against the traction-limited grade of the axle loads.

Ground: a stiff, cohesionless soil with a tiny shear modulus, so a driven wheel's thrust is
``W tan(phi)`` once it slips a little (friction ``mu = tan phi``) and rolling resistance is
small.  One driven axle limits the climb; with the axle loads on the grade

``F_z,rear = m g (a cos t + h sin t) / L``, ``F_z,front = m g (b cos t - h sin t) / L``

the traction-limited grade is ``tan t = mu a / (L - mu h)`` (rear drive) and
``tan t = mu b / (L + mu h)`` (front drive), ``a``, ``b`` the gross C.G.'s distances from the
front and rear axle, ``h`` its height.  Without the load transfer (``h = 0``) both would be
``mu a / L`` and ``mu b / L``, several grade steps away.
"""

from __future__ import annotations

import math

import pytest

from awdcli.config import load_case
from awdcli.manoeuvres.simulate import run_case
from awdcli.metrics import MetricContext
from awdcli.metrics.gradeability import gradeability_metrics, limiting_cause

STEP = 2.5


def _hard(phi_deg):
    return {"soil.stiffness_N_per_cm3": 7.6e4, "soil.cohesion_N_per_cm2": 0.0,
            "soil.friction_angle_deg": phi_deg, "soil.shear_modulus_cm": 0.1}


def _closed_form(case, layout, mu):
    v = case.vehicle
    L = float(v.dimensions.wheelbase_m)
    m = float(v.mass.gross_mass_kg)
    a = L * float(v.mass.rear_axle_load_kg) / m
    b = L - a
    ms = float(v.mass.sprung_mass_kg)
    h = (ms * float(v.inertia.cg_height_m) + float(v.mass.unsprung_mass_front_kg) * v.suspension.front.unsprung_cg_height_m
         + float(v.mass.unsprung_mass_rear_kg) * v.suspension.rear.unsprung_cg_height_m) / m
    if layout == "RWD":
        return 100.0 * mu * a / (L - mu * h), 100.0 * mu * a / L
    return 100.0 * mu * b / (L + mu * h), 100.0 * mu * b / L


@pytest.mark.parametrize("layout, phi_deg, first", [("RWD", 30.0, 35.0), ("FWD", 35.0, 17.5)])
def test_max_grade_is_the_traction_limited_grade(layout, phi_deg, first):
    case = load_case({"vehicle": "defender110", "soil": "clay", "layout": layout,
                      "manoeuvre": {"type": "gradeability", "grade_step_pct": STEP, "first_grade_pct": first,
                                    "max_grade_pct": first + 5 * STEP},
                      "solver": {"method": "rk4", "output_step_s": 0.02}, "overrides": _hard(phi_deg)})
    res = run_case(case)
    m = gradeability_metrics(res.channels, MetricContext())
    grade, no_transfer = _closed_form(case, layout, math.tan(math.radians(phi_deg)))
    assert abs(grade - no_transfer) > 2 * STEP  # the test sees the load transfer
    assert first < m["max_grade_pct"] <= grade + 0.5
    assert m["limit_grade_pct"] == pytest.approx(m["max_grade_pct"] + STEP)
    assert m["limit_grade_pct"] > grade - 1.0
    assert limiting_cause(m) == ("rear axle" if layout == "RWD" else "front axle")
    # the run stops at the first grade not climbed
    assert res.channels["road_grade_pct"].max() == pytest.approx(m["limit_grade_pct"])


def test_road_grade_must_be_left_to_the_gradeability_test():
    from awdcli.errors import InputError
    from pydantic import ValidationError

    with pytest.raises((InputError, ValidationError, ValueError)):
        load_case({"vehicle": "defender110", "soil": "clay", "layout": "RWD",
                   "manoeuvre": {"type": "gradeability", "road": {"grade_pct": 10.0}}})


def test_grades_of_the_stages():
    case = load_case({"vehicle": "defender110", "soil": "clay", "layout": "RWD",
                      "manoeuvre": {"type": "gradeability", "grade_step_pct": 7.5, "max_grade_pct": 30.0}})
    assert case.manoeuvre.grades_pct() == [7.5, 15.0, 22.5, 30.0]
