"""Rigid wheel with the Wong-Reece normal-stress distribution (thesis ch. 2.2.3).

Angles here are measured from the vertical through the axle (front positive), as in Wong and
Reece (1967): entry angle ``theta_1`` with ``cos(theta_1) = 1 - z0/R``, exit angle 0 (no
rebound), maximum-stress angle ``theta_m = (c1 + c2 i) theta_1``.  Normal stress::

    front (theta_m <= theta <= theta_1): sigma = k (R (cos theta - cos theta_1))^n
    rear  (0 <= theta <= theta_m):      sigma = k (R (cos(theta_1 - theta/theta_m (theta_1 - theta_m))
                                                      - cos theta_1))^n

with ``k = kc/b + kphi`` (eq. 3.1); shear displacement (eq. 2.7-2.8)
``j = R [(theta_1 - theta) - (1 - i)(sin theta_1 - sin theta)]``, shear stress eq. 3.9/3.10
with strength eq. 3.8, and::

    W  = b R  int (sigma cos theta + tau sin theta) dtheta
    DP = b R  int (tau cos theta - sigma sin theta) dtheta      (drawbar pull)
    T  = b R^2 int tau dtheta                                   (driving torque, eq. 2.9)

Scope: the classical analysis of a driven rigid wheel on virgin soil, for comparison with the
rigid-wheel literature.  It ignores the rut of a wheel ahead, the slip angle, slip sinkage,
the soil elasticity and the AS2TM coefficients of the soil (rolling resistance correction,
compaction capability); its lateral force and aligning torque are zero.
"""

from __future__ import annotations

import math


from awdcli.kernels import kernel
from awdcli.terra import columns as C
from awdcli.terra.slip import slip_state
from awdcli.terra.soil import signed_shear, sinkage_modulus


@kernel
def wong_reece_integrals(theta1, i, radius, width, k, n, c, phi, k_shear, law, kr, kw, c1,
                         c2, nodes, weights):
    """Wong-Reece integrals of a driven rigid wheel.

    ``theta1`` entry angle [rad], ``i`` slip [-], ``radius``, ``width`` [m], ``k``
    [N/m^(n+2)], ``n`` [-], ``c`` [Pa], ``phi`` [rad], ``k_shear`` [m], ``law``, ``kr`` [-],
    ``kw`` [m] (shear law), ``c1``, ``c2`` [-], Gauss ``nodes`` and ``weights`` on [0, 1].
    Returns (W [N], DP [N], T [N m], thrust [N], compaction resistance [N], peak stress [Pa]).
    """
    if theta1 <= 0.0:
        return 0.0, 0.0, 0.0, 0.0, 0.0, 0.0
    thm = (c1 + c2 * i) * theta1
    if thm < 1e-6 * theta1:
        thm = 1e-6 * theta1
    if thm > theta1:
        thm = theta1
    cos1 = math.cos(theta1)
    sin1 = math.sin(theta1)
    tanphi = math.tan(phi)
    w_sum = 0.0
    dp_sum = 0.0
    t_sum = 0.0
    h_sum = 0.0
    r_sum = 0.0
    for zone in range(2):
        for q in range(nodes.shape[0]):
            t = nodes[q]
            if zone == 0:
                span = theta1 - thm
                th = theta1 - span * t * t
                wq = 2.0 * span * t * weights[q]
                d = radius * (math.cos(th) - cos1)
            else:
                span = thm
                th = thm * t * t
                wq = 2.0 * span * t * weights[q]
                th_eq = theta1 - th / thm * (theta1 - thm)
                d = radius * (math.cos(th_eq) - cos1)
            if wq == 0.0:
                continue
            sigma = k * d ** n if d > 0.0 else 0.0
            j = radius * ((theta1 - th) - (1.0 - i) * (sin1 - math.sin(th)))  # eq. 2.8
            tau = signed_shear(j, c + sigma * tanphi, k_shear, law, kr, kw)  # eq. 3.8-3.10
            ct = math.cos(th)
            st = math.sin(th)
            w_sum += (sigma * ct + tau * st) * wq
            dp_sum += (tau * ct - sigma * st) * wq
            t_sum += tau * wq
            h_sum += tau * ct * wq
            r_sum += sigma * st * wq
    d_m = radius * (math.cos(thm) - cos1)  # the stress peak sits at theta_m
    p_peak = k * d_m ** n if d_m > 0.0 else 0.0
    br = width * radius
    return br * w_sum, br * dp_sum, br * radius * t_sum, br * h_sum, br * r_sum, p_peak


@kernel
def _integrals(theta1, i, k, soil, tyre, opts):
    """:func:`wong_reece_integrals` for entry angle ``theta1`` [rad] and slip ``i`` [-] with
    the parameter tuples; ``k = kc/b + kphi`` [N/m^(n+2)]."""
    return wong_reece_integrals(theta1, i, tyre.radius, tyre.width, k, soil.n, soil.c,
                                soil.phi, soil.k_shear, soil.shear_law, soil.kr, soil.kw,
                                opts.c1, opts.c2, opts.nodes, opts.weights)


