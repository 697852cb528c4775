"""Solver settings of a case."""

from __future__ import annotations

from typing import Literal, Optional

from pydantic import Field

from awdcli.config.schemas.base import Model, Positive

METHODS = ("rk4", "RK45", "RK23", "DOP853", "LSODA", "Radau", "BDF")


class SolverConfig(Model):
    """Integration method and tolerances.

    ``rk4`` is the compiled fixed-step integrator (step ``step_s``); the others are
    ``scipy.integrate.solve_ivp`` methods using ``rtol``/``atol``.
    """

    method: Literal["rk4", "RK45", "RK23", "DOP853", "LSODA", "Radau", "BDF"] = "rk4"
    step_s: Positive = Field(0.001, le=0.1, description="fixed step of rk4 [s]")
    rtol: Positive = Field(1e-6, lt=1, description="relative tolerance of solve_ivp [-]")
    atol: Positive = Field(1e-8, description="absolute tolerance of solve_ivp [-]")
    max_step_s: Optional[Positive] = Field(None, description="largest solve_ivp step [s]")
    output_step_s: Positive = Field(0.01, description="sampling interval of the output channels [s]")
    max_duration_s: Positive = Field(600.0, description="upper limit of a manoeuvre's simulated duration [s]")
    stop_at_limit: bool = Field(
        False, description="end the result at the first visco-lock limit event (fluid temperature, housing pressure)"
    )
