"""Elastic tyre (or rigid wheel) on elastic/plastic soil: the compiled kernels (thesis 3.2).

Two entry points fill one output row (indices in :mod:`awdcli.terra.columns`):

* :func:`wheel_position` (vehicle): the hub penetration is given,
* :func:`wheel_load` (test rig, sweeps, static equilibrium): the vertical load is given.

Geometry (reading of eq. 3.22-3.27)
-----------------------------------
Depths are measured downwards from the undisturbed soil surface.  ``h`` is the hub
penetration (free radius minus hub height above the surface), ``z_r`` the rut bottom left
by the wheel ahead (0 on virgin soil), ``z0`` the sinkage at bottom dead centre and
``f = h - z0`` the tyre deflection.  The deformed contact contour is an arc of the
substitution circle of radius ``Rs = D/2`` whose lowest point lies below the hub at depth
``z0`` and which passes through the point where the undeformed tyre meets the rut bottom,
``x_e^2 = 2 R (h - z_r) - (h - z_r)^2``; hence ``Rs = (x_e^2 + s^2) / (2 s)`` with
``s = z0 - z_r`` (eq. 3.24-3.25; ``Rs = R`` when the tyre does not deflect).  Angles
``theta`` on this circle are measured from the horizontal as in eq. 3.26-3.29
(``theta = pi/2`` at the bottom); entry ``sin(theta_in) = 1 - s/Rs`` (eq. 3.26), exit at the
elastic rebound ``z_el = p_max / C_B`` (eq. 3.19): ``sin(theta_out) = 1 - z_el/Rs`` (eq. 3.27).

Pressures: plastic (or elastic reloading, multi-pass) in front of the bottom,
:func:`awdcli.terra.soil.loading_pressure` (eq. 3.28, 3.31); elastic unloading behind,
``p = C_B (z_el - Rs (1 - sin theta))`` (eq. 3.28).  The equilibrium between the soil
reaction (eq. 3.29-3.30 / 3.32-3.33, Gauss quadrature) and the tyre load-deflection law
(:mod:`awdcli.terra.tyre_law`) is found by a bracketed regula falsi (Anderson-Bjoerck);
:func:`wheel_position_warm` starts it from the previous solution of the same wheel (Newton
steps, then the regula falsi on the narrowed bracket), to the same tolerance.

Shear (eq. 3.36-3.43): longitudinal shear displacement along the contour
``j_x = Rs [(theta - theta_in) - (1 - i)(cos theta_in - cos theta)]`` for driven wheels and
``j_x = Rs [(1 + i)(theta - theta_in) - (cos theta_in - cos theta)]`` for braked wheels
(the same at i = 0; a locked wheel slides the horizontal distance), lateral
``j_y = (x_in - x) tan(alpha)`` (eq. 3.43); the combined displacement
``j = sqrt(j_x^2 + j_y^2)`` mobilises the shear stress of eq. 3.9 / 3.10, split along
``j_x/j`` and ``j_y/j`` (friction circle).  The shear strength is eq. 3.52 under the lugs
(share ``eps_p``, the profile factor) and eq. 3.8 between them (tread, 3.2.12).

Readings and choices
--------------------
* rigid wheel (3.11-3.16, ``TerraOptions.rigid``): the same integrals with no deflection
  (``f = 0``, ``Rs = R``): vertical force eq. 3.11, compaction resistance eq. 3.13,
  circumferential and horizontal force eq. 3.15-3.16.  By default the soil rebounds
  elastically behind the bottom (eq. 3.19, an elastic zone eq. 3.11 does not have), which
  carries part of the load and makes the wheel sink less; ``TerraOptions.rebound = False``
  ends the contact at bottom dead centre: the thesis's rigid wheel of eq. 3.11-3.16 (loam,
  0.76 x 0.25 m wheel, 6 kN: 4.50 cm with the rebound, 5.36 cm without, 4.92 cm by the
  series approximation eq. 3.12).
* eq. 3.46-3.47: the lever arm ``h(theta)`` is the longitudinal position ``x = Rs cos(theta)``
  of the contact element relative to the vertical through the hub, so ``Mz`` is the moment
  of the lateral shear about the point where ``Fx`` and ``Fy`` act (below the hub).  On soft
  soil most of the contact lies ahead of that point, so ``Mz`` has the sign of ``Fy``
  there; on firm ground the lateral shear builds towards the rear and ``Mz`` aligns.
* eq. 3.48 (slip sinkage) is read as ``z_s = (1 - eps_p) h_L |i| / (1 - |i| + delta)``: the
  negative tread share ``1 - eps_p`` transports soil out of the contact in proportion to
  the slip velocity over the travel speed; the regulariser ``delta``
  (``TerraOptions.slip_sinkage_delta``, default 0.25) keeps it finite at |i| = 1 (reference
  tyre: 0.1 cm at i = 0.5, 0.6 cm at i = 1); it removes 56 % of the unregularised z_s at
  i = 0.8 and 71 % at i = 0.9 (its effect on the maximum pull: docs/soils.md).  The extra
  compaction is added to the external rolling resistance (eq. 3.14 over the increment,
  taken on the plastic branch the soil follows: in a rut the branch shifted by the
  pre-compaction, eq. 3.31, so that a following wheel does not pay again for the depth the
  leading wheel compacted).
* tread (3.2.12): the normal pressure is computed on the envelope of the lug tips (the
  tread grooves taken as filled with soil), and only the shear strength is split by the
  profile factor ``eps_p``: eq. 3.52 under the lugs, eq. 3.8 between them.  The lug height
  enters through the slip sinkage (eq. 3.48).
* multi-pass (3.2.10): the closed forms eq. 3.49-3.50 for the additional sinkage of a
  following wheel (parabolic contact, elastic soil neglected or a hard rut) are not used;
  the following wheel solves the same vertical equilibrium with the reloading law of the
  rut (eq. 3.20-3.21, 3.31) and the pre-compaction pressure the leading wheel left.
* internal (flexing) rolling resistance ``F_Ri = k_i F_z f / R`` (k_i in ``TyreParams``).
* the vertical force is the normal pressure only (eq. 3.29); soil damping ``b dh/dt`` is
  added (eq. 4.20) and the total is clipped at zero (soil cannot pull).
* mode: elastic when the peak ground pressure a rigid wheel would exert at the same load
  (eq. 3.12 with eq. 3.1) exceeds inflation plus carcass pressure (Bekker's criterion,
  3.2.3; :mod:`awdcli.terra.tyre_mode`), rigid otherwise.  By default
  (``TerraOptions.mode_switch`` False) the mode is a diagnostic and the tyre deflects by its
  load-deflection law in both modes; with ``mode_switch`` the tyre's deflection is weighted
  by the elastic weight of the mode blend (a rigid rim below the band, the full deflection
  above it, continuous in between).
* the tyre force is the hard-surface law at the bottom deflection f; with
  ``TerraOptions.curved_contact`` at the flat-equivalent deflection of the curved contact
  (equal displaced carcass area, :mod:`awdcli.terra.tyre_mode`; 3.2.3.2).
* range: the hub penetration is capped at 0.95 R; under a load the soil cannot carry within
  that depth (wheel buried) ``wheel_load`` returns the smaller vertical force it reached.
* the elastic zone behind the bottom follows eq. 3.28 only up to the rebound ``z_el``; the
  contact therefore lies mostly ahead of the bottom dead centre.
* standstill: shear forces are faded by ``v^2 / (v^2 + v_eps^2)`` (``v^2`` the sum of the
  squared hub and tread speeds); the longitudinal rolling resistance points against the
  rolling direction ``vx + omega r_d`` (smoothed over ``v_eps``) with the factor
  ``cos(alpha)`` of eq. 3.41, the lateral part against the lateral hub velocity, so that every
  output is finite and continuous at zero speed and a wheel at rest feels no horizontal
  force.
"""

