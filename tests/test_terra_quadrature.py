"""Quadrature of the contact contour (:func:`awdcli.terra.params.make_options`): the default
12 Gauss points in the loading zone and 12 in the elastic zone behind the bottom against a
64 + 64-point reference, on the library soils.

The integrands have kinks (the lug/adhesion minimum of eq. 3.52, the end of the elastic
reloading in a rut, eq. 3.20), so the error does not fall smoothly with the points; the bound
is measured over a grid of loads, slips, ruts and slip angles.
"""

from __future__ import annotations

import numpy as np
import pytest

from awdcli.config import load_soil, load_vehicle
from awdcli.terra import columns as C
from awdcli.terra.contact import wheel_load
from awdcli.terra.params import make_options, options_from_config, soil_from_config, tyre_from_config

LOADS_N = (2000.0, 6000.0, 12000.0)
SLIPS = (-0.3, 0.0, 0.05, 0.2, 0.5, 0.9)
RUTS = ((0.0, 0.0, 0.0), (0.02, 60e3, 1.0), (0.05, 60e3, 1.0))  # depth [m], pressure [Pa], passes
SIDE_MPS = (0.0, 0.5, 1.5)


def _forces(soil, tyre, opts):
    """Rows (Fx, Fy, M / r, R_ext [N], sinkage [m]) and the loads [N] over the grid."""
    rows, loads = [], []
    vx = 5.0
    for fz in LOADS_N:
        for slip in SLIPS:
            omega = vx / tyre.rolling_radius / (1.0 - slip) if slip >= 0 else vx * (1.0 + slip) / tyre.rolling_radius
            for depth, p_rut, passes in RUTS:
                for vy in SIDE_MPS:
                    out = np.zeros(C.N_OUT)
                    wheel_load(fz, vx, vy, omega, depth, p_rut, passes, soil, tyre, opts, out)
                    rows.append([out[C.FX], out[C.FY], out[C.DRIVE_TORQUE] / tyre.rolling_radius,
                                 out[C.RR_EXTERNAL], out[C.SINKAGE]])
                    loads.append(fz)
    return np.array(rows), np.array(loads)


@pytest.mark.parametrize("soil_name", ["clay", "loam", "sand"])
def test_default_quadrature_within_half_a_thousandth_of_the_load(soil_name):
    soil = soil_from_config(load_soil(soil_name))
    tyre = tyre_from_config(load_vehicle("defender110").tyre, "front")
    ref, loads = _forces(soil, tyre, make_options(quadrature_points=64, elastic_quadrature_points=64))
    got, _ = _forces(soil, tyre, make_options())
    assert np.all(np.isfinite(got))
    force_err = np.abs(got[:, :4] - ref[:, :4]) / loads[:, None]
    assert force_err.max() < 5e-4  # measured: 0.032 % (clay), 0.024 % (loam), 0.030 % (sand)
    assert np.abs(got[:, 4] - ref[:, 4]).max() < 3e-5  # [m]; measured 0.018 mm (loam)
    # the cheaper 10 + 6 points of docs/model.md: within 0.07 % and 0.04 mm
    fast, _ = _forces(soil, tyre, make_options(quadrature_points=10, elastic_quadrature_points=6))
    assert (np.abs(fast[:, :4] - ref[:, :4]) / loads[:, None]).max() < 1e-3
    assert np.abs(fast[:, 4] - ref[:, 4]).max() < 5e-5
    # the check can fail: two points per zone are far off
    coarse, _ = _forces(soil, tyre, make_options(quadrature_points=2, elastic_quadrature_points=2))
    assert (np.abs(coarse[:, :4] - ref[:, :4]) / loads[:, None]).max() > 1e-3


def test_the_zones_take_their_own_points():
    o = make_options()
    assert o.nodes.shape == (12,) and o.nodes_el.shape == (12,)
    assert o.weights.sum() == pytest.approx(1.0) and o.weights_el.sum() == pytest.approx(1.0)
    o = options_from_config({"quadrature_points": 14, "elastic_quadrature_points": 4})
    assert o.nodes.shape == (14,) and o.nodes_el.shape == (4,)
    assert make_options(quadrature_points=9).nodes_el.shape == (9,)  # None: as the loading zone


def test_without_rebound_the_elastic_points_do_not_matter():
    """``rebound: false`` ends the contact at the bottom: no elastic zone to integrate."""
    soil = soil_from_config(load_soil("loam"))
    tyre = tyre_from_config(load_vehicle("defender110").tyre, "front")
    a, _ = _forces(soil, tyre, make_options(rebound=False, elastic_quadrature_points=3))
    b, _ = _forces(soil, tyre, make_options(rebound=False, elastic_quadrature_points=20))
    np.testing.assert_array_equal(a, b)
