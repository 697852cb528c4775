"""Compiling parts of a model's kernels without running them, so that two processes can share
the first compile of an installation.

The simulation calls its compiled kernels in one order (the tyres' first guess, the
right-hand side for the static equilibrium, then the fixed-step loop, or the variable-step
integrator's right-hand side and mode switches); on the first run they compile one after the
other. numba compiles a kernel with every kernel it calls linked in, so the
right-hand side, the largest, is compiled once for each kernel called from Python that calls
it: the right-hand side itself (:func:`awdcli.sim.model.rhs_eval`, for the static equilibrium
and the variable-step integrator), the mode switches of the variable-step integrator
(:func:`awdcli.sim.modes.update_modes`) and the fixed-step loop
(:func:`awdcli.sim.fixed_step.rk4_chunk`, which applies the mode switches itself and inlines
its steps, the stick test and the mode update). Two parts compile at the same time in two
processes from the argument types alone (:func:`compile_part`); numba keeps the results in its
cache, where the simulating process loads them:

* ``"rhs"``: the right-hand side, compiled by the process that then simulates;
* ``"modes"``: for the fixed-step integrator the small kernels its loop calls besides the
  right-hand side (the clutch's zero crossing, the driver's shift and load
  updates, the driveline projection, the units' mode switch, the tyres' warm start), for a
  variable-step integrator :func:`awdcli.sim.modes.update_modes` (which links a copy of the
  right-hand side); for both the tyres' load-driven contact of the static equilibrium's first
  guess.

Measured on the quick start (one kind of case, fixed step, one process): the right-hand side
39 s, the small kernels of the loop about 10 s, the loop 21 s with them.
"""

from __future__ import annotations

import numba
import numpy as np

from awdcli.sim import driver as D
from awdcli.sim import modes as M
from awdcli.sim.model import rhs_eval
from awdcli.terra.columns import N_OUT
from awdcli.terra.contact import warm_start, wheel_load

#: Parts of the kernels that :func:`compile_part` compiles on their own: the first for the
#: process that then simulates, the others for helper processes at the same time.
PARTS = ("rhs", "modes")


def part_kernels(model, part: str, method: str = "rk4") -> list:
    """The kernels of one part (:data:`PARTS`) and the signatures the simulation calls them
    with, as ``(kernel, signature)`` pairs.

    Parameters
    ----------
    model : awdcli.sim.build.Model
        The built model of a stage (its parameter tuple and state arrays give the types).
    part : str
        ``"rhs"`` or ``"modes"`` (module docstring).
    method : str
        The solver's method: ``"rk4"`` (the fixed-step loop) or a ``solve_ivp`` method.

    Raises
    ------
    ValueError
        For an unknown part.
    """
    f8, i8, b1 = numba.types.float64, numba.types.int64, numba.types.boolean
    X, DD, P = numba.typeof(model.x0), numba.typeof(model.dd0), numba.typeof(model.P)
    base = (f8, X, DD, P, numba.typeof(model.n_ch))
    if part == "rhs":
        return [(rhs_eval, base)]
    if part != "modes":
        raise ValueError(f"unknown kernel part {part!r}; expected one of {', '.join(PARTS)}")
    # the tyres' load-driven contact of the static equilibrium's first guess
    tyre = [(wheel_load, (f8,) * 7 + (numba.typeof(model.P.soil), numba.typeof(model.P.tyre_f),
                                      numba.typeof(model.P.topt), numba.typeof(np.zeros(N_OUT))))]
    drv = numba.typeof(model.P.drv)
    if method != "rk4":
        # the mode update at events, and the end of a shift phase or load hold, which the
        # variable-step integrator asks for between its segments
        return tyre + [(M.update_modes, base), (D.driver_next_time, (DD, drv))]
    warm = numba.typeof(model.P.topt.warm)
    return tyre + [
        (M.clutch_crossing, (X, DD, P, X, f8, f8)),
        (M.driver_gear, (f8, DD, P)),
        (M.project_driveline, (X, P, i8, b1)),
        (M.project_driveline, (X, P, i8, numba.types.literal(True))),  # the stick test's
        (M.update_unit_modes, (X, X, numba.typeof(model.P.visco), P)),
        (D.driver_update, (f8, DD, f8, drv)),
        (D.load_update, (f8, DD, b1, f8, f8, drv)),
        (warm_start, (warm, numba.types.literal(True))),
        (warm_start, (warm, numba.types.literal(False))),
    ]


def compile_part(model, part: str, method: str = "rk4") -> None:
    """Compile (or load from the cache) one part of ``model``'s kernels, without calling them.

    Parameters as :func:`part_kernels`.

    Raises
    ------
    ValueError
        For an unknown part.
    """
    for kernel, sig in part_kernels(model, part, method):
        kernel.compile(sig)


__all__ = ["PARTS", "compile_part", "part_kernels"]
