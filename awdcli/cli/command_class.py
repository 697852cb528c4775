"""The click classes every awdcli command and command group is built with.

* Help screens in plain text, as written in the source: no rich markup (units such as ``[m]``
  and profiles such as ``ramp:100:10`` would be read as style tags and emoji codes), wrapped
  at the terminal width without breaking a word at a hyphen, so that option names
  (``--drive-torque-limit``) and the examples stay whole and can be copied.
* Numbers on the command line are finite: ``inf`` and ``nan`` are usage errors (exit 2) for
  every float option and argument, whichever command declares it.
* A command that compiles numerical kernels (the first use in an installation) says so on
  stderr while it compiles (:func:`awdcli.study.progress.compile_notice`), unless it was
  asked to be quiet (a ``quiet`` parameter, ``--quiet``).

:func:`apply_command_class` gives every command and sub-group registered on an app these
classes, whoever registered them.
"""

from __future__ import annotations

import math
from typing import Any

import typer
from typer.core import TyperCommand, TyperGroup
from typer.models import DefaultPlaceholder

try:  # typer >= 0.20 vendors its own click
    from typer._click.core import Context
    from typer._click.exceptions import BadParameter
    from typer._click.formatting import HelpFormatter
except ImportError:  # pragma: no cover - older typer
    from click import BadParameter, Context, HelpFormatter

#: Stands in for "-" while a text is wrapped: a word character for the wrapper (no break), one
#: column wide, and never written to the screen.
_HOLD = "\u2011"


class WholeWordHelpFormatter(HelpFormatter):
    """Click's help formatter, wrapping at spaces only (never inside ``--an-option``)."""

    def _whole(self, write, *args: Any, **kwargs: Any) -> None:
        start = len(self.buffer)
        write(*args, **kwargs)
        self.buffer[start:] = [part.replace(_HOLD, "-") for part in self.buffer[start:]]

    def write_usage(self, prog: str, args: str = "", prefix: str | None = None) -> None:
        self._whole(super().write_usage, prog, args.replace("-", _HOLD), prefix)

    def write_text(self, text: str) -> None:
        self._whole(super().write_text, text.replace("-", _HOLD))

    def write_dl(self, rows, col_max: int = 30, col_spacing: int = 2) -> None:
        held = [tuple(cell.replace("-", _HOLD) for cell in row) for row in rows]
        self._whole(super().write_dl, held, col_max, col_spacing)


class AwdContext(Context):
    formatter_class = WholeWordHelpFormatter


def _non_finite(value: Any) -> float | None:
    """The first non-finite float in a parameter value (a number or a sequence), else None."""
    values = value if isinstance(value, (list, tuple)) else (value,)
    for v in values:
        if isinstance(v, float) and not math.isfinite(v):
            return v
    return None


def check_finite(command, ctx) -> None:
    """Raise a usage error (exit 2) for an ``inf`` or ``nan`` given to a float parameter."""
    for param in command.params:
        bad = _non_finite(ctx.params.get(param.name))
        if bad is not None:
            raise BadParameter(f"must be a finite number, got {bad}", ctx=ctx, param=param)


class AwdCommand(TyperCommand):
    context_class = AwdContext

    def parse_args(self, ctx, args):
        rest = super().parse_args(ctx, args)
        check_finite(self, ctx)
        return rest

    def invoke(self, ctx):
        from awdcli.study.progress import compile_notice

        with compile_notice(enabled=not ctx.params.get("quiet", False)):
            return super().invoke(ctx)


class AwdGroup(TyperGroup):
    context_class = AwdContext

    def parse_args(self, ctx, args):
        rest = super().parse_args(ctx, args)
        check_finite(self, ctx)
        return rest


def _unset(value: Any, default: type) -> bool:
    """True when no class of its own was chosen (typer fills in its default class)."""
    return value is None or value is default or isinstance(value, DefaultPlaceholder)


def apply_command_class(app: typer.Typer) -> None:
    """Give every command and sub-group registered on ``app`` (recursively) the awdcli classes.

    Commands and groups that chose their own class keep it.
    """
    for info in app.registered_commands:
        if _unset(info.cls, TyperCommand):
            info.cls = AwdCommand
    for group in app.registered_groups:
        sub = group.typer_instance
        if sub is None:
            continue
        if _unset(group.cls, TyperGroup) and _unset(sub.info.cls, TyperGroup):
            sub.info.cls = AwdGroup
        apply_command_class(sub)
