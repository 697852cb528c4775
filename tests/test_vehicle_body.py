"""Sprung-mass rigid body: Newton-Euler with products of inertia, Euler kinematics, gravity, aero."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.integrate import solve_ivp

from awdcli.vehicle.body import (
    aero_drag,
    body_accelerations,
    body_derivatives,
    euler_rates,
    gravity_force_body,
    gravity_vector,
    road_height,
    rotation,
)
from awdcli.vehicle.params import inertia_tensor

# a strongly asymmetric body with large products of inertia, so that every term counts
J_TEST = inertia_tensor(1170.0, 4511.0, 4803.0, 300.0, -450.0, 120.0)


def _skew(w):
    return np.array([[0, -w[2], w[1]], [w[2], 0, -w[0]], [-w[1], w[0], 0]])


def _body_rhs(J, m=1.0):
    Jf = J.ravel().copy()
    Ji = np.linalg.inv(J).ravel().copy()
    acc = np.empty(6)
    er = np.empty(3)
    zero = np.zeros(3)

    def f(t, y):
        vel = y[:6].copy()
        body_accelerations(vel, zero, zero, m, Jf, Ji, acc)
        euler_rates(y[6], y[7], vel[3], vel[4], vel[5], er)
        return np.concatenate([acc, er])

    return f


def test_torque_free_motion_matches_world_axes_reference():
    """Body-axes Euler equations + eq. 4.63-4.65 against a world-axes integration.

    Reference: angular momentum L = R J R^T w_world is constant in world axes; the attitude
    follows dR/dt = [w_world]x R (Goldstein, Classical Mechanics, ch. 5).
    """
    J = J_TEST
    w0 = np.array([0.3, -0.2, 1.5])
    y0 = np.concatenate([[0, 0, 0], w0, [0.05, -0.03, 0.2]])
    sol = solve_ivp(_body_rhs(J), (0, 3.0), y0, rtol=1e-11, atol=1e-12, dense_output=True)
    R0 = rotation(*y0[6:9])
    L = R0 @ J @ w0
    Jinv = np.linalg.inv(J)

    def ref(t, y):
        R = y.reshape(3, 3)
        ww = R @ Jinv @ R.T @ L
        return (_skew(ww) @ R).ravel()

    rsol = solve_ivp(ref, (0, 3.0), R0.ravel(), rtol=1e-11, atol=1e-12, dense_output=True)
    for t in np.linspace(0.5, 3.0, 6):
        y = sol.sol(t)
        R = rotation(*y[6:9])
        Rref = rsol.sol(t).reshape(3, 3)
        assert R == pytest.approx(Rref, abs=1e-7)
        w_ref = Jinv @ Rref.T @ L  # body axes: R^T w_world
        assert y[3:6] == pytest.approx(w_ref, abs=1e-7)
        # angular momentum in world axes and kinetic energy are conserved
        assert R @ J @ y[3:6] == pytest.approx(L, rel=1e-8)
        assert 0.5 * y[3:6] @ J @ y[3:6] == pytest.approx(0.5 * w0 @ J @ w0, rel=1e-9)


def test_axisymmetric_precession_closed_form():
    """Torque-free symmetric top: (p, q) rotate at lambda = (I3 - I) r0 / I (Goldstein 5.6)."""
    I, I3, r0, W = 1200.0, 4800.0, 2.0, 0.1
    J = np.diag([I, I, I3])
    lam = (I3 - I) / I * r0
    y0 = np.array([0, 0, 0, W, 0, r0, 0, 0, 0], dtype=float)
    sol = solve_ivp(_body_rhs(J), (0, 2.0), y0, rtol=1e-11, atol=1e-13, dense_output=True)
    for t in (0.3, 1.1, 2.0):
        p, q, r = sol.sol(t)[3:6]
        assert p == pytest.approx(W * np.cos(lam * t), abs=1e-8)
        assert q == pytest.approx(W * np.sin(lam * t), abs=1e-8)
        assert r == pytest.approx(r0, abs=1e-10)


def test_gyroscopic_terms_literal():
    """Single evaluation against eq. 4.10-4.12 with Ixz only (Ixy = Iyz = 0)."""
    Ixx, Iyy, Izz, Ixz = 1170.0, 4511.0, 4803.0, 45.04
    J = inertia_tensor(Ixx, Iyy, Izz, 0.0, Ixz, 0.0)
    p, q, r = 0.2, -0.1, 0.4
    M = np.array([100.0, -50.0, 30.0])
    d = body_derivatives([0, 0, 0, p, q, r], [0, 0, 0], M, 1.0, J)
    dp, dq, dr = d[3:]
    # eq. 4.10: Ixx dp - Ixz dr = Mx + (Iyy - Izz) q r + Ixz p q
    assert Ixx * dp - Ixz * dr == pytest.approx(M[0] + (Iyy - Izz) * q * r + Ixz * p * q, rel=1e-12)
    # eq. 4.11: Iyy dq = My + (Izz - Ixx) r p - Ixz (p^2 - r^2)
    assert Iyy * dq == pytest.approx(M[1] + (Izz - Ixx) * r * p - Ixz * (p**2 - r**2), rel=1e-12)
    # eq. 4.12: Izz dr - Ixz dp = Mz + (Ixx - Iyy) p q - Ixz q r
    assert Izz * dr - Ixz * dp == pytest.approx(M[2] + (Ixx - Iyy) * p * q - Ixz * q * r, rel=1e-12)


def test_translational_gyroscopic_terms():
    """eq. 4.7-4.9: m dU/dt = Fx - m (W q - V r) etc."""
    u, v, w, p, q, r = 10.0, 1.0, -0.5, 0.1, 0.2, 0.3
    m = 2500.0
    F = np.array([500.0, -200.0, 100.0])
    d = body_derivatives([u, v, w, p, q, r], F, [0, 0, 0], m, np.eye(3))
    assert d[0] == pytest.approx(F[0] / m - (w * q - v * r))
    assert d[1] == pytest.approx(F[1] / m - (u * r - w * p))
    assert d[2] == pytest.approx(F[2] / m - (v * p - u * q))


def test_rotation_matrix_and_euler_rates_consistent():
    """R orthonormal (eq. 4.62); eq. 4.63-4.65 reproduce R^T dR/dt = [w]x."""
    ang = np.array([0.1, -0.2, 0.7])
    w = np.array([0.3, 0.5, -0.4])
    R = rotation(*ang)
    assert R @ R.T == pytest.approx(np.eye(3), abs=1e-14)
    assert np.linalg.det(R) == pytest.approx(1.0)
    rates = np.empty(3)
    euler_rates(ang[0], ang[1], w[0], w[1], w[2], rates)
    h = 1e-6
    dR = (rotation(*(ang + h * rates)) - rotation(*(ang - h * rates))) / (2 * h)
    assert R.T @ dR == pytest.approx(_skew(w), abs=1e-8)
    # pure yaw: x axis turned by psi in the road plane
    assert rotation(0, 0, 0.5)[:, 0] == pytest.approx([np.cos(0.5), np.sin(0.5), 0.0])


def test_gravity_and_road():
    n = gravity_vector(0.0, 0.0)
    assert n == pytest.approx([0, 0, -1])
    n = gravity_vector(0.1, 0.0)  # uphill: gravity pulls backwards
    assert n[0] == pytest.approx(-np.sin(0.1)) and n[2] == pytest.approx(-np.cos(0.1))
    n = gravity_vector(0.0, 0.1)  # left side raised: gravity towards the right (-y)
    assert n[1] == pytest.approx(-np.sin(0.1))
    out = np.empty(3)
    # body pitched nose-up by theta on level ground: weight has a -x body component
    gravity_force_body(rotation(0.0, -0.05, 0.0), 1000.0, 9.81, 0.0, 0.0, out)
    assert out[0] == pytest.approx(-1000 * 9.81 * np.sin(0.05))
    assert np.linalg.norm(out) == pytest.approx(9810.0)
    # eq. 4.54 (ISO z up)
    assert road_height(10.0, 2.0, np.radians(5), 0.0) == pytest.approx(10 * np.sin(np.radians(5)))
    assert road_height(0.0, 2.0, 0.0, 0.1) == pytest.approx(2 * np.sin(0.1))


def test_aero_drag_literal():
    # eq. 4.55: 1.2 * 0.6 * 3.0 * 20^2 / 2 = 432 N, opposing motion
    assert aero_drag(20.0, 1.2, 0.6, 3.0) == pytest.approx(-432.0)
    assert aero_drag(-20.0, 1.2, 0.6, 3.0) == pytest.approx(432.0)


@settings(max_examples=30, deadline=None)
@given(st.lists(st.floats(-3, 3), min_size=3, max_size=3), st.lists(st.floats(-1e4, 1e4), min_size=3, max_size=3))
def test_moment_power_balance(w, M):
    """d(w.Jw/2)/dt = M.w for any state: the gyroscopic terms do no work."""
    w = np.array(w)
    M = np.array(M)
    d = body_derivatives(np.concatenate([[0, 0, 0], w]), [0, 0, 0], M, 1.0, J_TEST)
    assert w @ J_TEST @ d[3:] == pytest.approx(M @ w, abs=1e-6 * (1 + abs(M @ w)) + 1e-9)


@settings(max_examples=30, deadline=None)
@given(st.lists(st.floats(-1, 1), min_size=36, max_size=36), st.lists(st.floats(-10, 10), min_size=6, max_size=6))
def test_cholesky_solve_matches_numpy(a, b):
    from awdcli.vehicle.chassis import _spd_solve

    Am = np.array(a).reshape(6, 6)
    A = Am @ Am.T + 0.5 * np.eye(6)
    bv = np.array(b)
    out = np.empty(6)
    _spd_solve(A.copy(), bv, out)
    assert out == pytest.approx(np.linalg.solve(A, bv), rel=1e-8, abs=1e-8)
