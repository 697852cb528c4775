"""Self-torque amplification (hump): pad bearing, axial plate motion, tab twist, Coulomb torque.

Thesis section 5.4.  The OCR of the pad-bearing derivation (5.44-5.57) is garbled; it is
the textbook fixed-incline slider bearing (Hamrock, Fundamentals of Fluid Film
Lubrication): a pad of length ``l`` (the tab width) with inlet film ``h1`` and outlet film
``h2`` under a sliding speed ``U`` carries, per unit depth (eq. 5.56)::

    W = 6 mu U l^2 / (h1 - h2)^2 * [ln(h1 / h2) - 2 (h1 - h2) / (h1 + h2)]

With ``h1 < h2`` (a diverging film) the same formula gives the (negative) suction.  The
Reynolds equation assumes a Newtonian film (section 5.4.1); reading used here: the film's
viscosity is the apparent viscosity of eq. 5.4 at the film's mean shear rate ``U / S_i``
(constant over the pad), at the core temperature.  ``U = w r_out`` (tip speed of the tab,
5.4.1).

How the inner plate moves axially is not written as an equation in the thesis (fig. 5.9,
5.30d).  Reading used here, with ``xi`` the plate position over the nominal gap
(``xi > 0``: towards "side 3", the outer plate facing side 2; gaps ``S1 = S (1 + xi)``,
``S2 = S (1 - xi)``), all forces per tab:

* Tab wedge (steps 1, 4): the slotted edge of height ``h_e`` plus the tab twist ``delta``
  incline the tab by ``Delta = h_e + l delta``.  Side 1 is a converging film
  (``P1 = W(S1 + Delta/2, S1 - Delta/2)``, over-pressure), side 2 a diverging one
  (suction ``P2`` of the same form).  The suction is limited by the effective vapour
  (air release) pressure: its mean cannot exceed ``p_bulk - p_v``, so side 2 contributes
  ``K_c P2`` with ``K_c = min(1, (p_bulk - p_v) l / P2)`` (eq. 5.58:
  ``P = P1 + K_c P2``).  Both push the plate towards side 3.
* Net axial force per tab ``b (P1 + K_c P2)`` (eq. 5.58, "the sum of the integrated
  pressures on its side-1 and side-2", 5.4.1): nothing else acts on the plate in 5.21-5.58.
* Centring lift (option ``centring_lift``, off by default; not in the thesis): both faces
  carry the slotted edges of the tabs and slots, a symmetric texture of depth ``h_e``; where
  the suction is vapour-limited each face would carry a net lift ``L(S) = max(0, W(S) -
  (p_bulk - p_v) l)`` pushing the plate away from it, a centring force ``L(S2) - L(S1)``.
  It holds the plates off the stop until the voids fill (the three phases of fig. 5.30),
  but it is not derived in the text and at high slip it outweighs the wedge (net force
  towards the centre while in contact), so it is only an option.
* Axial motion: the plate's inertia is negligible against the squeeze films on both
  sides (time constant ``m / c`` far below a millisecond), so the plate moves with the
  velocity at which the squeeze films over the tabs (long rectangular plate, Hamrock:
  ``c = mu b l^3 / h^3`` per face) balance the net force: ``dx/dt = F / (c1 + c2)``,
  ``d xi / dt = (dx/dt) / S``.
* Stops: contact when the leading edge touches, ``S2 - Delta/2 = h_c`` (contact film), i.e.
  ``|xi| = xi_stop = 1 - (h_e / 2 + h_c) / S``.  There the plate rests on the outer
  plate with the contact force ``F_n = max(F, 0)``.  A twisted tab cannot incline further
  than its leading edge allows: ``Delta / 2`` is capped at ``S_min - h_c``.
* Tab twist (5.78-5.88): a tab is a strip of width ``l``, thickness ``t`` and length
  ``L = r_out - r_slot``; torsional rigidity ``K G = G l t^3 / 3`` (thin strip).  The
  differential shear of its two faces gives a distributed twisting moment
  ``(tau2 - tau1) l t / 2`` per unit length, and the tip twist
  ``delta_s = int_{r_slot}^{r_out} (tau2 - tau1) l t / 2 (r - r_slot) dr / (K G)``
  (eq. 5.82-5.85).  In contact the friction ``eta F_n`` along the leading edge adds
  ``delta_c = eta F_n t L / (4 K G)`` (eq. 5.86, 5.87), total ``delta = delta_s + delta_c``
  (eq. 5.88).
* Coulomb torque (5.73-5.77): the contact force of all tabs is spread as an equivalent
  pressure over the tab annulus (eq. 5.73), ``T_c = (2/3) eta P_c pi (r_out^3 -
  r_slot^3)`` per plate (eq. 5.76), added to the viscous torque (eq. 5.77).
"""

