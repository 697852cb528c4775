"""Compiling parts of a model's kernels without running them, so that two processes can share
the first compile of an installation.

The simulation calls its compiled kernels in one order (the tyres' equilibrium, the
right-hand side, the mode switches, the integrator loop, the channel sampler); on the first
run they compile one after the other. The two largest, the right-hand side
(:func:`awdcli.sim.model.rhs_eval`, with the tyre, chassis and driver kernels it calls) and the
mode switches (:func:`awdcli.sim.modes.update_modes`, with the drivetrain projections and the
stick test), can compile at the same time in two processes from the argument types alone
(:func:`compile_part`); numba keeps the results in its cache, where the simulating process
loads them. Measured on the quick start (one kind of case): 116 s of compile in one process,
the mode switches alone 75 s of it.
"""

from __future__ import annotations

import numba

from awdcli.sim import modes as M
from awdcli.sim.fixed_step import sample
from awdcli.sim.model import rhs_eval

#: Parts of the kernels that :func:`compile_part` compiles on their own: the first for the
#: process that then simulates, the others for helper processes at the same time.
PARTS = ("rhs", "modes")


def compile_part(model, part: str) -> None:
    """Compile (or load from the cache) one part of ``model``'s kernels, without calling them.

    Parameters
    ----------
    model : awdcli.sim.build.Model
        The built model of a stage (its parameter tuple and state arrays give the types).
    part : str
        One of :data:`PARTS`: ``"rhs"``, the right-hand side and the channel sampler (which
        needs nothing else), or ``"modes"``, the mode-switch kernel, each with the signature
        the integrators call them with ``(t, x, dd, P, n_ch)``.

    Raises
    ------
    ValueError
        For an unknown part.
    """
    kernels = {"rhs": (rhs_eval, sample), "modes": (M.update_modes,)}
    if part not in kernels:
        raise ValueError(f"unknown kernel part {part!r}; expected one of {', '.join(PARTS)}")
    sig = (numba.types.float64, numba.typeof(model.x0), numba.typeof(model.dd0), numba.typeof(model.P),
           numba.typeof(model.n_ch))
    for kernel in kernels[part]:
        kernel.compile(sig)


__all__ = ["PARTS", "compile_part"]
