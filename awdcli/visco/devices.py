"""Visco-lock devices in the driveline: which relative speed the unit sees and the torque split.

Thesis section 6.1.  Each function is pure and numba-compiled; the unit torque ``T_v``
comes from :func:`awdcli.visco.unit.unit_rhs` evaluated at the relative speed the
``*_relative_speed`` function returns.  Sign convention: ``T_v`` has the sign of that
relative speed and acts against it (it takes torque from the faster member and gives it
to the slower one).

* Viscous coupling transmission between two shafts (eq. 6.27): ``T_v = F(w_a - w_b)``;
  shaft a receives ``-T_v``, shaft b ``+T_v``.
* Viscous LSD, shaft-to-carrier (eq. 6.1-6.5): the unit sits between the right side gear
  and the carrier, relative speed ``w_R - w_c = (w_R - w_L) / 2``.  Force balance of the
  side gears ``T_R + T_L = T_in`` (6.1), moment balance ``T_L - T_R = T_v`` (6.2):
  ``T_R = (T_in - T_v) / 2``, ``T_L = (T_in + T_v) / 2`` (6.3, 6.4).
* Viscous LSD, shaft-to-shaft (eq. 6.6-6.12): the unit sits between the two side gears,
  relative speed ``w_R - w_L``; ``T_R + T_L = T_in`` (6.6), ``T_L + T_v = T_R - T_v``
  read as ``T_L - T_R = 2 T_v`` (6.7): ``T_R = T_in / 2 - T_v``, ``T_L = T_in / 2 + T_v``
  (6.8-6.10).  For a linear unit (``T_v = K dw``) the torque bias at the same wheel speeds is
  four times the shaft-to-carrier one (twice the speed, twice the lever); for the strongly
  shear-thinning silicone units (``T_v ~ dw^(1+m)``) it is ``2^(2+m)`` times (2.2 for LSD II, 3.1 for the VC fluid),
  the thesis's "approximately three times".
* Planetary centre differential (eq. 6.13-6.21): sun to the front axle, ring to the rear
  axle, carrier driven.  Kinematics ``(1 + k) w_c = w_s + k w_r`` with ``k = R_r / R_s``
  (6.17); static split ``T_r / T_s = k`` (6.18), i.e. front : rear = 1 : k, split ratio
  ``xi = T_front / T_rear = 1 / k`` (6.19) and ``T_front = xi / (1 + xi) T_in``,
  ``T_rear = 1 / (1 + xi) T_in`` (6.20, 6.21).  An optional viscous unit between sun and
  ring (relative speed ``w_s - w_r``) moves ``T_v`` from front to rear; with ``xi = 1`` this
  is the shaft-to-shaft differential.

Each device is also one compiled call of its shaft speeds and the unit state
(``vc_rhs``, ``lsd_stc_rhs``, ``lsd_sts_rhs``, ``planetary_rhs``): it evaluates
:func:`~awdcli.visco.unit.unit_rhs` at the device's relative speed, fills the unit's state
derivatives and channels, and returns the shaft torques.  Their arguments: shaft speeds
[rad/s], input torque on the carrier ``t_in_Nm`` [N m], the unit state ``x_unit``, its
:class:`~awdcli.visco.params.UnitParams` ``p``, and the output arrays ``out_dx`` (state
derivatives [per s]) and ``out_channels`` (unit channels).
"""

from __future__ import annotations


from awdcli.kernels import kernel
from awdcli.visco.unit import unit_rhs


@kernel
def vc_relative_speed(w_a_radps, w_b_radps):
    """Relative speed across a viscous coupling between shafts a and b, eq. 6.27 [rad/s]."""
    return w_a_radps - w_b_radps  # eq. 6.27


@kernel
def vc_torques(t_unit_Nm):
    """Torques on shafts a and b from a viscous coupling (eq. 6.27).

    Parameters
    ----------
    t_unit_Nm : float
        Unit torque at ``w_a - w_b`` [N m].

    Returns
    -------
    tuple of float
        ``(-T_v, +T_v)`` on shafts a and b [N m].
    """
    return -t_unit_Nm, t_unit_Nm  # eq. 6.27


@kernel
def lsd_stc_relative_speed(w_left_radps, w_right_radps):
    """Relative speed of a shaft-to-carrier unit: right side gear minus carrier [rad/s]."""
    w_carrier = 0.5 * (w_left_radps + w_right_radps)
    return w_right_radps - w_carrier  # eq. 6.11


@kernel
def side_gear_split(t_in_Nm, bias_Nm):
    """Side-gear torques ``(T_left, T_right)`` [N m] of a differential.

    Force balance ``T_L + T_R = T_in`` (eq. 6.1, 6.6) and moment balance
    ``T_L - T_R = bias`` (eq. 6.2, 6.7) for the input torque ``t_in_Nm`` on the carrier [N m]
    and the torque bias ``bias_Nm`` [N m] the viscous unit imposes.
    """
    return 0.5 * (t_in_Nm + bias_Nm), 0.5 * (t_in_Nm - bias_Nm)  # eq. 6.1 + 6.2, 6.6 + 6.7