from __future__ import annotations

import math


from awdcli.kernels import kernel
from awdcli.visco.params import UnitParams
from awdcli.visco.rheology import shear_factor
from awdcli.visco.shear import face_moments, fluid_state


@kernel
def wedge_factor(k):
    """``ln(1 + k) - 2 k / (2 + k)`` with its series for small ``|k|`` [-].

    Parameters
    ----------
    k : float
        ``h1 / h2 - 1`` [-], > -1.
    """
    if abs(k) < 1e-2:
        # sum over n >= 3 of (-1)^(n+1) (1/n - 1/2^(n-1)) k^n, to n = 10 (error < 1e-15 relative)
        acc = 0.0
        kn = k * k
        sign = 1.0
        for n in range(3, 11):
            kn *= k
            acc += sign * (1.0 / n - 1.0 / 2.0 ** (n - 1)) * kn
            sign = -sign
        return acc
    return math.log1p(k) - 2.0 * k / (2.0 + k)


@kernel
def slider_load(mu_Pas, u_mps, length_m, h_in_m, h_out_m):
    """Load per unit depth of a fixed-incline slider bearing, eq. 5.56.

    Parameters
    ----------
    mu_Pas : float
        Dynamic viscosity [Pa s].
    u_mps : float
        Sliding speed [m/s] (>= 0).
    length_m : float
        Pad length in the sliding direction [m].
    h_in_m, h_out_m : float
        Inlet and outlet film [m] (> 0); ``h_in > h_out`` converges.

    Returns
    -------
    float
        Load per unit depth [N/m]: > 0 for a converging film, < 0 (suction) for a
        diverging one, 0 for parallel films.
    """
    k = h_in_m / h_out_m - 1.0
    # eq. 5.56: W = 6 mu U l^2 / (h1 - h2)^2 [ln(h1/h2) - 2 (h1 - h2)/(h1 + h2)]
    return 6.0 * mu_Pas * u_mps * length_m**2 / h_out_m**2 * wedge_factor(k) / (k * k) if k != 0.0 else 0.0


@kernel
def torsional_rigidity(p: UnitParams):
    """K G of one tab (thin strip ``G l t^3 / 3``) [N m^2]."""
    return p.shear_modulus_Pa * p.tab_width_m * p.plate_thickness_m**3 / 3.0


@kernel
def twist_from_moments(diff_Pam2, p: UnitParams):
    """Tip twist [rad] of a tab from the difference ``diff_Pam2`` [Pa m^2] of the twist
    moments ``int tau (r - r_slot) dr`` of side 2 and side 1 (:func:`awdcli.visco.shear.face_moments`):
    moment per unit length ``(tau2 - tau1) l t / 2`` over the torsional rigidity, eq. 5.85."""
    return diff_Pam2 * p.tab_width_m * 0.5 * p.plate_thickness_m / torsional_rigidity(p)  # eq. 5.85


@kernel
def shear_twist(w_radps, s1_m, s2_m, temp_K, p: UnitParams):
    """Tip twist [rad] of a tab from the differential shear of its two faces, eq. 5.82-5.85.

    ``w_radps`` relative speed [rad/s], ``s1_m`` and ``s2_m`` the gaps of side 1 and side 2
    [m], ``temp_K`` fluid temperature [K].  The twist is > 0 when side 2 is the narrower
    (more sheared) side.
    """
    mu0, gc = fluid_state(temp_K, p.fluid)
    return shear_twist_props(w_radps, s1_m, s2_m, mu0, gc, p)


@kernel
def shear_twist_props(w_radps, s1_m, s2_m, mu0, gc, p: UnitParams):
    """:func:`shear_twist` [rad] with the fluid's zero-shear dynamic viscosity ``mu0``
    [Pa s] and critical shear rate ``gc`` [1/s] at the core temperature given."""
    m = p.fluid.slope_m
    aw = abs(w_radps)
    # eq. 5.83, 5.84: moment per unit length (tau2 - tau1) l t/2, lever (r - r_slot)
    diff = (face_moments(aw, s2_m, mu0, gc, m, p.r_in_m, p.r_slot_m, p.r_out_m, True)[2]
            - face_moments(aw, s1_m, mu0, gc, m, p.r_in_m, p.r_slot_m, p.r_out_m, True)[2])
    return twist_from_moments(diff, p)


@kernel
def coulomb_twist(contact_force_N, p: UnitParams):
    """Tip twist ``eta F_n t L / (4 K G)`` [rad] of a tab from the friction at its rubbing
    leading edge, eq. 5.86-5.87, for the contact force ``contact_force_N`` of one tab [N]
    (>= 0)."""
    length = p.r_out_m - p.r_slot_m
    return p.coulomb_friction * contact_force_N * p.plate_thickness_m * length / (4.0 * torsional_rigidity(p))