from __future__ import annotations

import math

import numpy as np

from awdcli.kernels import kernel, kernel_inline
from awdcli.terra import columns as C
from awdcli.terra.slip import slip_state
from awdcli.terra.soil import _shear_factor, loading_pressure, plastic_shift, sinkage_modulus
from awdcli.terra.params import (N_CONTACT_NODE_VALUES, N_CONTACT_SCALARS, N_WARM, WARM_ON, WARM_S,
                                 WARM_SLOPE, WARM_VALID, contact_scratch_size)
from awdcli.terra.tyre_law import radial_stiffness, tyre_deflection, tyre_force_cz
from awdcli.terra.tyre_mode import (elastic_weight, flat_equivalent_deflection,
                                    rigid_ground_pressure, tyre_ground_pressure)
from awdcli.terra.wong_reece import wong_reece_load, wong_reece_position

_HALF_PI = 0.5 * math.pi
_MAX_ITER = 80
#: Newton steps of a warm start before the regula falsi takes over
_WARM_STEPS = 3

# indices of the scratch array filled by _soil_integrals
_A_FZ = 0
_A_FRE = 1
_A_RS = 2
_A_THIN = 3
_A_THOUT = 4
_A_PMAX = 5
_A_ZEL = 6
_N_A = N_CONTACT_SCALARS
# per-node values stored after the _N_A scalars when the scratch array is long enough
# (``TerraOptions.scratch``, :func:`_scratch_size`): angle [rad], weight [rad], sin, cos [-],
# pressure [Pa]
_N_NODE_VALS = N_CONTACT_NODE_VALUES


@kernel_inline
def _scratch_size(nodes, nodes_el):
    """Length of a work space (``TerraOptions.scratch``) that stores the values of every node
    of the loading zone (``nodes``) and the elastic zone (``nodes_el``)."""
    return contact_scratch_size(nodes.shape[0], nodes_el.shape[0])


@kernel_inline
def _zone_nodes(zone, nodes, weights, nodes_el, weights_el):
    """Gauss nodes and weights of ``zone`` (0 loading, 1 elastic) and the index of its first
    node among the stored node values."""
    if zone == 0:
        return nodes, weights, 0
    return nodes_el, weights_el, nodes.shape[0]


@kernel
def _geometry_radius(s: float, hr: float, radius: float) -> float:
    """Substitution-circle radius Rs [m] (eq. 3.24-3.25)."""
    if s >= hr:
        return radius
    xe2 = 2.0 * radius * hr - hr * hr
    return (xe2 + s * s) / (2.0 * s)


@kernel
def _bekker_rigid_sinkage(fz: float, width: float, k: float, n: float, radius: float) -> float:
    """Bekker's closed-form rigid-wheel sinkage [m] (eq. 3.12).

    ``fz`` load [N], ``width`` [m], ``k = kc/b + kphi`` [N/m^(n+2)], ``n`` [-], ``radius`` [m].
    """
    return (3.0 * fz / (width * (3.0 - n) * k * math.sqrt(2.0 * radius))) ** (
        2.0 / (2.0 * n + 1.0))  # eq. 3.12


@kernel
def _zone_span(zone: int, th_in: float, th_out: float) -> float:
    """Angular span [rad] of the loading zone (0, entry to bottom) or elastic zone (1)."""
    if zone == 0:
        return _HALF_PI - th_in
    return th_out - _HALF_PI


