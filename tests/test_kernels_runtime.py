"""The numerical kernels and numba's reference-counting runtime (awdcli.kernels).

The right-hand side and everything it calls run without the runtime: they allocate nothing,
their work space is carried by the parameter tuples, and the results are those of the
allocating kernels they replace (the validation references, the channel hashes of the
regression tests).  Here: every kernel states its runtime, a run of the fixed-step integrator
allocates a fixed number of arrays per chunk whatever its number of steps (between the
clutch's stick attempts), the work spaces do not carry values from one call to the next, and
the scalar table look-up of the engine map is numpy's and numba's ``interp``.
"""

from __future__ import annotations

import importlib
import json
import os
import pkgutil
import subprocess
import sys

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from numba.core.registry import CPUDispatcher

import awdcli
from awdcli.drivetrain import kernel as K
from awdcli.drivetrain.builder import build_drivetrain
from awdcli.drivetrain.engine import table_interp
from awdcli.kernels import allocating_kernel
from awdcli.config import load_vehicle
from awdcli.vehicle.chassis import N_CHASSIS_AUX, N_CHASSIS_STATE, chassis_derivatives_loaded, design_state
from awdcli.vehicle.params import from_config


def _dispatchers():
    for info in pkgutil.walk_packages(awdcli.__path__, "awdcli."):
        if info.name == "awdcli.__main__":
            continue
        mod = importlib.import_module(info.name)
        for name, obj in vars(mod).items():
            if isinstance(obj, CPUDispatcher) and obj.py_func.__module__ == info.name:
                yield f"{info.name}.{name}", obj


def test_every_kernel_names_its_runtime():
    """A kernel without the option would take the setting of whichever caller compiled it
    first: with the runtime from a test, without it from the right-hand side."""
    found = dict(_dispatchers())
    assert len(found) > 150
    unnamed = [n for n, d in found.items() if "_nrt" not in d.targetoptions]
    assert unnamed == []
    # the integrator's chunk allocates its buffers; the right-hand side and its tree do not
    assert found["awdcli.sim.fixed_step.rk4_chunk"].targetoptions["_nrt"] is True
    for name in ("awdcli.sim.model.rhs", "awdcli.vehicle.chassis.chassis_derivatives_loaded",
                 "awdcli.drivetrain.kernel.derivs", "awdcli.terra.contact.wheel_position_warm",
                 "awdcli.visco.unit.unit_rhs_props"):
        assert found[name].targetoptions["_nrt"] is False, name


_CHUNK_ALLOCATIONS = r"""
import json, sys
import numpy as np
from numba.core.runtime import rtsys
from awdcli.config import load_case
from awdcli.manoeuvres.plan import plan_manoeuvre
from awdcli.sim.fixed_step import N_LOG_COLS, rk4_chunk
from awdcli.sim.run import prepare
case = load_case({"vehicle": "defender110", "soil": "clay", "layout": sys.argv[1],
                  "manoeuvre": {"type": "acceleration", "duration_s": 1.0},
                  "solver": {"method": "rk4"}})
model, x0, dd0 = prepare(case, plan_manoeuvre(case.manoeuvre, case.vehicle)[0])
out = {}
for n in (2, 2, 60):
    x, dd = x0.copy(), dd0.copy()
    T = np.zeros(100); CH = np.zeros((100, model.n_ch)); log = np.zeros((100, N_LOG_COLS))
    a = rtsys.get_allocation_stats()
    rk4_chunk(0.0, 0, 1e-3, n, x, dd, model.P, 10, T, CH, 0, log, 0, True)
    b = rtsys.get_allocation_stats()
    out[n] = [b.alloc - a.alloc, b.free - a.free]
print(json.dumps(out))
"""


@pytest.mark.parametrize("layout", ["O-O-O", "O-VC-O"])
def test_the_integrator_allocates_per_chunk_not_per_step(layout):
    """2 and 60 steps of the launch (the clutch slipping, the slow wheels' sub-steps, every
    right-hand side): the same allocations, all freed.  (A stick attempt of the clutch
    allocates its trial copies, :func:`awdcli.sim.modes.stuck_margin`; none falls in these
    60 ms.)  With the allocating kernels each
    right-hand side took a dozen arrays (its scratch, the drivetrain's vectors, the contact's
    scratch per wheel)."""
    env = dict(os.environ, NUMBA_NRT_STATS="1")
    proc = subprocess.run([sys.executable, "-c", _CHUNK_ALLOCATIONS, layout], capture_output=True,
                          text=True, env=env, timeout=900)
    assert proc.returncode == 0, proc.stderr[-2000:]
    counts = json.loads(proc.stdout.strip().splitlines()[-1])
    (a2, f2), (a60, f60) = counts["2"], counts["60"]
    assert a2 == f2 and a60 == f60
    assert a60 == a2
    assert a2 > 0  # the counter counts (the chunk's own buffers)


@pytest.fixture(scope="module")
def vehicle_params():
    return from_config(load_vehicle("defender110"))


