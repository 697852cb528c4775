"""The run directory: per-case results (the cache), summaries, figures.

Layout of ``DIR``::

    study.resolved.yaml          resolved inputs of every case and the awdcli version
    summary.csv, summary.parquet one row per case
    ratings.csv                  ratings against the reference cases
    figures/                     charts
    cases/<case-id>/timeseries.parquet (or .csv)
    cases/<case-id>/result.json  status, metrics, hash, wall time (written last)
    .awdcli.lock                 write lock: PID, host and start of the command writing
                                 the directory (empty when none does)

One command at a time writes a run directory: :meth:`RunDir.lock` takes an exclusive lock
(``flock`` on ``.awdcli.lock``, released by the kernel when the process ends, even by
SIGKILL), and a second ``run`` or ``report`` into the same directory is refused with the PID
of the one that holds it.

The summary, ratings and figures aggregate every case; when a run of a changed study starts,
the aggregates of the previous study are removed (:meth:`RunDir.remove_aggregates`), so an
interrupted rerun never leaves the old tables and charts beside the new
``study.resolved.yaml``.

A case is complete when its ``result.json`` exists: it is written, atomically, after the
time history, so a run killed at any moment leaves either a complete case or one that is
computed again.  The content hash inside ``result.json`` makes it a cache entry: a case whose
resolved inputs are unchanged is not computed again.
"""

from __future__ import annotations

import datetime as _dt
import json
import os
import socket
from contextlib import contextmanager
from pathlib import Path
from typing import Any, Iterator, Optional, Sequence

import pandas as pd

from awdcli.errors import InputError
from awdcli.outputs import file_mode, write_json, write_table
from awdcli.study.runner import CaseOutcome

RESULT = "result.json"
LOCK = ".awdcli.lock"
#: Files that aggregate all cases of a run (rewritten at the end of every run).
AGGREGATES = ("summary.csv", "summary.parquet", "ratings.csv")
#: File types of figures (``output.figure_format``).
FIGURE_SUFFIXES = (".png", ".svg", ".pdf")


class RunDir:
    """Access to one run directory."""

    def __init__(self, root: str | Path):
        self.root = Path(root)

    @property
    def cases(self) -> Path:
        return self.root / "cases"

    @property
    def figures(self) -> Path:
        return self.root / "figures"

    def case_dir(self, case_id: str) -> Path:
        return self.cases / case_id

    def timeseries_path(self, case_id: str) -> Optional[Path]:
        """The stored time history of a case (Parquet or CSV), or None."""
        for suffix in (".parquet", ".csv"):
            p = self.case_dir(case_id) / f"timeseries{suffix}"
            if p.exists():
                return p
        return None

    def read_result(self, case_id: str) -> Optional[dict[str, Any]]:
        """The stored ``result.json`` of a case, or None when absent or unreadable."""
        p = self.case_dir(case_id) / RESULT
        try:
            return json.loads(p.read_text(encoding="utf-8"))
        except (OSError, ValueError):
            return None

    def write_outcome(self, outcome: CaseOutcome, fmt: str, extra: dict[str, Any]) -> None:
        """Store a case: time history first, then ``result.json`` (the completion marker)."""
        d = self.case_dir(outcome.case_id)
        d.mkdir(parents=True, exist_ok=True)
        stale = d / RESULT
        if stale.exists():
            stale.unlink()
        ts = None
        if outcome.channels is not None:
            ts = d / f"timeseries.{fmt}"
            write_table(outcome.channels, ts)
            other = d / f"timeseries.{'csv' if fmt == 'parquet' else 'parquet'}"
            if other.exists():
                other.unlink()
        doc = {
            "case_id": outcome.case_id,
            "hash": outcome.case_hash,
            "status": outcome.status,
            "wall_time_s": outcome.wall_time_s,
            "metrics": {k: (None if v != v else v) for k, v in outcome.metrics.items()},
            "notes": outcome.notes,
            "meta": outcome.meta,
            "timeseries": None if ts is None else ts.name,
            **extra,
        }
        write_json(d / RESULT, doc)

    def load_timeseries(self, case_id: str, columns: Optional[Sequence[str]] = None) -> Optional[pd.DataFrame]:
        """A stored time history (only ``columns`` that exist, when given), or None."""
        p = self.timeseries_path(case_id)
        if p is None:
            return None
        if p.suffix == ".parquet":
            if columns is not None:
                import pyarrow.parquet as pq

                names = set(pq.read_schema(p).names)
                columns = [c for c in columns if c in names]
            return pd.read_parquet(p, columns=list(columns) if columns is not None else None)
        df = pd.read_csv(p)
        return df if columns is None else df[[c for c in columns if c in df.columns]]

    @contextmanager
    def lock(self, wait: bool = False) -> Iterator[None]:
        """Hold the directory's write lock while the block runs.

        With ``wait`` a lock held by another process is waited for (a tuning worker whose
        trial another worker is computing then reuses its cached cases).

        Raises
        ------
        InputError
            When another process holds it (naming its PID, host and start time) and ``wait``
            is not set.
        """
        import fcntl

        path = self.root / LOCK
        try:
            self.root.mkdir(parents=True, exist_ok=True)
            fd = os.open(path, os.O_RDWR | os.O_CREAT, file_mode())
        except FileExistsError:
            raise InputError("is a file, not a run directory", file=self.root) from None
        except OSError as exc:
            raise InputError(f"cannot write the run directory: {exc.strerror}", file=self.root) from None
        try:
            try:
                fcntl.flock(fd, fcntl.LOCK_EX if wait else fcntl.LOCK_EX | fcntl.LOCK_NB)
            except OSError:
                holder = os.read(fd, 512).decode("utf-8", "replace").split()
                who = " ".join(holder) if holder else "another process"
                raise InputError(f"in use by another awdcli command ({who}); wait for it to finish "
                                 "or choose another --out", file=self.root) from None
            os.ftruncate(fd, 0)
            start = _dt.datetime.now(_dt.timezone.utc).strftime("%Y-%m-%dT%H:%M:%SZ")
            os.write(fd, f"pid {os.getpid()} on {socket.gethostname()} since {start}\n".encode())
            try:
                yield
            finally:
                os.ftruncate(fd, 0)  # the file stays: unlinking it would race with a waiting opener
        finally:
            os.close(fd)  # releases the flock

    def remove_aggregates(self) -> list[Path]:
        """Delete the summary, ratings and figures (stale once the study changed)."""
        gone = [self.root / n for n in AGGREGATES if (self.root / n).exists()]
        if self.figures.is_dir():
            gone += [p for p in self.figures.iterdir() if p.suffix in FIGURE_SUFFIXES]
        for p in gone:
            p.unlink(missing_ok=True)
        return gone

    def remove_partial_files(self) -> int:
        """Delete temporary ``.*.part`` files left by a killed run; returns how many."""
        n = 0
        if self.root.exists():
            for p in self.root.rglob(".*.part"):
                try:
                    p.unlink()
                    n += 1
                except OSError:
                    pass
        return n