@kernel
def _contour_point(zone, t, w, th_in, th_out, rs, sin_in, zel, k, n, cb, z_r, p_pre, z_shift):
    """One quadrature node of the contact contour.

    ``t``, ``w``: Gauss node and weight on [0, 1]; angles [rad] on the substitution circle of
    radius ``rs`` [m] from the horizontal.  Zone 0 (entry to bottom) maps the nodes by
    ``theta = th_in + span t^2``, which clusters them at the entry where the pressure rises
    as (depth)^n; zone 1 (behind the bottom) maps them linearly.  Returns the angle [rad],
    the quadrature weight [rad], ``sin(theta)`` [-] and the normal pressure [Pa]: loading
    (plastic or elastic reloading, eq. 3.28 / 3.31) in zone 0, elastic unloading from the
    rebound ``zel`` [m] in zone 1 (eq. 3.28).
    """
    span = _zone_span(zone, th_in, th_out)
    if zone == 0:
        th = th_in + span * t * t
        st = math.sin(th)
        # eq. 3.28 / 3.31
        p = loading_pressure(z_r + rs * (st - sin_in), k, n, cb, z_r, p_pre, z_shift)
        return th, 2.0 * span * t * w, st, p
    th = _HALF_PI + span * t
    st = math.sin(th)
    p = cb * (zel - rs * (1.0 - st))  # eq. 3.28 (elastic zone)
    if p < 0.0:
        p = 0.0
    return th, span * w, st, p


@kernel
def _soil_integrals(s, hr, radius, width, k, n, cb, z_r, p_pre, z_shift, rebound, nodes, weights,
                    nodes_el, weights_el, acc):
    """Soil reaction of the contact for the sinkage ``s`` [m] below the rut bottom ``z_r`` [m].

    ``hr`` [m] hub penetration below the rut bottom, ``radius``, ``width`` [m], ``k``
    [N/m^(n+2)], ``n`` [-], ``cb`` [N/m^3], ``p_pre`` [Pa], ``z_shift`` [m]; ``rebound``
    False ends the contact at the bottom (no elastic zone, ``z_el = 0``); ``nodes``,
    ``weights`` the Gauss points on [0, 1] of the loading zone, ``nodes_el``, ``weights_el``
    those of the elastic zone (:func:`awdcli.terra.params.make_options`).  Fills ``acc``
    with the vertical force [N], the compaction resistance [N], the substitution radius [m],
    the entry and exit angles [rad], the peak pressure [Pa] and the elastic rebound [m].
    When ``acc`` is long enough (:func:`_scratch_size`), the contour nodes (angle, weight, sine,
    cosine, pressure; the loading zone's, then the elastic zone's) follow, so that
    :func:`_finish` integrates the shear on the same nodes without evaluating them again.
    """
    if s <= 0.0:
        for q in range(_N_A):
            acc[q] = 0.0
        acc[_A_RS] = radius
        acc[_A_THIN] = _HALF_PI
        acc[_A_THOUT] = _HALF_PI
        return
    rs = _geometry_radius(s, hr, radius)
    sin_in = 1.0 - s / rs
    if sin_in < -1.0:
        sin_in = -1.0
    th_in = math.asin(sin_in)  # eq. 3.26 (rigid wheel: the contact angle of eq. 3.11)
    pmax = loading_pressure(z_r + s, k, n, cb, z_r, p_pre, z_shift)
    zel = pmax / cb  # eq. 3.19 / 3.21
    if zel > s:
        zel = s
    if not rebound:
        zel = 0.0  # eq. 3.11: no rebound, the contact ends at bottom dead centre
    sin_out = 1.0 - zel / rs
    th_out = math.pi - math.asin(sin_out)  # eq. 3.27
    fz = 0.0
    fre = 0.0
    keep = acc.shape[0] >= _scratch_size(nodes, nodes_el)
    for zone in range(2):
        if _zone_span(zone, th_in, th_out) <= 0.0:
            continue
        zn, zw, off = _zone_nodes(zone, nodes, weights, nodes_el, weights_el)
        for q in range(zn.shape[0]):
            th, wq, st, p = _contour_point(zone, zn[q], zw[q], th_in, th_out, rs,
                                           sin_in, zel, k, n, cb, z_r, p_pre, z_shift)
            ct = math.cos(th)
            fz += p * st * wq  # eq. 3.11 / 3.29 / 3.32
            fre += p * ct * wq  # eq. 3.13 / 3.34 / 3.35 (< 0 behind the bottom)
            if keep:
                b = _N_A + _N_NODE_VALS * (off + q)
                acc[b] = th
                acc[b + 1] = wq
                acc[b + 2] = st
                acc[b + 3] = ct
                acc[b + 4] = p
    acc[_A_FZ] = width * rs * fz  # eq. 3.30 / 3.33
    acc[_A_FRE] = width * rs * fre
    acc[_A_RS] = rs
    acc[_A_THIN] = th_in
    acc[_A_THOUT] = th_out
    acc[_A_PMAX] = pmax
    acc[_A_ZEL] = zel


@kernel
def _ab_factor(g: float, g_kept: float) -> float:
    """Anderson-Bjoerck scaling [-] of the retained end's value ``g_kept`` after step ``g``."""
    m = 1.0 - g / g_kept
    return m if m > 0.0 else 0.5