@kernel
def coulomb_torque(contact_force_N, p: UnitParams):
    """Magnitude of the Coulomb torque of all inner plates [N m], eq. 5.73-5.77, for the
    contact force ``contact_force_N`` of one tab [N] (>= 0)."""
    r1 = p.r_slot_m
    r2 = p.r_out_m
    pc = p.n_tabs * contact_force_N / (math.pi * (r2 * r2 - r1 * r1))  # eq. 5.73
    t_plate = 2.0 / 3.0 * p.coulomb_friction * pc * math.pi * (r2**3 - r1**3)  # eq. 5.76
    return p.n_inner * t_plate


@kernel
def xi_stop(p: UnitParams):
    """Plate position at which a tab's leading edge touches the outer plate [-]."""
    return 1.0 - (0.5 * p.edge_height_m + p.contact_film_m) / p.gap_m


@kernel
def axial_force(w_radps, xi, twist_rad, temp_K, p_bulk_Pa, p: UnitParams):
    """Net axial force on one tab towards side 3 and the squeeze-film damping.

    Parameters
    ----------
    w_radps : float
        Relative speed [rad/s].
    xi : float
        Plate position [-].
    twist_rad : float
        Tab twist [rad].
    temp_K : float
        Core temperature [K].
    p_bulk_Pa : float
        Bulk pressure [Pa].
    p : UnitParams

    Returns
    -------
    force_N : float
        Net axial force on one tab, > 0 towards side 3 [N].
    damping_Nspm : float
        Squeeze-film damping of one tab, both faces [N s/m].
    wedge_N : float
        Wedge part ``b (P1 + K_c P2)`` [N] (eq. 5.58); the force itself unless
        ``p.centring_lift``.
    """
    mu0, gc = fluid_state(temp_K, p.fluid)
    return axial_force_props(w_radps, xi, twist_rad, mu0, gc, p_bulk_Pa, p)


@kernel
def axial_force_props(w_radps, xi, twist_rad, mu0, gc, p_bulk_Pa, p: UnitParams):
    """:func:`axial_force` with the fluid's zero-shear dynamic viscosity ``mu0`` [Pa s] and
    critical shear rate ``gc`` [1/s] at the core temperature given."""
    m = p.fluid.slope_m
    u = abs(w_radps) * p.r_out_m
    s1 = p.gap_m * (1.0 + xi)
    s2 = p.gap_m * (1.0 - xi)
    mu1 = mu0 * shear_factor(u / s1, gc, m)  # eq. 5.4 at the film's shear rate U/h
    mu2 = mu0 * shear_factor(u / s2, gc, m)
    return axial_force_films(w_radps, xi, twist_rad, mu1, mu2, p_bulk_Pa, p)


@kernel
def axial_force_films(w_radps, xi, twist_rad, mu1, mu2, p_bulk_Pa, p: UnitParams):
    """:func:`axial_force` with the viscosities of the side-1 and side-2 films given
    (``mu1``, ``mu2`` [Pa s]: eq. 5.4 at the films' shear rate ``U / h``, ``U = |w| r_out``)."""
    u = abs(w_radps) * p.r_out_m
    l = p.tab_width_m
    b = p.r_out_m - p.r_slot_m
    s1 = p.gap_m * (1.0 + xi)
    s2 = p.gap_m * (1.0 - xi)
    delta = p.edge_height_m + l * twist_rad
    half = 0.5 * delta
    s_min = min(s1, s2)
    if half > s_min - p.contact_film_m:
        half = max(s_min - p.contact_film_m, 0.0)  # the leading edge rests on the contact film
    cap = max(p_bulk_Pa - p.vapour_pressure_Pa, 0.0) * l
    p1 = slider_load(mu1, u, l, s1 + half, s1 - half)  # eq. 5.52-5.56, side 1 converging
    p2 = -slider_load(mu2, u, l, s2 - half, s2 + half)  # side 2 diverging: suction > 0
    kc = 1.0
    if p2 > cap:
        kc = cap / p2  # eq. 5.58
    wedge = p1 + kc * p2
    force = b * wedge  # eq. 5.58
    if p.centring_lift:
        he = 0.5 * p.edge_height_m
        lift1 = max(slider_load(mu1, u, l, s1 + he, s1 - he) - cap, 0.0)
        lift2 = max(slider_load(mu2, u, l, s2 + he, s2 - he) - cap, 0.0)
        force -= b * (lift2 - lift1)
    damping = b * l**3 * (mu1 / s1**3 + mu2 / s2**3)
    return force, damping, b * wedge
