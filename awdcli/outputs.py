"""Atomic writing of result files.

Every file awdcli writes goes through these functions: the content is written to a temporary
file in the same folder and renamed over the target, so an interrupted run never leaves a
truncated file that looks complete.  The file gets the permissions of a plainly created file
(``0666`` less the process umask), so colleagues sharing a library or a run directory can
read it, as they could any other file the user writes.
"""

from __future__ import annotations

import json
import math
import os
import tempfile
from contextlib import contextmanager
from pathlib import Path
from typing import Any, Iterator


def _umask() -> int:
    """The process umask (read without changing it where the system allows)."""
    try:
        with open("/proc/self/status", encoding="ascii") as fh:
            for line in fh:
                if line.startswith("Umask:"):
                    return int(line.split()[1], 8)
    except (OSError, ValueError, IndexError):
        pass
    mask = os.umask(0o022)  # elsewhere: read by setting and restoring
    os.umask(mask)
    return mask


def file_mode() -> int:
    """The permission bits of a newly created file: ``0o666`` less the umask."""
    return 0o666 & ~_umask()


@contextmanager
def atomic_path(path: str | os.PathLike) -> Iterator[Path]:
    """Yield a temporary path next to ``path``; rename it onto ``path`` on success."""
    target = Path(path)
    target.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=f".{target.name}.", suffix=".part", dir=target.parent)
    try:
        os.fchmod(fd, file_mode())  # mkstemp creates 0600; a result file is shared like any other
    finally:
        os.close(fd)
    tmp_path = Path(tmp)
    try:
        yield tmp_path
        os.replace(tmp_path, target)
    finally:
        if tmp_path.exists():
            tmp_path.unlink()


def write_text(path: str | os.PathLike, text: str) -> Path:
    """Write ``text`` to ``path`` atomically (UTF-8)."""
    with atomic_path(path) as tmp:
        tmp.write_text(text, encoding="utf-8")
    return Path(path)


def write_json(path: str | os.PathLike, data: Any) -> Path:
    """Write ``data`` as indented JSON atomically."""
    return write_text(path, json_text(data) + "\n")


def json_text(data: Any, indent: int | None = 2) -> str:
    """``data`` as strict JSON: NaN and infinities become ``null`` (JSON has no such numbers)."""
    return json.dumps(_finite(data), indent=indent, default=_json_default, allow_nan=False)


def _finite(obj: Any) -> Any:
    """A copy of ``obj`` with every non-finite float (also in numpy values) replaced by None."""
    if isinstance(obj, float):
        return obj if math.isfinite(obj) else None
    if isinstance(obj, dict):
        return {k: _finite(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [_finite(v) for v in obj]
    if type(obj).__module__ == "numpy":
        return _finite(_json_default(obj))
    return obj


def write_table(df, path: str | os.PathLike) -> Path:
    """Write a pandas DataFrame as CSV or Parquet (chosen by the suffix) atomically."""
    target = Path(path)
    with atomic_path(target) as tmp:
        if target.suffix == ".parquet":
            df.to_parquet(tmp, index=False)
        elif target.suffix == ".csv":
            df.to_csv(tmp, index=False)
        else:
            raise ValueError(f"unsupported table format {target.suffix!r} (use .csv or .parquet)")
    return target


#: Resolution of PNG figures [dots per inch]: sharp in a printed report.
FIGURE_DPI = 200


def save_figure(fig, path: str | os.PathLike, dpi: int = FIGURE_DPI) -> Path:
    """Save a matplotlib figure (PNG, SVG or PDF by suffix) atomically and close it."""
    import matplotlib.pyplot as plt

    target = Path(path)
    fmt = target.suffix.lstrip(".") or "png"
    with atomic_path(target) as tmp:
        fig.savefig(tmp, format=fmt, dpi=dpi, bbox_inches="tight")
    plt.close(fig)
    return target


def _json_default(obj: Any) -> Any:
    try:
        import numpy as np

        if isinstance(obj, np.generic):
            return obj.item()
        if isinstance(obj, np.ndarray):
            return obj.tolist()
    except ImportError:  # pragma: no cover
        pass
    if isinstance(obj, Path):
        return str(obj)
    raise TypeError(f"not JSON serialisable: {type(obj).__name__}")