@kernel
def _illinois(target_kind, hr_or_f, fz_target, s_max, s_lo, g_lo, s_hi, g_hi, tol, radius,
              width, tyre, cz, k, n, cb, z_r, p_pre, z_shift, rebound, nodes, weights, nodes_el,
              weights_el, acc, opts, p_gcr):
    """Root s in (s_lo, s_hi] of g(s), bracketed by g(s_lo) = g_lo < 0 < g_hi = g(s_hi).

    Bracketed regula falsi with the Anderson-Bjoerck modification;
    target_kind 0: position-driven, g = Fz_soil(s; hr) - F_tyre(hr - s) (``cz`` the tyre's
    radial stiffness [N/m], :func:`awdcli.terra.tyre_law.radial_stiffness`);
    target_kind 1: load-driven, g = Fz_soil(s; s + f) - Fz_target;
    target_kind 2: position-driven with the mode switch or the curved-contact correction,
    g = :func:`_tyre_gap`;
    target_kind 3: load-driven with the curved-contact correction: as 1 with the bottom
    deflection :func:`_curved_bottom_deflection` of the flat deflection ``f``.
    The iteration runs on q = (s / s_max)^n, in which the soil force is close to linear
    (Fz ~ s^n for a flattened tyre), so that it converges in a few steps; it stops when
    ``|g| < tol`` [N] or the bracket is narrower than 1e-10 m.
    Forces [N], lengths [m]; returns (s [m], number of soil-force evaluations, secant slope
    dg/ds of the last two evaluations [N/m]).  ``acc`` holds the soil integrals at s.
    """
    side = 0
    inv_n = 1.0 / n
    q_lo = 0.0 if s_lo <= 0.0 else (s_lo / s_max) ** n
    q_hi = 1.0 if s_hi >= s_max else (s_hi / s_max) ** n
    s = s_hi
    # true values of the last two evaluations (the Anderson-Bjoerck scaling changes g_lo/g_hi)
    sa = s_lo
    ga = g_lo
    sb = s_hi
    gb = g_hi
    it = 0
    for it in range(1, _MAX_ITER + 1):
        q = (q_lo * g_hi - q_hi * g_lo) / (g_hi - g_lo)
        if not (q > q_lo and q < q_hi):
            q = 0.5 * (q_lo + q_hi)
        s = s_max * q ** inv_n
        if target_kind == 0:
            _soil_integrals(s, hr_or_f, radius, width, k, n, cb, z_r, p_pre, z_shift, rebound,
                            nodes, weights, nodes_el, weights_el, acc)
            g = acc[_A_FZ] - tyre_force_cz(hr_or_f - s, cz, tyre.a2, tyre.b2)
        elif target_kind == 2:
            _soil_integrals(s, hr_or_f, radius, width, k, n, cb, z_r, p_pre, z_shift, rebound,
                            nodes, weights, nodes_el, weights_el, acc)
            g = _tyre_gap(s, hr_or_f, tyre, cz, k, n, p_gcr, opts, acc)
        elif target_kind == 3:
            fb = _curved_bottom_deflection(s, hr_or_f, radius)
            _soil_integrals(s, s + fb, radius, width, k, n, cb, z_r, p_pre, z_shift,
                            rebound, nodes, weights, nodes_el, weights_el, acc)
            g = acc[_A_FZ] - fz_target
        else:
            _soil_integrals(s, s + hr_or_f, radius, width, k, n, cb, z_r, p_pre, z_shift,
                            rebound, nodes, weights, nodes_el, weights_el, acc)
            g = acc[_A_FZ] - fz_target
        sa = sb
        ga = gb
        sb = s
        gb = g
        # Anderson-Bjoerck: scale the retained end when the same end moves twice
        if g > 0.0:
            if side == 1:
                g_lo *= _ab_factor(g, g_hi)
            q_hi = q
            g_hi = g
            s_hi = s
            side = 1
        else:
            if side == -1:
                g_hi *= _ab_factor(g, g_lo)
            q_lo = q
            g_lo = g
            s_lo = s
            side = -1
        if abs(g) < tol or s_hi - s_lo < 1e-10:
            break
    slope = (gb - ga) / (sb - sa) if sb != sa else 0.0
    return s, it, slope


@kernel
def _position_g(s, hr, radius, tyre, cz, k, soil, z_r, p_pre, z_shift, opts, acc, p_gcr):
    """g(s) = Fz_soil(s; hr) - F_tyre(hr - s) [N] of the position-driven equilibrium (or
    :func:`_tyre_gap` with the mode switch or the curved-contact correction); fills ``acc``
    with the soil integrals at ``s``."""
    _soil_integrals(s, hr, radius, tyre.width, k, soil.n, soil.cb, z_r, p_pre, z_shift,
                    opts.rebound, opts.nodes, opts.weights, opts.nodes_el, opts.weights_el,
                    acc)
    if opts.mode_switch or opts.curved_contact:
        return _tyre_gap(s, hr, tyre, cz, k, soil.n, p_gcr, opts, acc)
    return acc[_A_FZ] - tyre_force_cz(hr - s, cz, tyre.a2, tyre.b2)


@kernel
def _tyre_gap(s, hr, tyre, cz, k, n, p_gcr, opts, acc):
    """Position-driven residual [N] with the mode switch and/or the curved-contact correction
    (:mod:`awdcli.terra.tyre_mode`): ``cz (w f_hard(Fz_soil) - f_eq)``, the tyre's deflection
    under the soil force (weighted by the elastic weight w) minus the contact's flat-equivalent
    deflection (``hr - s`` without the correction).  Increasing in ``s`` (the soil force grows,
    the deflection shrinks); ``acc`` holds the soil integrals at ``s``; ``cz`` [N/m] scales it
    to a force, ``p_gcr`` [Pa] is p_i + p_c."""
    fz = acc[_A_FZ]
    if opts.curved_contact:
        f_geo = flat_equivalent_deflection(s, hr, acc[_A_RS], tyre.radius)
    else:
        f_geo = hr - s
    w = 1.0
    if opts.mode_switch:
        w = elastic_weight(fz, tyre.width, k, n, tyre.radius, p_gcr, opts.mode_band)
    f_t = w * tyre_deflection(fz, tyre.inflation_pressure, tyre.a1, tyre.a2, tyre.b1, tyre.b2,
                              tyre.b3, tyre.max_pressure)
    return cz * (f_t - f_geo)


