"""Time tables of driver inputs: piecewise-linear and zero-order-hold look-up.

Every driver input of a manoeuvre (steer angle, throttle, brake, clutch command, gear, towing
force, target speed) is held as a table of break points ``(times [s], values)``.  Between
break points the value is interpolated linearly (or held, for the gear); outside the table the
end values are held.  The functions are numba-compiled so the simulator's right-hand side can
call them.
"""

from __future__ import annotations

import numpy as np

from awdcli.kernels import kernel


@kernel
def table_linear(t: float, times: np.ndarray, values: np.ndarray) -> float:
    """Piecewise-linear value of a time table at ``t``.

    Parameters
    ----------
    t : float
        Time [s].
    times : ndarray
        Break-point times [s], non-decreasing (a repeated time gives a jump).
    values : ndarray
        Values at the break points [unit of the input].

    Returns
    -------
    float
        The interpolated value; the first/last value outside the table.
    """
    n = times.shape[0]
    if n == 0:
        return 0.0
    if t <= times[0]:
        return values[0]
    if t >= times[n - 1]:
        return values[n - 1]
    # last index i with times[i] <= t (a jump at repeated times takes the later value)
    i = np.searchsorted(times, t, side="right") - 1
    t0 = times[i]
    t1 = times[i + 1]
    if t1 <= t0:
        return values[i + 1]
    return values[i] + (values[i + 1] - values[i]) * (t - t0) / (t1 - t0)


@kernel
def table_hold(t: float, times: np.ndarray, values: np.ndarray) -> float:
    """Zero-order-hold value of a time table at ``t`` (used for the gear).

    Parameters
    ----------
    t : float
        Time [s].
    times : ndarray
        Break-point times [s], non-decreasing.
    values : ndarray
        Values held from each break point until the next [unit of the input].

    Returns
    -------
    float
        ``values[i]`` for the last ``times[i] <= t``; ``values[0]`` before the table.
    """
    n = times.shape[0]
    if n == 0:
        return 0.0
    if t < times[0]:
        return values[0]
    i = np.searchsorted(times, t, side="right") - 1
    return values[i]


def as_table(points, scale: float = 1.0) -> tuple[np.ndarray, np.ndarray]:
    """Convert ``[(t, value), ...]`` into the two float arrays of a table.

    Parameters
    ----------
    points : sequence of (float, float)
        Break points, times [s] non-decreasing.
    scale : float
        Factor applied to the values (unit conversion, e.g. degrees to radians).

    Returns
    -------
    (ndarray, ndarray)
        Times [s] and scaled values; a single ``(0, 0)`` point for an empty table.
    """
    pts = list(points)
    if not pts:
        return np.zeros(1), np.zeros(1)
    t = np.array([float(p[0]) for p in pts], dtype=np.float64)
    v = np.array([float(p[1]) * scale for p in pts], dtype=np.float64)
    return t, v


def breakpoints(*tables: tuple[np.ndarray, np.ndarray]) -> np.ndarray:
    """Sorted unique break-point times of several tables [s] (where inputs have kinks)."""
    ts = [t for t, _ in tables if t.size]
    if not ts:
        return np.zeros(0)
    return np.unique(np.concatenate(ts))