@kernel
def lsd_stc_split(t_in_Nm, t_unit_Nm):
    """``(T_left, T_right)`` [N m] of a shaft-to-carrier viscous LSD, eq. 6.1-6.5.

    ``t_in_Nm`` input torque on the carrier [N m], ``t_unit_Nm`` unit torque at
    :func:`lsd_stc_relative_speed` [N m]; bias ``T_L - T_R = T_v`` (eq. 6.2).
    """
    return side_gear_split(t_in_Nm, t_unit_Nm)  # eq. 6.3, 6.4


@kernel
def lsd_sts_relative_speed(w_left_radps, w_right_radps):
    """Relative speed of a shaft-to-shaft unit: right minus left side gear [rad/s]."""
    return w_right_radps - w_left_radps  # eq. 6.12


@kernel
def lsd_sts_split(t_in_Nm, t_unit_Nm):
    """``(T_left, T_right)`` [N m] of a shaft-to-shaft viscous LSD, eq. 6.6-6.10.

    ``t_in_Nm`` input torque on the carrier [N m], ``t_unit_Nm`` unit torque at
    :func:`lsd_sts_relative_speed` [N m]; bias ``T_L - T_R = 2 T_v`` (eq. 6.7).
    """
    return side_gear_split(t_in_Nm, 2.0 * t_unit_Nm)  # eq. 6.8, 6.9


@kernel
def planetary_carrier_speed(w_sun_radps, w_ring_radps, ring_to_sun):
    """Carrier speed of a single-pinion planetary set, eq. 6.17 [rad/s].

    Parameters
    ----------
    w_sun_radps, w_ring_radps : float
        Sun and ring speeds [rad/s].
    ring_to_sun : float
        ``k = R_r / R_s`` [-] (> 0).
    """
    return (w_sun_radps + ring_to_sun * w_ring_radps) / (1.0 + ring_to_sun)  # eq. 6.17


@kernel
def planetary_relative_speed(w_sun_radps, w_ring_radps):
    """Relative speed of a viscous unit between sun and ring [rad/s]."""
    return w_sun_radps - w_ring_radps


@kernel
def planetary_split(t_in_Nm, split_ratio, t_unit_Nm):
    """Front (sun) and rear (ring) torques of a planetary centre differential, eq. 6.18-6.21.

    Parameters
    ----------
    t_in_Nm : float
        Input torque on the carrier [N m].
    split_ratio : float
        ``xi = T_front / T_rear`` of the gearing (eq. 6.19; 38:62 -> 0.619) [-].
    t_unit_Nm : float
        Torque of the viscous unit at :func:`planetary_relative_speed` (0 without one) [N m].

    Returns
    -------
    tuple of float
        ``(T_front, T_rear)`` [N m].
    """
    t_front = split_ratio / (1.0 + split_ratio) * t_in_Nm - t_unit_Nm  # eq. 6.20
    t_rear = 1.0 / (1.0 + split_ratio) * t_in_Nm + t_unit_Nm  # eq. 6.21
    return t_front, t_rear


def split_ratio_from_gears(ring_to_sun: float) -> float:
    """Static split ratio ``xi = T_front / T_rear = 1 / k`` of a planetary set, eq. 6.18 [-]."""
    if not ring_to_sun > 0.0:
        raise ValueError(f"ring_to_sun: must be > 0, got {ring_to_sun!r}")
    return 1.0 / ring_to_sun  # eq. 6.18, 6.19


@kernel
def vc_rhs(w_a_radps, w_b_radps, x_unit, p, out_dx, out_channels):
    """Viscous coupling between shafts a and b: ``(T_a, T_b)`` [N m] (eq. 6.27)."""
    return vc_torques(unit_rhs(vc_relative_speed(w_a_radps, w_b_radps), x_unit, p, out_dx, out_channels))


@kernel
def lsd_stc_rhs(w_left_radps, w_right_radps, t_in_Nm, x_unit, p, out_dx, out_channels):
    """Shaft-to-carrier viscous LSD: ``(T_left, T_right)`` [N m] (eq. 6.1-6.5, 6.11)."""
    dw = lsd_stc_relative_speed(w_left_radps, w_right_radps)
    return lsd_stc_split(t_in_Nm, unit_rhs(dw, x_unit, p, out_dx, out_channels))


@kernel
def lsd_sts_rhs(w_left_radps, w_right_radps, t_in_Nm, x_unit, p, out_dx, out_channels):
    """Shaft-to-shaft viscous LSD: ``(T_left, T_right)`` [N m] (eq. 6.6-6.12)."""
    dw = lsd_sts_relative_speed(w_left_radps, w_right_radps)
    return lsd_sts_split(t_in_Nm, unit_rhs(dw, x_unit, p, out_dx, out_channels))


@kernel
def planetary_rhs(w_sun_radps, w_ring_radps, t_in_Nm, split_ratio, x_unit, p, out_dx, out_channels):
    """Planetary centre differential with a viscous unit between sun and ring:
    ``(T_front, T_rear)`` [N m] (eq. 6.13-6.21); ``split_ratio`` is ``xi`` of eq. 6.19 [-]."""
    dw = planetary_relative_speed(w_sun_radps, w_ring_radps)
    return planetary_split(t_in_Nm, split_ratio, unit_rhs(dw, x_unit, p, out_dx, out_channels))