@kernel
def _curved_bottom_deflection(s, f_flat, radius):
    """Bottom deflection f [m] whose curved contact at sinkage ``s`` [m] below the rut bottom
    has the flat-equivalent deflection ``f_flat`` [m] (inverse of
    :func:`awdcli.terra.tyre_mode.flat_equivalent_deflection` in f, which grows with f and is
    at least f; bisection on [0, f_flat] to 1e-12 m)."""
    if f_flat <= 0.0:
        return 0.0
    lo = 0.0
    hi = f_flat
    for _ in range(60):
        mid = 0.5 * (lo + hi)
        hr = s + mid
        if flat_equivalent_deflection(s, hr, _geometry_radius(s, hr, radius), radius) < f_flat:
            lo = mid
        else:
            hi = mid
        if hi - lo < 1e-12:
            break
    return 0.5 * (lo + hi)


@kernel
def _position_sinkage(hr, radius, tyre, k, soil, z_r, p_pre, z_shift, opts, acc, warm):
    """Sinkage s [m] below the rut bottom at which soil and tyre carry the same vertical
    force, for the hub penetration ``hr`` [m] below the rut bottom; ``acc`` holds the soil
    integrals at the returned s.

    Cold start: bracket (0, hr], where g(0) = -F_tyre(hr) < 0 (:func:`_illinois`).  Warm
    start (``warm`` a row of :data:`awdcli.terra.params.TerraOptions.warm` with ``WARM_ON``
    and ``WARM_VALID`` set): Newton steps from the previous solution of the same wheel with
    its slope (updated by secants), each evaluation narrowing the bracket; as soon as both
    ends are evaluated (or after ``_WARM_STEPS`` steps, the upper end then evaluated at hr)
    the same regula falsi finishes on the narrow bracket.  Both stop at the same
    tolerance (|g| < 1e-7 F_tyre(hr) or a bracket below 1e-10 m), so they agree within it.
    """
    cz = radial_stiffness(tyre.inflation_pressure, tyre.a1, tyre.b1, tyre.b3,
                          tyre.max_pressure)
    f_full = tyre_force_cz(hr, cz, tyre.a2, tyre.b2)
    tol = 1e-7 * f_full  # relative to the force scale (tyre force at full deflection)
    n = soil.n
    width = tyre.width
    use_warm = warm.shape[0] >= N_WARM and warm[WARM_ON] > 0.5
    kind = 0
    g_lo = -f_full
    p_gcr = 0.0
    if opts.mode_switch or opts.curved_contact:
        kind = 2  # g = _tyre_gap, g(0) = -cz hr
        g_lo = -cz * hr
        if opts.mode_switch:
            p_gcr = tyre_ground_pressure(tyre)
    s_lo = 0.0
    s_hi = hr
    g_hi = 0.0
    hi_known = False
    s = hr
    slope = 0.0
    done = False
    if use_warm and warm[WARM_VALID] > 0.5 and warm[WARM_S] > 0.0 and warm[WARM_SLOPE] > 0.0:
        s = warm[WARM_S]
        if s > hr:
            s = hr
        slope = warm[WARM_SLOPE]
        s_prev = -1.0
        g_prev = 0.0
        for step in range(_WARM_STEPS):
            g = _position_g(s, hr, radius, tyre, cz, k, soil, z_r, p_pre, z_shift, opts, acc,
                            p_gcr)
            if s_prev >= 0.0 and s != s_prev:  # secant update of the slope
                sec = (g - g_prev) / (s - s_prev)
                if sec > 0.0:
                    slope = sec
            if abs(g) < tol:
                done = True
                break
            if g > 0.0:
                s_hi = s
                g_hi = g
                hi_known = True
            else:
                s_lo = s
                g_lo = g
            if hi_known and s_lo > 0.0:
                break  # bracketed on both sides by evaluations
            s_prev = s
            g_prev = g
            s_new = s - g / slope  # Newton step
            if not (s_new > s_lo and s_new < s_hi):
                s_new = 0.5 * (s + (s_lo if s_new <= s_lo else s_hi))
            s = s_new
    if not done:
        if not hi_known:
            s_hi = hr
            g_hi = _position_g(hr, hr, radius, tyre, cz, k, soil, z_r, p_pre, z_shift, opts, acc,
                               p_gcr)
            s = hr
        if g_hi > 0.0:
            s, _, sl = _illinois(kind, hr, 0.0, hr, s_lo, g_lo, s_hi, g_hi, tol, radius, width,
                                 tyre, cz, k, n, soil.cb, z_r, p_pre, z_shift, opts.rebound,
                                 opts.nodes, opts.weights, opts.nodes_el, opts.weights_el, acc,
                                 opts, p_gcr)
            if sl > 0.0:
                slope = sl
        else:
            s = hr  # no soil force: acc holds the integrals at hr
            slope = 0.0
    if use_warm:
        warm[WARM_S] = s
        warm[WARM_SLOPE] = slope
        warm[WARM_VALID] = 1.0 if (s > 0.0 and slope > 0.0) else 0.0
    return s


@kernel
def warm_start(warm, on):
    """Switch the warm start of the position-driven equilibrium on or off for every row of
    ``warm`` (:data:`awdcli.terra.params.TerraOptions.warm`) and forget the stored solutions.

    Switch it on only around loops that evaluate the wheels at slowly changing states (the
    compiled fixed-step integrator); the result then depends on the previous evaluation of
    the same wheel within the root tolerance, which a finite-difference Jacobian must not
    see.
    """
    for r in range(warm.shape[0]):
        warm[r, WARM_ON] = 1.0 if on else 0.0
        warm[r, WARM_VALID] = 0.0


