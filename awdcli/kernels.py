"""Compile options of the package's numerical kernels (numba).

``kernel`` compiles a function that never allocates an array, without numba's
reference-counting runtime: no array it is passed is counted on entry or released on exit.
Every array such a kernel works in is an argument or a view of one; the right-hand side's
scratch arrays are carried by the parameter tuples (``SimParams.wk``,
``VehicleParams.scratch``, ``NetworkParams.scratch``, ``TerraOptions.scratch``), sized when
the parameters are built.  The right-hand side passes tuples that hold about a hundred
arrays to its sub-models, so with the runtime every call of one of them counted each of those
arrays up and down again (two atomic operations per array per call): about a quarter of the
run time of the fixed-step integrator (``benchmarks/bench_sim.py``).

``kernel_inline`` is the same, inlined into its callers at numba's IR level.

``allocating_kernel`` compiles a kernel that allocates (the integrator's chunk and its
record buffers, the mode switches' trial copies, vectorised evaluators), with the runtime, and
``allocating_kernel_inline`` inlines one into its (allocating) callers.  The runtime is named
explicitly: a kernel without the option would take its first caller's setting.

A kernel's scratch is shared state: a parameter tuple serves one evaluation at a time, in
one thread (each study case builds its own parameters).
"""

from __future__ import annotations

import numba

kernel = numba.njit(cache=True, _nrt=False)
kernel_inline = numba.njit(cache=True, inline="always", _nrt=False)
allocating_kernel = numba.njit(cache=True, _nrt=True)
allocating_kernel_inline = numba.njit(cache=True, inline="always", _nrt=True)

__all__ = ["kernel", "kernel_inline", "allocating_kernel", "allocating_kernel_inline"]
