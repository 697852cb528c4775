"""Compiling parts of a model's kernels without running them, so that two processes can share
the first compile of an installation.

The simulation calls its compiled kernels in one order (the tyres' equilibrium, the
right-hand side, the mode switches, the integrator loop, the channel sampler); on the first
run they compile one after the other. The mode-switch kernel (:func:`awdcli.sim.modes.update_modes`)
shares few callees with the right-hand side, so another process can compile it at the same
time from the argument types alone (:func:`compile_part`); numba keeps the result in its
cache, where the simulating process loads it when it gets there.
"""

from __future__ import annotations

import numba

from awdcli.sim import modes as M

#: Parts of the kernels that :func:`compile_part` compiles on their own.
PARTS = ("modes",)


def compile_part(model, part: str) -> None:
    """Compile (or load from the cache) one part of ``model``'s kernels, without calling them.

    Parameters
    ----------
    model : awdcli.sim.build.Model
        The built model of a stage (its parameter tuple and state arrays give the types).
    part : str
        One of :data:`PARTS`: ``"modes"``, the mode-switch kernel with the signature the
        integrators call it with ``(t, x, dd, P, n_ch)``.

    Raises
    ------
    ValueError
        For an unknown part.
    """
    if part == "modes":
        sig = (numba.types.float64, numba.typeof(model.x0), numba.typeof(model.dd0), numba.typeof(model.P),
               numba.typeof(model.n_ch))
        M.update_modes.compile(sig)
    else:
        raise ValueError(f"unknown kernel part {part!r}; expected one of {', '.join(PARTS)}")


__all__ = ["PARTS", "compile_part"]