@kernel
def _clear(out):
    """Zero the output row ``out``."""
    for q in range(out.shape[0]):
        out[q] = 0.0


@kernel
def _finish(h_rate, vx, vy, omega, rut_depth, rut_pressure, rut_passes, s, hr, f,
            soil, tyre, opts, k, z_r, p_pre, z_shift, acc, acc_valid, out):
    """Shear, forces and rut state once the vertical equilibrium (s, f) is known.

    ``s`` sinkage below the rut bottom [m], ``hr`` hub penetration below it [m], ``f`` tyre
    deflection [m], ``h_rate`` penetration rate [m/s]; other arguments as
    :func:`wheel_position`.

    ``acc_valid``: ``acc`` already holds the soil integrals at (s, hr) (and, when it is
    long enough, :func:`_scratch_size`, their contour nodes).
    """
    nodes = opts.nodes
    weights = opts.weights
    nodes_el = opts.nodes_el
    weights_el = opts.weights_el
    width = tyre.width
    if not acc_valid:
        _soil_integrals(s, hr, tyre.radius, width, k, soil.n, soil.cb, z_r, p_pre, z_shift,
                        opts.rebound, nodes, weights, nodes_el, weights_el, acc)
    fz_static = acc[_A_FZ]
    fre = acc[_A_FRE]
    rs = acc[_A_RS]
    th_in = acc[_A_THIN]
    th_out = acc[_A_THOUT]
    pmax = acc[_A_PMAX]
    zel = acc[_A_ZEL]
    z0 = z_r + s

    direction, i = slip_state(vx, omega, tyre.rolling_radius, opts.v_eps)
    w_tread = abs(omega * tyre.rolling_radius)
    v_sc = max(abs(vx), w_tread, opts.v_eps)
    tan_y = -vy / v_sc  # eq. 3.43 (j_y,max = l tan(alpha))
    v2 = vx * vx + vy * vy + w_tread * w_tread
    fade = v2 / (v2 + opts.v_eps * opts.v_eps)

    cos_in = math.cos(th_in)
    sin_in = math.sin(th_in)
    tanphi = math.tan(soil.phi)
    eps_p = tyre.profile_factor
    mu = tyre.mu
    f_u = 0.0
    f_h = 0.0
    f_s = 0.0
    m_z = 0.0
    stored = acc.shape[0] >= _scratch_size(nodes, nodes_el)
    for zone in range(2):
        if _zone_span(zone, th_in, th_out) <= 0.0:
            continue
        zn, zw, off = _zone_nodes(zone, nodes, weights, nodes_el, weights_el)
        for q in range(zn.shape[0]):
            if stored:
                b = _N_A + _N_NODE_VALS * (off + q)
                th = acc[b]
                wq = acc[b + 1]
                st = acc[b + 2]
                ct = acc[b + 3]
                p = acc[b + 4]
            else:
                th, wq, st, p = _contour_point(zone, zn[q], zw[q], th_in, th_out, rs,
                                               sin_in, zel, k, soil.n, soil.cb, z_r, p_pre,
                                               z_shift)
                ct = math.cos(th)
            dx = rs * (cos_in - ct)  # x_in - x
            if i >= 0.0:
                jx = rs * ((th - th_in) - (1.0 - i) * (cos_in - ct))  # eq. 3.36
            else:
                jx = rs * ((1.0 + i) * (th - th_in) - (cos_in - ct))  # eq. 3.36 (braked)
            jy = dx * tan_y  # eq. 3.43
            j = math.sqrt(jx * jx + jy * jy)
            if j <= 0.0:
                continue
            t_mc = soil.c + p * tanphi  # eq. 3.8
            t_ad = mu * p  # eq. 3.51
            t_lug = t_mc if t_mc < t_ad else t_ad  # eq. 3.52
            tau_max = eps_p * t_lug + (1.0 - eps_p) * t_mc  # tread, 3.2.12
            tau = tau_max * _shear_factor(j, soil.k_shear, soil.shear_law, soil.kr, soil.kw)
            tx = tau * jx / j
            ty = tau * jy / j
            f_u += tx * wq  # eq. 3.15 / 3.38
            f_h += tx * st * wq  # eq. 3.16 / 3.40
            f_s += ty * wq  # eq. 3.42
            m_z += rs * ct * ty * wq  # eq. 3.46-3.47, lever h = x
    scale = width * rs
    f_u *= scale * fade * direction
    f_h *= scale * fade * direction
    f_s *= scale * fade
    m_z *= scale * fade * direction

    # slip sinkage (eq. 3.48, reading in the module docstring)
    z_s = 0.0
    f_rs = 0.0
    if opts.slip_sinkage and tyre.lug_height > 0.0:
        ai = abs(i)
        z_s = (1.0 - eps_p) * tyre.lug_height * ai / (1.0 - ai + opts.slip_sinkage_delta)  # eq. 3.48
        # depth on the plastic branch the soil follows (shifted in a rut, eq. 3.31)
        zp = z0 - z_shift
        if zp < 0.0:
            zp = 0.0
        f_rs = width * k * ((zp + z_s) ** (soil.n + 1.0) - zp ** (soil.n + 1.0)) / (
            soil.n + 1.0)  # eq. 3.14 / 3.35 over the slip-sinkage increment
    f_rc = soil.rolling_resistance_correction * fz_static  # AS2TM coefficient (params doc)
    f_rext = fre + f_rs + f_rc
    if f_rext < 0.0:
        f_rext = 0.0
    e2 = opts.v_eps * opts.v_eps
    vh = math.sqrt(vx * vx + vy * vy + e2)
    cos_a = math.sqrt(vx * vx + e2) / vh  # cos(alpha), 1 when the hub is at rest
    v_roll = vx + omega * tyre.rolling_radius
    d_roll = v_roll / math.sqrt(v_roll * v_roll + e2)  # smooth direction of rolling
    rr_x = -f_rext * cos_a * d_roll  # eq. 3.41: F_R cos(alpha) against the rolling direction
    rr_y = -f_rext * vy / vh * fade  # eq. 3.44: F_R sin(alpha) against the lateral motion
    f_ri = tyre.internal_rr_factor * fz_static * f / tyre.radius
    w_signed = omega * tyre.rolling_radius
    f_ri_signed = f_ri * w_signed / math.sqrt(w_signed * w_signed + opts.v_eps * opts.v_eps)

    fz = fz_static + soil.damping * h_rate  # eq. 4.20
    if fz < 0.0:
        fz = 0.0

    out[C.FX] = f_h + rr_x  # eq. 3.41
    out[C.FY] = f_s + rr_y  # eq. 3.45
    out[C.FZ] = fz
    out[C.MZ] = m_z
    out[C.DRIVE_TORQUE] = (f_u + f_ri_signed) * tyre.rolling_radius  # eq. 3.39
    out[C.SINKAGE] = z0 + z_s
    out[C.SINKAGE_STATIC] = z0
    out[C.SINKAGE_SLIP] = z_s
    out[C.THETA_ENTRY] = _HALF_PI - th_in
    out[C.THETA_EXIT] = th_out - _HALF_PI
    out[C.CONTACT_LENGTH] = rs * (cos_in - math.cos(th_out))
    out[C.RR_EXTERNAL] = f_rext
    out[C.RR_INTERNAL] = f_ri
    out[C.RR_TOTAL] = f_rext + f_ri
    out[C.SLIP] = i
    out[C.SLIP_ANGLE] = math.atan2(-vy, abs(vx))
    out[C.MODE] = C.MODE_RIGID
    if not opts.rigid and fz_static > 0.0:
        # ground pressure a rigid wheel would exert at this load (eq. 3.12, 3.1) against
        # inflation plus carcass pressure (3.2.3, awdcli.terra.tyre_mode)
        if rigid_ground_pressure(fz_static, width, k, soil.n, tyre.radius) > \
                tyre_ground_pressure(tyre):
            out[C.MODE] = C.MODE_ELASTIC
    out[C.RUT_DEPTH_OUT] = max(z0 + z_s - zel, rut_depth)  # eq. 3.19
    out[C.RUT_PRESSURE_OUT] = soil.compaction_capability * max(pmax, rut_pressure)
    out[C.RUT_PASSES_OUT] = rut_passes + 1.0
    out[C.F_CIRC] = f_u
    out[C.F_TRACTIVE] = f_h
    out[C.FY_SHEAR] = f_s
    out[C.FY_BULLDOZE] = rr_y
    out[C.FZ_STATIC] = fz_static
    out[C.DEFLECTION] = f
    out[C.P_MAX] = pmax
    out[C.SUBST_RADIUS] = rs


