"""Named output channels of the vehicle simulation.

The compiled right-hand side fills one row of SI values per evaluation: the vehicle part at
the fixed indices below (``CH_*``, per-wheel blocks ``CH_W_* + N_W * wheel``), followed by
the drivetrain's own channels (named by the drivetrain).  :func:`channel_spec` gives the
column names (every name carries its unit, as in the interface of the simulator) and the
factor that converts each SI value into the unit of its name (rad -> deg, m/s -> km/h,
rad/s -> rpm).
"""

from __future__ import annotations

import math
from typing import NamedTuple, Sequence

import numpy as np
import pandas as pd

WHEELS = ("FL", "FR", "RL", "RR")

# body channels (SI)
CH_X = 0
CH_Y = 1
CH_Z = 2
CH_ROLL = 3
CH_PITCH = 4
CH_YAW = 5
CH_VX = 6
CH_VY = 7
CH_VZ = 8
CH_P = 9
CH_Q = 10
CH_R = 11
CH_AX = 12
CH_AY = 13
CH_SPEED = 14
CH_STEER = 15
CH_ENGINE_SPEED = 16
CH_ENGINE_TORQUE = 17
CH_THROTTLE = 18
CH_BRAKE = 19
CH_GEAR = 20
CH_CLUTCH_LOCKED = 21
CH_TOW = 22
CH_NTF_FRONT = 23
CH_NTF_REAR = 24
CH_INPUT_POWER = 25
CH_TARGET_SPEED = 26
CH_CLUTCH_CMD = 27
CH_AZ = 28
CH_LOAD_CAPACITY = 29
N_BODY_CH = 30

# per-wheel block
CH_W_STEER = 0
CH_W_FX = 1
CH_W_FY = 2
CH_W_FZ = 3
CH_W_MZ = 4
CH_W_SLIP = 5
CH_W_SLIP_ANGLE = 6
CH_W_SINKAGE = 7
CH_W_OMEGA = 8
CH_W_DRIVE_TORQUE = 9
CH_W_RR = 10
CH_W_CONTACT_LENGTH = 11
CH_W_RUT_DEPTH = 12
N_W = 13
CH_WHEEL0 = N_BODY_CH
# axle torque reactions and hub heights, four values each (FL, FR, RL, RR)
CH_AXLE_TORQUE0 = CH_WHEEL0 + 4 * N_W
CH_HUB_HEIGHT0 = CH_AXLE_TORQUE0 + 4
# energy audit (awdcli.sim.energy): powers [W] and stored energy [J]
CH_P_CONTACT = CH_HUB_HEIGHT0 + 4  # power of the tyre-soil forces on the chassis
CH_P_SOIL = CH_P_CONTACT + 1       # power the wheels' spin delivers to the soil, -sum T_soil w
CH_P_RR = CH_P_SOIL + 1            # rolling resistance power, sum R_i |v_x,i|
CH_P_AERO = CH_P_RR + 1            # power absorbed by the aerodynamic drag
CH_P_TOW = CH_P_AERO + 1           # power absorbed by the towing force
CH_P_DAMPER = CH_P_TOW + 1         # power dissipated by the suspension dampers
CH_P_REACTION = CH_P_DAMPER + 1    # power of the axle torque reactions on the body
CH_P_CLUTCH = CH_P_REACTION + 1    # clutch slip heat
CH_E_CHASSIS = CH_P_CLUTCH + 1     # kinetic + potential + spring energy of the chassis
CH_GRADE = CH_E_CHASSIS + 1        # road grade, 100 tan(inclination) [%]
N_EXTRA_CH = CH_GRADE + 1 - CH_AXLE_TORQUE0
N_VEHICLE_CH = N_BODY_CH + 4 * N_W + N_EXTRA_CH

RAD2DEG = 180.0 / math.pi
MPS2KMH = 3.6
RADPS2RPM = 60.0 / (2.0 * math.pi)

