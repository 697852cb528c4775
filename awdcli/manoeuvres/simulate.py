"""Simulate one case: its manoeuvre compiled into stages, then integrated.

``run_case(case, progress=None) -> SimResult`` is the default case runner of a study
(``awdcli.manoeuvres.simulate:run_case``); ``check_case(case)`` (also ``run_case.check``) is
its pre-check: everything ``run_case`` checks before integrating, without integrating;
``warm_up(case)`` (also ``run_case.warm_up``) loads the compiled kernels a case uses, compiling
them on their first use in an installation, by simulating a few steps of it, and
``warm_up_key(case)`` says which cases share their kernels; ``warm_up_part(case, part)``
compiles one of the parts ``run_case.warm_up_parts`` of those kernels without simulating, so that
another process can compile it while the first one warms up.
"""

from __future__ import annotations

import dataclasses
import time
from typing import Callable, Optional

from awdcli.manoeuvres.plan import plan_manoeuvre
from awdcli.sim.result import SimResult
from awdcli.sim.build import build_model
from awdcli.sim.precompile import PARTS, compile_part
from awdcli.sim.run import run_stages


def run_case(case, progress: Optional[Callable[[float, float], None]] = None) -> SimResult:
    """Simulate one resolved case: plan its manoeuvre, then run the stages.

    ``case`` is a resolved case (vehicle, soil, layout, devices/fluids, manoeuvre, solver);
    ``progress(done_s, total_s)`` an optional callback in simulated seconds (summed over the
    stages).  Returns the :class:`SimResult` of :func:`awdcli.sim.run.run_stages` (``channels``,
    first column ``time_s``, and ``meta``); raises :class:`awdcli.errors.InputError` for
    manoeuvre parameters the vehicle cannot drive and :class:`awdcli.errors.SimulationError`
    when the integration fails (reason, time, channel or state).
    """
    t_wall = time.perf_counter()
    stages = plan_manoeuvre(case.manoeuvre, case.vehicle)
    return run_stages(case, stages, progress, t_wall=t_wall)


def check_case(case) -> None:
    """Check that ``case`` can be simulated, without simulating it.

    Plans the manoeuvre (speeds, gears and steer angles the vehicle can drive) and builds the
    physical parameters of every stage (positive-definite inertia, axle loads, drivetrain,
    devices, tyres, soil), as :func:`run_case` does before it integrates.

    Raises
    ------
    awdcli.errors.InputError
        For the first problem found.
    """
    for stage in plan_manoeuvre(case.manoeuvre, case.vehicle):
        build_model(case, stage)


#: Simulated time of the warm-up run [s]: a few output samples, every kernel called once.
WARM_UP_S = 0.02


def warm_up(case) -> None:
    """Load the compiled kernels ``case`` needs (compiling them if this is the first run).

    Simulates the first stage of the case's manoeuvre for :data:`WARM_UP_S` with the case's
    solver, which calls every kernel of the simulation, so that a study can compile them once,
    visibly, before its cases run (and before their timings start).

    Raises
    ------
    awdcli.errors.AwdcliError
        As :func:`run_case` would for this case.
    """
    stages = plan_manoeuvre(case.manoeuvre, case.vehicle)
    first = dataclasses.replace(stages[0], duration_s=min(float(stages[0].duration_s), WARM_UP_S))
    run_stages(case, [first])


def warm_up_key(case) -> tuple:
    """What the compiled kernels of ``case`` depend on: the solver and the number of visco
    units of the drivetrain (which changes the types of the parameter tuples the kernels take;
    the layout codes O-O-O, O-L-O, FWD share their kernels, as do O-VC-O, O-SS-O and O-SC-O).

    Cases with equal keys run the same kernels, so a study warms up one case per key.
    """
    return (str(case.solver.method), len(case.layout.visco_positions()))


def warm_up_part(case, part: str) -> None:
    """Compile (or load) one part (:data:`awdcli.sim.precompile.PARTS`) of the kernels of
    ``case`` from the argument types of its first stage, without simulating.

    Raises
    ------
    awdcli.errors.AwdcliError
        As :func:`check_case` would for this case.
    """
    stages = plan_manoeuvre(case.manoeuvre, case.vehicle)
    compile_part(build_model(case, stages[0]), part, str(case.solver.method))


run_case.check = check_case  # type: ignore[attr-defined]
run_case.warm_up_part = warm_up_part  # type: ignore[attr-defined]
run_case.warm_up_parts = PARTS  # type: ignore[attr-defined]
run_case.warm_up = warm_up  # type: ignore[attr-defined]
run_case.warm_up_key = warm_up_key  # type: ignore[attr-defined]

__all__ = ["run_case", "check_case", "warm_up", "warm_up_key", "warm_up_part"]
