"""Tyre load-deflection law on a hard surface (appendix A.1.7, Schmid's five parameters).

The thesis lists ``a1 = 10, a2 = 40, b1 = 250, b2 = 3000, b3 = 0.23`` of Schmid's (1995)
pressure-dependent law without printing it.  awdcli reads them as (the same reading as
:class:`awdcli.config.schemas.vehicle.TyreConfig`), with deflection ``d`` [m]::

    c_z(p) = a1 + b1 * (p / p_max) ** b3                         [N/m]
    F(d)   = c_z(p) * d + b2 * max(d - a2, 0)                    [N]

``a1`` carcass stiffness at zero pressure [N/m], ``b1`` air stiffness at the maximum
pressure ``p_max`` [N/m], ``b3`` pressure exponent [-], ``a2`` deflection at which the rim
bottoms [m], ``b2`` bottoming stiffness [N/m].  For the 205R16 (10 kN/m, 40 mm, 250 kN/m,
3000 kN/m, 0.23, p_max = 4 bar) the radial stiffness is 220.7 kN/m at 1.9 bar and
249.2 kN/m at 3.3 bar (expected about 200-300 kN/m).
"""

from __future__ import annotations

from awdcli.kernels import kernel



@kernel
def radial_stiffness(p_pa: float, a1: float, b1: float, b3: float, p_max: float) -> float:
    """Radial stiffness c_z [N/m] at inflation pressure ``p_pa`` [Pa]."""
    r = p_pa / p_max
    if r < 0.0:
        r = 0.0
    return a1 + b1 * r ** b3


@kernel
def tyre_force(d: float, p_pa: float, a1: float, a2: float, b1: float, b2: float, b3: float,
               p_max: float) -> float:
    """Tyre vertical force [N] at radial deflection ``d`` [m] (zero for ``d <= 0``)."""
    if d <= 0.0:
        return 0.0
    return tyre_force_cz(d, radial_stiffness(p_pa, a1, b1, b3, p_max), a2, b2)


@kernel
def tyre_force_cz(d: float, cz: float, a2: float, b2: float) -> float:
    """:func:`tyre_force` [N] at deflection ``d`` [m] for a known radial stiffness ``cz``
    [N/m] (:func:`radial_stiffness`), rim-bottoming deflection ``a2`` [m] and stiffness
    ``b2`` [N/m]."""
    if d <= 0.0:
        return 0.0
    f = cz * d
    if d > a2:
        f += b2 * (d - a2)  # rim bottoming
    return f


@kernel
def tyre_deflection(fz: float, p_pa: float, a1: float, a2: float, b1: float, b2: float,
                    b3: float, p_max: float) -> float:
    """Inverse of :func:`tyre_force`: radial deflection [m] under load ``fz`` [N]."""
    if fz <= 0.0:
        return 0.0
    cz = radial_stiffness(p_pa, a1, b1, b3, p_max)
    if fz <= cz * a2:
        return fz / cz
    return a2 + (fz - cz * a2) / (cz + b2)
