"""Exception types shared by every layer.

``InputError`` is raised for anything wrong with what the user gave (files, fields, flags):
the command line turns it into one line on stderr and exit code 2.  ``SimulationError`` is
raised when a well-formed case cannot be computed (solver failure); a study records it as a
failed case.  Any other exception is an internal failure (exit code 1).
"""

from __future__ import annotations


class AwdcliError(Exception):
    """Base class of the errors awdcli reports to users without a traceback."""

    exit_code = 1


class DataWarning(UserWarning):
    """A valid input or result the user should know about (an acknowledged inconsistency in a
    library file, a run that crossed a device limit); the command line prints it as one line
    ``warning: ...`` on stderr."""


class InputError(AwdcliError):
    """Bad user input: names the file, the field path and the problem.

    Parameters
    ----------
    problem : str
        What is wrong, in a few words (``"must be > 0, got -3"``).
    file : str or path-like, optional
        The input file the value came from (or ``"<command line>"``).
    field : str, optional
        Dotted field path inside the file (``"tyre.inflation_pressure_front_bar"``).
    """

    exit_code = 2

    def __init__(self, problem: str, file: object | None = None, field: str | None = None):
        self.problem = str(problem)
        self.file = None if file is None else str(file)
        self.field = field
        super().__init__(self.one_line())

    def one_line(self) -> str:
        parts = [p for p in (self.file, self.field) if p]
        where = ": ".join(parts)
        text = f"{where}: {self.problem}" if where else self.problem
        return " ".join(text.split())


class SimulationError(AwdcliError):
    """A valid case that could not be computed (integration failure and the like).

    Parameters
    ----------
    reason : str
        Why it failed.
    time_s : float, optional
        Simulation time [s] at which it failed.
    channel : str, optional
        The state or channel that went wrong (non-finite, out of range).
    """

    exit_code = 1

    def __init__(self, reason: str, time_s: float | None = None, channel: str | None = None):
        self.reason = reason
        self.time_s = time_s
        self.channel = channel
        msg = reason
        if time_s is not None:
            msg += f" at t={time_s:.4g} s"
        if channel:
            msg += f" (channel {channel})"
        super().__init__(msg)