_BODY = [
    ("x_m", 1.0),
    ("y_m", 1.0),
    ("z_m", 1.0),
    ("roll_rad", 1.0),
    ("pitch_rad", 1.0),
    ("yaw_rad", 1.0),
    ("vx_mps", 1.0),
    ("vy_mps", 1.0),
    ("vz_mps", 1.0),
    ("roll_rate_radps", 1.0),
    ("pitch_rate_radps", 1.0),
    ("yaw_rate_radps", 1.0),
    ("ax_mps2", 1.0),
    ("ay_mps2", 1.0),
    ("speed_kmh", MPS2KMH),
    ("steer_deg", RAD2DEG),
    ("engine_speed_rpm", RADPS2RPM),
    ("engine_torque_Nm", 1.0),
    ("throttle", 1.0),
    ("brake", 1.0),
    ("gear", 1.0),
    ("clutch_locked", 1.0),
    ("towing_force_N", 1.0),
    ("net_tractive_force_front_N", 1.0),
    ("net_tractive_force_rear_N", 1.0),
    ("input_power_W", 1.0),
    ("target_speed_kmh", MPS2KMH),
    ("clutch_command", 1.0),
    ("az_mps2", 1.0),
    ("load_capacity_N", 1.0),
]
assert len(_BODY) == N_BODY_CH

_WHEEL = [
    ("steer_{w}_deg", RAD2DEG),
    ("Fx_{w}_N", 1.0),
    ("Fy_{w}_N", 1.0),
    ("Fz_{w}_N", 1.0),
    ("Mz_{w}_Nm", 1.0),
    ("slip_{w}", 1.0),
    ("slip_angle_{w}_deg", RAD2DEG),
    ("sinkage_{w}_m", 1.0),
    ("omega_{w}_radps", 1.0),
    ("drive_torque_{w}_Nm", 1.0),
    ("rolling_resistance_{w}_N", 1.0),
    ("contact_length_{w}_m", 1.0),
    ("rut_depth_{w}_m", 1.0),
]
assert len(_WHEEL) == N_W

_EXTRA = (
    [(f"axle_torque_{w}_Nm", 1.0) for w in WHEELS]
    + [(f"hub_height_{w}_m", 1.0) for w in WHEELS]
    + [
        ("contact_power_W", 1.0),
        ("soil_power_W", 1.0),
        ("rolling_resistance_power_W", 1.0),
        ("aero_power_W", 1.0),
        ("towing_power_W", 1.0),
        ("damper_power_W", 1.0),
        ("axle_reaction_power_W", 1.0),
        ("clutch_slip_power_W", 1.0),
        ("chassis_energy_J", 1.0),
        ("road_grade_pct", 1.0),
    ]
)
assert len(_EXTRA) == N_EXTRA_CH

#: Channels written as integers in the table (discrete values).
INTEGER_CHANNELS = {"gear", "clutch_locked"}


class ChannelSpec(NamedTuple):
    """Column names and SI-to-column-unit factors of a channel row."""

    names: list[str]
    factors: np.ndarray


def vehicle_channel_names() -> list[tuple[str, float]]:
    """Names and factors of the vehicle part of the row (indices ``0..N_VEHICLE_CH-1``)."""
    out = list(_BODY)
    for w in WHEELS:
        out.extend((n.format(w=w), f) for n, f in _WHEEL)
    out.extend(_EXTRA)
    return out


def channel_spec(extra: Sequence[tuple[str, float]] = ()) -> ChannelSpec:
    """The full channel layout: the vehicle part followed by ``extra`` (name, factor) pairs.

    Parameters
    ----------
    extra : sequence of (str, float)
        Channels appended after the vehicle part (drivetrain shafts and devices), each with the
        factor converting the SI value in the row into the unit of its name.
    """
    pairs = vehicle_channel_names() + list(extra)
    names = [n for n, _ in pairs]
    if len(set(names)) != len(names):
        dup = sorted({n for n in names if names.count(n) > 1})
        raise ValueError(f"duplicate channel names: {dup}")
    return ChannelSpec(names, np.array([f for _, f in pairs], dtype=np.float64))


def to_frame(times: np.ndarray, rows: np.ndarray, spec: ChannelSpec) -> pd.DataFrame:
    """Assemble the channel DataFrame (first column ``time_s``) from SI rows.

    Parameters
    ----------
    times : ndarray (n,)
        Sample times [s].
    rows : ndarray (n, len(spec.names))
        Channel rows in SI.
    spec : ChannelSpec
        Names and unit factors.
    """
    rows = np.asarray(rows, dtype=np.float64).reshape(len(times), len(spec.names))
    data = {"time_s": np.asarray(times, dtype=np.float64)}
    vals = rows * spec.factors[None, :]
    for j, name in enumerate(spec.names):
        col = vals[:, j]
        if name in INTEGER_CHANNELS or name.startswith("device_mode_"):
            data[name] = np.rint(col).astype(np.int64)
        else:
            data[name] = col
    return pd.DataFrame(data)
