"""Gradeability: the steepest grade climbed at a steady crawl, and what limits it.

The ``gradeability`` manoeuvre (:mod:`awdcli.manoeuvres.plan`) runs one stage per grade,
steepest last, and ends at the first grade it cannot climb.  The controller holds the driven
wheels' circumferential speed, so on a steep grade the vehicle crawls at ``(1 - slip)`` times
the target.  A grade counts as climbed when at the end of its stage the vehicle still moves
at ``CLIMB_SPEED_FRACTION`` of the target speed or more: a grade that is not climbed ends at
a standstill or with the driven wheels at the stop slip (a tenth of the target speed at the
default 0.9).
"""

from __future__ import annotations

import numpy as np
import pandas as pd

from awdcli.metrics.context import MetricContext
from awdcli.metrics.series import FRONT, REAR, col, has

#: Fraction of the target speed the vehicle must still hold at the end of a climbed grade [-].
CLIMB_SPEED_FRACTION = 0.2
#: Driven-axle slip above which an axle counts as spinning at the limit [-].
SPIN_SLIP = 0.5


def _stages(ch: pd.DataFrame) -> list[pd.DataFrame]:
    if "stage" in ch.columns:
        return [g for _, g in ch.groupby("stage", sort=True)]
    return [ch]


def gradeability_metrics(ch: pd.DataFrame, ctx: MetricContext) -> dict[str, float]:
    """Gradeability figures of a ``gradeability`` time history.

    Returns ``max_grade_pct`` (steepest grade climbed [%]; 0 if none), ``limit_grade_pct``
    (first grade not climbed [%]; NaN when every grade tried was climbed), and at the end of
    that grade ``limit_slip_front`` and ``limit_slip_rear`` (mean slip of each axle [-]) and
    ``limit_throttle`` [-]; NaN when every grade was climbed.
    """
    best = 0.0
    out = {"limit_grade_pct": float("nan"), "limit_slip_front": float("nan"),
           "limit_slip_rear": float("nan"), "limit_throttle": float("nan")}
    for g in _stages(ch):
        grade = float(col(g, "road_grade_pct")[-1])
        v = float(col(g, "speed_kmh")[-1])
        target = float(col(g, "target_speed_kmh")[-1])
        if v >= CLIMB_SPEED_FRACTION * target:
            best = max(best, grade)
            continue
        out["limit_grade_pct"] = grade
        out["limit_slip_front"] = float(np.mean([col(g, f"slip_{w}")[-1] for w in FRONT]))
        out["limit_slip_rear"] = float(np.mean([col(g, f"slip_{w}")[-1] for w in REAR]))
        out["limit_throttle"] = float(col(g, "throttle")[-1]) if has(g, "throttle") else float("nan")
        break
    out["max_grade_pct"] = best
    return {"max_grade_pct": out.pop("max_grade_pct"), **out}


def limiting_cause(metrics: dict) -> str:
    """What ends the climb, from :func:`gradeability_metrics`: ``front axle``, ``rear axle``,
    ``both axles`` (the axles spin), ``engine`` (full throttle without spin), or ``none``
    (every grade tried was climbed)."""
    sf = metrics.get("limit_slip_front", float("nan"))
    sr = metrics.get("limit_slip_rear", float("nan"))
    if not (np.isfinite(sf) or np.isfinite(sr)):
        return "none"
    front = np.isfinite(sf) and sf >= SPIN_SLIP
    rear = np.isfinite(sr) and sr >= SPIN_SLIP
    if front and rear:
        return "both axles"
    if front:
        return "front axle"
    if rear:
        return "rear axle"
    return "engine"