@kernel
def _no_contact(rut_depth, rut_pressure, rut_passes, vx, vy, omega, tyre, opts, out):
    """Output row of a wheel in the air: no forces, slip [-] and slip angle [rad] from the hub
    velocity [m/s] and spin [rad/s], the rut state (depth [m], pressure [Pa]) passed on."""
    _clear(out)
    direction, i = slip_state(vx, omega, tyre.rolling_radius, opts.v_eps)
    out[C.SLIP] = i
    out[C.SLIP_ANGLE] = math.atan2(-vy, abs(vx))
    out[C.MODE] = C.MODE_AIR
    out[C.RUT_DEPTH_OUT] = rut_depth
    out[C.RUT_PRESSURE_OUT] = rut_pressure
    out[C.RUT_PASSES_OUT] = rut_passes
    out[C.SUBST_RADIUS] = tyre.radius
    out[C.THETA_ENTRY] = 0.0
    out[C.THETA_EXIT] = 0.0


@kernel
def _rut_terms(rut_depth, rut_pressure, soil, tyre, opts):
    """Bekker modulus k [N/m^(n+2)], rut bottom [m], pre-compaction pressure [Pa] and plastic
    shift [m] for the rut (depth [m], pressure [Pa]) left by the wheel ahead (eq. 3.20-3.21)."""
    k = sinkage_modulus(tyre.width, soil.sinkage_law, soil.kc, soil.kphi, soil.k1, soil.k2,
                        soil.n)  # eq. 3.1 (or Reece)
    if opts.multipass and rut_depth > 0.0:
        z_r = rut_depth
        p_pre = rut_pressure if rut_pressure > 0.0 else 0.0
    else:
        z_r = 0.0
        p_pre = 0.0
    z_shift = plastic_shift(k, soil.n, soil.cb, z_r, p_pre)
    return k, z_r, p_pre, z_shift


@kernel
def wheel_position(pen_m, pen_rate_mps, vx_mps, vy_mps, omega_radps, rut_depth_m,
                   rut_pressure_pa, rut_passes, soil, tyre, opts, out):
    """Position-driven tyre-soil contact of one wheel; fills ``out`` (length ``N_OUT``).

    Parameters
    ----------
    pen_m : hub penetration: free radius minus hub height above the undisturbed surface [m]
        (<= 0: wheel in the air)
    pen_rate_mps : its time derivative [m/s] (soil damping, eq. 4.20)
    vx_mps, vy_mps : hub velocity in wheel axes, forward and left [m/s]
    omega_radps : wheel spin speed, positive rolling forward [rad/s]
    rut_depth_m : depth of the rut left by the wheel ahead [m] (0: virgin soil)
    rut_pressure_pa : pre-compaction pressure left in that rut [Pa]
    rut_passes : number of previous passes [-]
    soil, tyre, opts : :class:`SoilParams`, :class:`TyreParams`, :class:`TerraOptions`
    out : float64 array of length :data:`awdcli.terra.columns.N_OUT` (filled)
    """
    wheel_position_warm(pen_m, pen_rate_mps, vx_mps, vy_mps, omega_radps, rut_depth_m,
                        rut_pressure_pa, rut_passes, soil, tyre, opts, opts.scratch[:0], out)


