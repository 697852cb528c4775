"""Rigid/elastic operating mode of a tyre on soft soil and the curved-contact correction
(thesis 3.2.3, 2.2).

Mode criterion (Bekker; thesis ch. 2.2, eq. 2.4)
------------------------------------------------
A tyre runs in the elastic mode (flattened contact) when the ground pressure a rigid wheel
of the same size would exert at the same load exceeds the pressure the tyre itself exerts,
inflation plus carcass pressure ``p_gcr = p_i + p_c``; otherwise it behaves as a rigid rim.
The rigid-wheel pressure is taken at the bottom of Bekker's rigid wheel,
``p_rig = k z_312^n`` (eq. 3.12, 3.1).  Reading of ``p_c`` (the thesis names it without a
formula): the air and the carcass carry the load in proportion to their shares of the
radial stiffness ``c_z = a1 + b1 (p/p_max)^b3`` (:mod:`awdcli.terra.tyre_law`), on the same
contact area, so ``p_c / p_i = a1 / (c_z - a1)`` and ``p_gcr = p_i c_z / (c_z - a1)``
(205R16 at 1.9 bar: 199 kPa).

Blend: the tyre's deflection under a load is ``w f_hard(F)`` with the elastic weight
``w = S(1/2 + ln(p_rig / p_gcr) / band)``, ``S`` the smoothstep ``3u^2 - 2u^3`` clipped to
[0, 1]: a rigid rim (no deflection) below the band, the full hard-surface deflection above
it, continuous and monotone in between (``p_rig`` grows with the load, ``p_gcr`` does not
depend on it).

Curved-contact correction (3.2.3.2)
-----------------------------------
The thesis states that the hard-road tyre reaction "must be modified" for the curved soft-soil
contact without giving the modification.  Reading used: the tyre reaction depends on the
cross-section of the carcass the ground pushes in.  On a hard road a bottom deflection ``f``
cuts the circular segment of sagitta ``f`` off the free circle; on soft soil the carcass is
pushed in by the area between the free circle and the substitution arc, both below the rut
bottom (the circle's segment of sagitta ``hr`` minus the arc's segment of sagitta ``s``, same
chord).  The corrected reaction is the hard-road force at the flat deflection ``f_eq`` with
the same segment area.  Because the curved contact deforms the carcass over a longer arc,
``f_eq > f`` (parabolic contact: ``f_eq = f (hr/f)^(1/3)``): on soft soil the tyre deflects
less at the bottom than on a hard road under the same load.
"""

from __future__ import annotations

import math


from awdcli.kernels import kernel
from awdcli.terra.tyre_law import radial_stiffness


@kernel
def tyre_ground_pressure(tyre) -> float:
    """Inflation plus carcass pressure p_i + p_c [Pa] of ``tyre`` (reading in the module doc)."""
    p = tyre.inflation_pressure
    if p <= 0.0:
        return 0.0
    cz = radial_stiffness(p, tyre.a1, tyre.b1, tyre.b3, tyre.max_pressure)
    air = cz - tyre.a1
    if air <= 0.0:
        return 0.0
    return p * cz / air


@kernel
def rigid_ground_pressure(fz: float, width: float, k: float, n: float, radius: float) -> float:
    """Peak ground pressure [Pa] of Bekker's rigid wheel under ``fz`` [N] (eq. 3.12, 3.1);
    ``width``, ``radius`` [m], ``k`` [N/m^(n+2)], ``n`` [-]."""
    if fz <= 0.0:
        return 0.0
    z = (3.0 * fz / (width * (3.0 - n) * k * math.sqrt(2.0 * radius))) ** (
        2.0 / (2.0 * n + 1.0))  # eq. 3.12
    return k * z ** n  # eq. 3.1


@kernel
def elastic_weight(fz: float, width: float, k: float, n: float, radius: float, p_gcr: float,
                   band: float) -> float:
    """Elastic weight w in [0, 1] of the mode blend at the load ``fz`` [N] (module doc);
    ``p_gcr`` [Pa] from :func:`tyre_ground_pressure`, ``band`` [-] the width of the blend in
    ln(p_rig / p_gcr)."""
    if p_gcr <= 0.0:
        return 1.0
    p_rig = rigid_ground_pressure(fz, width, k, n, radius)
    if p_rig <= 0.0:
        return 0.0
    u = 0.5 + math.log(p_rig / p_gcr) / band
    if u <= 0.0:
        return 0.0
    if u >= 1.0:
        return 1.0
    return u * u * (3.0 - 2.0 * u)


@kernel
def _segment_area(r: float, half_chord: float, sag: float) -> float:
    """Area [m^2] of the circular segment of radius ``r`` [m] with half chord ``half_chord``
    [m] and sagitta ``sag`` [m] (a series for flat segments, free of cancellation)."""
    if sag <= 0.0 or half_chord <= 0.0:
        return 0.0
    th = math.atan2(half_chord, r - sag)  # half the angle of the segment
    if th < 0.05:
        t2 = th * th
        # th - sin(2 th)/2 = (2/3) th^3 - (2/15) th^5 + (4/315) th^7 - ...
        return r * r * th * t2 * (2.0 / 3.0 - t2 * (2.0 / 15.0 - t2 * (4.0 / 315.0)))
    return r * r * (th - math.sin(th) * math.cos(th))


@kernel
def flat_equivalent_deflection(s: float, hr: float, rs: float, radius: float) -> float:
    """Curved-contact correction: hard-road deflection f_eq [m] that cuts the same carcass
    area as the soft-soil contact (module doc).

    ``s`` sinkage below the rut bottom [m], ``hr`` hub penetration below it [m], ``rs``
    substitution radius [m] (eq. 3.24-3.25), ``radius`` free radius [m].
    """
    if hr <= 0.0:
        return 0.0
    if s >= hr:
        return 0.0
    xe2 = 2.0 * radius * hr - hr * hr
    if xe2 <= 0.0:
        return hr - s
    xe = math.sqrt(xe2)
    area = _segment_area(radius, xe, hr)
    if s > 0.0:
        area -= _segment_area(rs, xe, s)
    if area <= 0.0:
        return 0.0
    # invert area(f) = segment of the free circle with sagitta f: Newton from the parabola
    f = (0.75 * area / math.sqrt(2.0 * radius)) ** (2.0 / 3.0)
    for _ in range(8):
        h2 = 2.0 * radius * f - f * f
        if h2 <= 0.0:
            break
        half = math.sqrt(h2)
        step = (_segment_area(radius, half, f) - area) / (2.0 * half)  # dA/df = chord
        f -= step
        if f <= 0.0:
            f = 1e-12
        if abs(step) < 1e-13:
            break
    return f