@kernel
def _fill(theta1, w, dp, tq, thrust, rres, p_peak, i, direction, fade, damping_force, tyre,
          out):
    """Output row from the integrals (forces [N], torque [N m], stress [Pa]), entry angle
    [rad], slip [-], travel direction (+1/-1), standstill fade [-] and damping force [N]."""
    for q in range(out.shape[0]):
        out[q] = 0.0
    z0 = tyre.radius * (1.0 - math.cos(theta1))
    fz = w + damping_force  # eq. 4.20
    out[C.FX] = dp * fade * direction
    out[C.FZ] = fz if fz > 0.0 else 0.0
    out[C.DRIVE_TORQUE] = tq * fade * direction
    out[C.SINKAGE] = z0
    out[C.SINKAGE_STATIC] = z0
    out[C.THETA_ENTRY] = theta1
    out[C.CONTACT_LENGTH] = tyre.radius * math.sin(theta1)
    out[C.RR_EXTERNAL] = rres * fade
    out[C.RR_TOTAL] = rres * fade
    out[C.SLIP] = i
    out[C.MODE] = C.MODE_RIGID
    out[C.RUT_DEPTH_OUT] = z0
    out[C.RUT_PASSES_OUT] = 1.0
    out[C.F_CIRC] = tq / tyre.radius * fade * direction
    out[C.F_TRACTIVE] = thrust * fade * direction
    out[C.FZ_STATIC] = w
    out[C.P_MAX] = p_peak
    out[C.SUBST_RADIUS] = tyre.radius


@kernel
def _state(vx, omega, tyre, opts):
    """Travel direction (+1/-1), slip [-] (eq. 3.37) and standstill fade [-] from the hub
    speed [m/s] and spin [rad/s]."""
    direction, i = slip_state(vx, omega, tyre.rolling_radius, opts.v_eps)
    w_tread = abs(omega * tyre.rolling_radius)
    v2 = vx * vx + w_tread * w_tread
    fade = v2 / (v2 + opts.v_eps * opts.v_eps)
    return direction, i, fade


@kernel
def wong_reece_position(pen_m, pen_rate_mps, vx_mps, omega_radps, soil, tyre, opts, out):
    """Wong-Reece rigid wheel with the hub penetration ``pen_m`` [m] given; fills ``out``."""
    direction, i, fade = _state(vx_mps, omega_radps, tyre, opts)
    k = sinkage_modulus(tyre.width, soil.sinkage_law, soil.kc, soil.kphi, soil.k1, soil.k2,
                        soil.n)  # eq. 3.1 (or Reece)
    theta1 = math.acos(1.0 - min(pen_m, tyre.radius) / tyre.radius)  # contact angle, eq. 3.11
    w, dp, tq, th, rr, pk = _integrals(theta1, i, k, soil, tyre, opts)
    _fill(theta1, w, dp, tq, th, rr, pk, i, direction, fade, soil.damping * pen_rate_mps,
          tyre, out)
    out[C.SLIP_ANGLE] = 0.0


@kernel
def wong_reece_load(fz_n, vx_mps, omega_radps, soil, tyre, opts, out):
    """Wong-Reece rigid wheel under the vertical load ``fz_n`` [N]; fills ``out``."""
    direction, i, fade = _state(vx_mps, omega_radps, tyre, opts)
    k = sinkage_modulus(tyre.width, soil.sinkage_law, soil.kc, soil.kphi, soil.k1, soil.k2,
                        soil.n)  # eq. 3.1 (or Reece)
    lo = 0.0
    g_lo = -fz_n
    hi = 0.5 * math.pi * 0.95
    res = _integrals(hi, i, k, soil, tyre, opts)
    g_hi = res[0] - fz_n
    th1 = hi
    if g_hi > 0.0:
        side = 0
        for _ in range(100):
            th1 = (lo * g_hi - hi * g_lo) / (g_hi - g_lo)
            if not (th1 > lo and th1 < hi):
                th1 = 0.5 * (lo + hi)
            res = _integrals(th1, i, k, soil, tyre, opts)
            g = res[0] - fz_n
            if g > 0.0:
                hi = th1
                g_hi = g
                if side == 1:
                    g_lo *= 0.5
                side = 1
            else:
                lo = th1
                g_lo = g
                if side == -1:
                    g_hi *= 0.5
                side = -1
            if hi - lo < 1e-12 or abs(g) < 1e-8 * fz_n:
                break
    w, dp, tq, th, rr, pk = res
    _fill(th1, w, dp, tq, th, rr, pk, i, direction, fade, 0.0, tyre, out)
    out[C.SLIP_ANGLE] = 0.0
