"""The hump mode's exit (docs/visco.md, "Mode"): the plates leave the stop only when the
contact force, solved with the Coulomb twist it causes (eq. 5.86-5.88), is no longer
positive ("once Coulomb friction comes into effect, the plates are irrevocably in the STA
mode", 5.4.4).

An earlier rule also left the hump below 0.5 rad/s of slip and 5 bar of bulk pressure. The
plates then stayed pressed on the stop and re-entered the hump at the next step, so in a
vehicle the unit switched at every step and its mean Coulomb torque depended on the step.
"""

from __future__ import annotations

import numpy as np
import pytest

from awdcli.config import load_case, load_device, load_fluid
from awdcli.manoeuvres.simulate import run_case
from awdcli.visco.hump import xi_stop
from awdcli.visco.params import from_config
from awdcli.visco.pressure import bulk_state
from awdcli.visco.unit import (
    MODE_HUMP,
    MODE_SHEAR,
    X_CORE_K,
    X_MODE,
    X_PLATE,
    _hump_forces,
    initial_state,
    update_mode,
)


@pytest.fixture(scope="module")
def vc():
    return from_config(load_device("vc"), load_fluid("vc"))


def test_a_slow_slip_at_low_pressure_stays_in_the_hump(vc):
    """Cold fluid (bulk pressure about 1 bar), 0.3 rad/s of slip, plates on the stop: the
    unit enters the hump once and stays; the contact force is the vapour-limited suction of
    the side-2 film, ``b l (p_bulk - p_v)`` per tab within the small wedge and twist terms."""
    x = initial_state(vc, 300.0)
    stop = xi_stop(vc)
    x[X_PLATE] = stop
    assert update_mode(0.3, x, vc) and x[X_MODE] == MODE_HUMP
    for _ in range(20):
        assert not update_mode(0.3, x, vc)
        assert x[X_MODE] == MODE_HUMP and x[X_PLATE] == stop
    p_bulk = bulk_state(x[X_CORE_K], vc)[0]
    _, contact, force, _ = _hump_forces(0.3, stop, x[X_CORE_K], p_bulk, MODE_HUMP, vc)
    suction = (vc.r_out_m - vc.r_slot_m) * vc.tab_width_m * (p_bulk - vc.vapour_pressure_Pa)
    assert contact == force > 0.0
    assert contact == pytest.approx(suction, rel=0.1)


def test_the_plates_separate_when_the_contact_force_vanishes(vc):
    x = initial_state(vc, 300.0)
    x[X_PLATE] = xi_stop(vc)
    assert update_mode(1.0, x, vc) and x[X_MODE] == MODE_HUMP
    assert update_mode(0.0, x, vc) and x[X_MODE] == MODE_SHEAR  # no slip: no film force
    assert update_mode(1.0, x, vc) and x[X_MODE] == MODE_HUMP  # slip again: contact again


def _run(method, step_s=None):
    solver = {"method": method, "output_step_s": 0.01}
    if step_s:
        solver["step_s"] = step_s
    return run_case(load_case({
        "vehicle": "defender110", "soil": "clay", "layout": "O-VC-O",
        "manoeuvre": {"type": "acceleration", "duration_s": 17.5}, "solver": solver,
    }))


@pytest.fixture(scope="module")
def runs():
    return {"rk4 1 ms": _run("rk4"), "rk4 0.5 ms": _run("rk4", 0.0005), "LSODA": _run("LSODA")}


def test_the_centre_coupling_humps_once_and_its_torque_converges_with_the_step(runs):
    """O-VC-O full-throttle acceleration on clay: the centre coupling reaches the stop at
    about 12.6 s and stays in the hump (before: from 16.3 s a switch at every step, the
    sampled Coulomb torque 42.5 / 9.7 / 18.8 N m at 1 / 0.5 / 0.25 ms over 30 s, and LSODA
    stopped on the chatter at 20.0 s).
    One switch in every run; the hump's onset, its mean Coulomb torque and the coupling's
    mean torque agree between the steps and with LSODA."""
    stats = {}
    for name, res in runs.items():
        switches = [e for e in res.meta["events"] if e["kind"] == "visco_unit"]
        assert len(switches) == 1, (name, len(switches))
        ch = res.channels
        late = ch.time_s.values >= 13.0
        onset = ch.time_s.values[np.argmax(ch.device_mode_centre.values > 0.5)]
        assert np.all(ch.device_mode_centre.values[late] == MODE_HUMP), name
        stats[name] = (onset, ch.device_coulomb_torque_centre_Nm.values[late].mean(),
                       ch.device_unit_torque_centre_Nm.values[late].mean())
    ref = stats["rk4 0.5 ms"]
    assert 11.0 < ref[0] < 14.0 and ref[1] > 20.0
    for name, (onset, coulomb, torque) in stats.items():
        assert onset == pytest.approx(ref[0], abs=0.05), name
        assert coulomb == pytest.approx(ref[1], rel=0.01), name
        assert torque == pytest.approx(ref[2], rel=0.01), name