@kernel
def wheel_position_warm(pen_m, pen_rate_mps, vx_mps, vy_mps, omega_radps, rut_depth_m,
                        rut_pressure_pa, rut_passes, soil, tyre, opts, warm, out):
    """:func:`wheel_position` with the warm-start row ``warm`` of this wheel
    (:data:`awdcli.terra.params.TerraOptions.warm`; used when switched on by
    :func:`warm_start`, see :func:`_position_sinkage`)."""
    k, z_r, p_pre, z_shift = _rut_terms(rut_depth_m, rut_pressure_pa, soil, tyre, opts)
    radius = tyre.radius
    h = pen_m
    if h > 0.95 * radius:
        h = 0.95 * radius
    hr = h - z_r
    if not (hr > 1e-9):
        _no_contact(rut_depth_m, rut_pressure_pa, rut_passes, vx_mps, vy_mps, omega_radps,
                    tyre, opts, out)
        return
    if opts.wong_reece:
        wong_reece_position(h, pen_rate_mps, vx_mps, omega_radps, soil, tyre, opts, out)
        return
    acc = opts.scratch
    valid = False
    if opts.rigid:
        s = hr
    else:
        s = _position_sinkage(hr, radius, tyre, k, soil, z_r, p_pre, z_shift, opts, acc, warm)
        valid = True
    _finish(pen_rate_mps, vx_mps, vy_mps, omega_radps, rut_depth_m, rut_pressure_pa,
            rut_passes, s, hr, hr - s, soil, tyre, opts, k, z_r, p_pre, z_shift, acc, valid,
            out)


@kernel
def wheel_load(fz_n, vx_mps, vy_mps, omega_radps, rut_depth_m, rut_pressure_pa, rut_passes,
               soil, tyre, opts, out):
    """Load-driven tyre-soil contact of one wheel (steady state); fills ``out``.

    ``fz_n`` is the vertical load [N] (<= 0: wheel lifted); other arguments as
    :func:`wheel_position`.  The hub penetration found is ``out[SINKAGE_STATIC] +
    out[DEFLECTION]``.
    """
    k, z_r, p_pre, z_shift = _rut_terms(rut_depth_m, rut_pressure_pa, soil, tyre, opts)
    if not (fz_n > 0.0):
        _no_contact(rut_depth_m, rut_pressure_pa, rut_passes, vx_mps, vy_mps, omega_radps,
                    tyre, opts, out)
        return
    if opts.wong_reece:
        wong_reece_load(fz_n, vx_mps, omega_radps, soil, tyre, opts, out)
        return
    radius = tyre.radius
    acc = opts.scratch
    f = 0.0
    kind = 1
    n = soil.n
    if not opts.rigid:
        f = tyre_deflection(fz_n, tyre.inflation_pressure, tyre.a1, tyre.a2, tyre.b1,
                            tyre.b2, tyre.b3, tyre.max_pressure)
        if opts.mode_switch:  # 3.2.3: rigid rim below the band, hard-road deflection above
            f *= elastic_weight(fz_n, tyre.width, k, n, radius, tyre_ground_pressure(tyre),
                                opts.mode_band)
        if opts.curved_contact:
            kind = 3  # f is the flat-equivalent deflection of the curved contact
    h_max = 0.95 * radius
    if f > 0.9 * h_max:
        f = 0.9 * h_max
    s_cap = h_max - f
    # first guess from Bekker's closed form (eq. 3.12), then expand the bracket
    s_hi = _bekker_rigid_sinkage(fz_n, tyre.width, k, n, radius)
    if s_hi > s_cap:
        s_hi = s_cap
    for _ in range(60):
        fb = _curved_bottom_deflection(s_hi, f, radius) if kind == 3 else f
        _soil_integrals(s_hi, s_hi + fb, radius, tyre.width, k, n, soil.cb, z_r, p_pre,
                        z_shift, opts.rebound, opts.nodes, opts.weights, opts.nodes_el,
                        opts.weights_el, acc)
        if acc[_A_FZ] >= fz_n or s_hi >= s_cap:
            break
        s_hi = min(2.0 * s_hi + 1e-6, s_cap)
    g_hi = acc[_A_FZ] - fz_n
    if g_hi <= 0.0:
        s = s_hi  # buried to the cap: the soil cannot carry the load
    else:
        s, _, _ = _illinois(kind, f, fz_n, s_hi, 0.0, -fz_n, s_hi, g_hi, 1e-7 * fz_n, radius,
                            tyre.width, tyre, 0.0, k, n, soil.cb, z_r, p_pre, z_shift,
                            opts.rebound, opts.nodes, opts.weights, opts.nodes_el,
                            opts.weights_el, acc, opts, 0.0)
    if kind == 3:
        f = _curved_bottom_deflection(s, f, radius)  # acc holds the integrals at (s, s + f)
    _finish(0.0, vx_mps, vy_mps, omega_radps, rut_depth_m, rut_pressure_pa,
            rut_passes, s, s + f, f, soil, tyre, opts, k, z_r, p_pre, z_shift, acc, True, out)