def test_chassis_work_space_keeps_no_values(vehicle_params):
    """The same inputs give the same derivative after another evaluation has used the work
    space (a stale value read from it would show here)."""
    veh = vehicle_params
    x = design_state(veh, 5.0)
    x[3], x[4] = 0.02, -0.01
    args = [np.array(a, dtype=float) for a in ([0.05, 0.04, 0.0, 0.0], [900.0, 850.0, 1200.0, 1150.0],
                                               [-300.0, -280.0, -100.0, -90.0], [5.0, 4.0, 2.0, 2.0],
                                               [6000.0, 6100.0, 7500.0, 7400.0], np.zeros(4),
                                               [400.0, 380.0, 500.0, 480.0], [0.0, 0.0, 0.0], [0.0, 0.0, 0.0])]

    def evaluate(state, a):
        dx = np.empty(N_CHASSIS_STATE)
        aux = np.empty(N_CHASSIS_AUX)
        chassis_derivatives_loaded(state, *a, 0.03, 0.01, veh, dx, aux)
        return dx, aux

    dx1, aux1 = evaluate(x, args)
    other = x.copy()
    other[6:12] = [12.0, -1.0, 0.3, 0.2, -0.3, 0.4]
    evaluate(other, [a * 3.0 for a in args])
    dx2, aux2 = evaluate(x, args)
    np.testing.assert_array_equal(dx1, dx2)
    np.testing.assert_array_equal(aux1, aux2)


@pytest.fixture(scope="module")
def visco_drivetrain():
    return build_drivetrain(load_vehicle("defender110"), "O-VC-O")


def test_drivetrain_work_space_keeps_no_values(visco_drivetrain):
    dt = visco_drivetrain
    x = dt.initial_state(8.0, gear=2, clutch_locked=True)
    x[dt.wheel_state[0]] *= 1.3  # front faster: the coupling slips
    inputs = {"throttle": 0.6, "gear": 2, "clutch_locked": True, "tyre_Nm": [-300.0, -280.0, -400.0, -390.0]}
    dx1, ch1 = dt.derivs(x, **inputs)
    dt.derivs(x * 0.5, throttle=1.0, gear=1, clutch_locked=False, brake_Nm=[500.0] * 4)
    dx2, ch2 = dt.derivs(x, **inputs)
    np.testing.assert_array_equal(dx1, dx2)
    np.testing.assert_array_equal(ch1, ch2)


def test_drivetrain_without_its_work_space_is_refused(visco_drivetrain):
    dt = visco_drivetrain
    net = dt.net._replace(scratch=np.zeros(K.scratch_size(dt.net.G.shape[2], dt.net.unit_a.shape[0]) - 1))
    x = dt.initial_state(8.0, gear=2, clutch_locked=True)
    with pytest.raises(ValueError, match="scratch"):
        K.derivs(x, 0.5, 1.0, 2, True, np.zeros(4), np.zeros(4), dt.eng, dt.clu, net, dt.drv, dt.units,
                 dt.visco, np.zeros(dt.n_state), np.zeros(K.N_CHANNELS))


def test_no_work_space_carries_values_into_a_right_hand_side():
    """Every work space of a model filled with NaN between two evaluations of the right-hand
    side at the same state: the same derivatives, channels and events (a value read before it
    is written would turn them NaN), for the launch of an open and a visco-lock layout."""
    from awdcli.config import load_case
    from awdcli.manoeuvres.plan import plan_manoeuvre
    from awdcli.sim.model import rhs_eval
    from awdcli.sim.run import prepare

    for layout in ("O-O-O", "O-VC-O"):
        case = load_case({"vehicle": "defender110", "soil": "clay", "layout": layout,
                          "manoeuvre": {"type": "acceleration", "duration_s": 1.0},
                          "solver": {"method": "rk4"}})
        model, x0, dd0 = prepare(case, plan_manoeuvre(case.manoeuvre, case.vehicle)[0])
        P = model.P
        spaces = (P.wk, P.veh.scratch, P.net.scratch, P.topt.scratch)
        assert all(w.size > 0 for w in spaces)
        x = x0.copy()
        x[P.wheel_state[0]] *= 1.2  # a front wheel spinning
        first = rhs_eval(0.3, x, dd0.copy(), P, model.n_ch)
        for w in spaces:
            w[:] = np.nan
        again = rhs_eval(0.3, x, dd0.copy(), P, model.n_ch)
        for a, b in zip(first, again):
            assert np.all(np.isfinite(a))
            np.testing.assert_array_equal(a, b)


def test_an_engine_table_the_look_up_cannot_read_is_refused():
    from dataclasses import replace

    from awdcli.drivetrain.builder import build_from_spec, spec_from_vehicle

    spec = spec_from_vehicle(load_vehicle("defender110"), None)
    speeds, torques = spec.engine_speed_radps, spec.engine_torque_Nm
    for bad in ({"engine_torque_Nm": torques[:-1]}, {"engine_speed_radps": speeds[::-1]},
                {"engine_speed_radps": (), "engine_torque_Nm": ()}):
        with pytest.raises(ValueError, match="full-load table"):
            build_from_spec(replace(spec, **bad), "O-O-O")


_table = st.lists(st.floats(-1e4, 1e4, allow_nan=False), min_size=1, max_size=12, unique=True).map(sorted)


@settings(max_examples=300, deadline=None)
@given(xp=_table, data=st.data())
def test_table_interp_is_numpys_interp(xp, data):
    xp = np.array(xp)
    fp = np.array(data.draw(st.lists(st.floats(-1e6, 1e6, allow_nan=False), min_size=xp.size,
                                     max_size=xp.size)))
    lo, hi = xp[0] - 10.0, xp[-1] + 10.0
    xs = list(xp) + [np.nan, np.inf, -np.inf] + data.draw(st.lists(st.floats(lo, hi), min_size=1,
                                                                    max_size=10))
    for x in xs:
        got = table_interp(float(x), xp, fp)
        for want in (float(np.interp(x, xp, fp)), float(_numba_interp(float(x), xp, fp))):
            assert (np.isnan(got) and np.isnan(want)) or got == want, (x, got, want)


@allocating_kernel
def _numba_interp(x, xp, fp):
    """numba's own ``np.interp``, the function :func:`table_interp` replaced in the kernels."""
    return np.interp(x, xp, fp)
