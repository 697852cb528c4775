"""The error and output contract every command follows.

* Bad input (:class:`awdcli.errors.InputError`) prints one line ``error: FILE: FIELD: problem``
  on stderr and exits with code 2, no traceback.
* A well-formed computation that fails (:class:`awdcli.errors.AwdcliError`) exits 1 with a
  short message; any other exception is an internal failure, also exit 1, with the full
  traceback only under ``awdcli --debug``.
* Machine-readable output (``--format json``) goes to stdout; messages and progress to stderr.
"""

from __future__ import annotations

import functools
import importlib
import sys
import tempfile
import traceback
import warnings
from pathlib import Path
from typing import Any, Callable, TypeVar

import typer

from awdcli.errors import AwdcliError, DataWarning, InputError

F = TypeVar("F", bound=Callable[..., Any])


def _click_modules() -> list[Any]:
    """The click implementations commands may run under: typer's own copy (typer >= 0.20
    vendors click as ``typer._click``) and the click package."""
    mods = []
    for name in ("typer._click", "click"):
        try:
            mods.append(importlib.import_module(name))
        except ImportError:  # pragma: no cover - depends on the typer version
            continue
    return mods


def current_context() -> Any:
    """The click/typer context of the running command, or None outside a command."""
    for mod in _click_modules():
        globals_mod = importlib.import_module(f"{mod.__name__}.globals")
        ctx = globals_mod.get_current_context(silent=True)
        if ctx is not None:
            return ctx
    return None


def _passthrough() -> tuple[type, ...]:
    """Exceptions click/typer handle themselves (exit codes, usage errors, aborts)."""
    out: list[type] = [typer.Exit, typer.Abort]
    for mod in _click_modules():
        exc = importlib.import_module(f"{mod.__name__}.exceptions")
        out += [getattr(exc, n) for n in ("Exit", "ClickException", "Abort") if hasattr(exc, n)]
    return tuple(out)


def debug_enabled() -> bool:
    """True when the root command was called with ``--debug``."""
    ctx = current_context()
    if ctx is None:
        return False
    root = ctx.find_root()
    return bool((root.obj or {}).get("debug", False)) if isinstance(root.obj, dict) else False


def error_line(message: str) -> None:
    """Print one ``error: ...`` line on stderr."""
    text = " ".join(str(message).split())
    print(f"error: {text}", file=sys.stderr)


def handle_errors(func: F) -> F:
    """Decorate a command so that it follows the error contract."""

    @functools.wraps(func)
    def wrapper(*args: Any, **kwargs: Any) -> Any:
        try:
            with warnings.catch_warnings():
                shown = warnings.showwarning

                def show(message, category, filename, lineno, file=None, line=None):
                    if issubclass(category, DataWarning):
                        print(f"warning: {message}", file=sys.stderr)
                    else:
                        shown(message, category, filename, lineno, file, line)

                warnings.showwarning = show
                return func(*args, **kwargs)
        except _passthrough():
            raise
        except InputError as exc:
            error_line(exc.one_line())
            raise typer.Exit(code=2) from None
        except AwdcliError as exc:
            if debug_enabled():
                traceback.print_exc()
            error_line(str(exc))
            raise typer.Exit(code=exc.exit_code) from None
        except KeyboardInterrupt:
            error_line("interrupted")
            raise typer.Exit(code=130) from None
        except Exception as exc:  # internal failure
            if debug_enabled():
                traceback.print_exc()
            hint = "" if debug_enabled() else " (run with --debug for details)"
            error_line(f"internal error: {type(exc).__name__}: {exc}{hint}")
            raise typer.Exit(code=1) from None

    return wrapper  # type: ignore[return-value]


def print_json(data: Any) -> None:
    """Write ``data`` as JSON on stdout (numpy scalars and paths converted, NaN and infinities
    as ``null``)."""
    from awdcli.outputs import json_text

    sys.stdout.write(json_text(data) + "\n")
    sys.stdout.flush()


def check_max_cases(value: int) -> None:
    """``--max-cases`` must be a positive count."""
    if value < 1:
        raise InputError(f"must be >= 1, got {value}", "<command line>", "--max-cases")


def output_folder(path: Path, option: str = "--out") -> Path:
    """Check, before any work and without creating anything, that ``path`` can be used (or
    created) as an output folder.

    Raises
    ------
    InputError
        When ``path`` or a parent exists and is not a folder, or the folder (or the nearest
        existing parent it would be created in) cannot be written to, naming the path.
    """
    p = Path(path)
    if p.exists() and not p.is_dir():
        raise InputError(f"{p} exists and is not a folder", "<command line>", option)
    existing = p
    while not existing.exists():
        if existing.parent == existing:
            break
        existing = existing.parent
    if existing.exists() and not existing.is_dir():
        raise InputError(f"cannot create the folder {p}: {existing} is not a folder", "<command line>", option)
    try:
        with tempfile.NamedTemporaryFile(dir=existing, prefix=".awdcli-write-test-"):
            pass
    except OSError as exc:
        reason = exc.strerror or type(exc).__name__
        what = f"the folder {p}" if existing == p else f"{existing} (to create {p} in)"
        raise InputError(f"cannot write to {what}: {reason}", "<command line>", option) from None
    return p
