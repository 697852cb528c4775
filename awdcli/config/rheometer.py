"""Reading rotational-rheometer flow-sweep files (input of ``awdcli fit-rheology``).

Two kinds of file are read, both into SI arrays grouped by temperature step:

* **Plain CSV**: one header line naming every column with its unit, then one row per point;
  several temperatures in one file.  Columns (case-insensitive; the unit follows the name
  after an underscore, or in brackets: ``shear_rate_1ps``, ``Shear rate [1/s]``):

  ============================  ============================================
  ``shear_rate``                1/s, 1ps, s-1, s^-1
  ``viscosity`` (dynamic)       Pa.s, Pas, Pa s, mPa.s, mPas, cP, P
  ``kinematic_viscosity``       m2/s, m2ps, mm2/s, cSt, kcSt, St
  ``shear_stress``              Pa, kPa, MPa
  ``temperature``               C, degC, °C, K
  ``step`` (optional)           a label; without it, rows whose temperatures lie within
                                ``STEP_TOLERANCE_K`` of the step's first row form one step
  ============================  ============================================

  One of viscosity, kinematic viscosity or shear stress is needed (viscosity is preferred
  when several are present).  Other columns are ignored.  Lines starting with ``#`` are
  comments.  Separator: comma, semicolon or tab.

* **TRIOS-style export** (TA Instruments text export): key/value header lines
  (``Instrument name<TAB>AR1000``; bracketed section lines such as ``[File Parameters]``
  allowed), then one block per step: an optional ``[step]`` line,
  the step name line, optional key/value lines, a column line (its first cell is usually
  ``Variables``), a units line, and the data rows; a blank line or the next block ends it.
  The temperature comes from a temperature column, else from a ``Temperature`` key of the
  block, else from the step name (``Flow sweep - 50 °C``).  Tab or comma separated.

Encoding: UTF-8 (with or without BOM), UTF-16 with BOM, else cp1252.  Every problem raises
:class:`awdcli.errors.InputError` naming the file and the column.

Two flow sweeps at the same temperature (steps within ``STEP_TOLERANCE_K`` of each other;
in a plain CSV without a step column, a sweep whose shear rates turn back or repeat
starts a new sweep) are an input error naming both, unless ``merge_duplicates`` asks to
fit them as one step.  :func:`implausible_rows` names rows whose temperature or viscosity
is almost surely a units mistake.
"""

from __future__ import annotations

import csv
import re
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from awdcli.config.measurements import (
    csv_rows,
    normalise_name,
    read_text,
    reject_rows,
    split_name_unit,
    unit_factor,
)
from awdcli.errors import InputError

STEP_TOLERANCE_K = 2.0
"""Rows of a plain CSV within this temperature band of a step's first row share the step [K]."""

SHEAR_RATE_UNITS = {"1/s": 1.0, "1ps": 1.0, "s-1": 1.0, "s^-1": 1.0, "/s": 1.0, "s⁻¹": 1.0}
DYNAMIC_VISCOSITY_UNITS = {
    "pa.s": 1.0, "pas": 1.0, "pa s": 1.0, "pa_s": 1.0, "pa·s": 1.0,
    "mpa.s": 1e-3, "mpas": 1e-3, "mpa s": 1e-3, "mpa_s": 1e-3, "mpa·s": 1e-3,
    "cp": 1e-3, "p": 0.1,
}
KINEMATIC_VISCOSITY_UNITS = {
    "m2/s": 1.0, "m2ps": 1.0, "m^2/s": 1.0, "m²/s": 1.0,
    "mm2/s": 1e-6, "mm^2/s": 1e-6, "mm²/s": 1e-6, "mm2ps": 1e-6,
    "cst": 1e-6, "kcst": 1e-3, "st": 1e-4,
}
STRESS_UNITS = {"pa": 1.0, "kpa": 1e3, "mpa": 1e6}
# unit -> offset added to get kelvin
TEMPERATURE_UNITS = {
    "c": 273.15, "degc": 273.15, "°c": 273.15, "deg_c": 273.15, "celsius": 273.15,
    "â°c": 273.15, "k": 0.0, "kelvin": 0.0,
}

QUANTITIES = {
    "shear_rate": SHEAR_RATE_UNITS,
    "viscosity": DYNAMIC_VISCOSITY_UNITS,
    "dynamic_viscosity": DYNAMIC_VISCOSITY_UNITS,
    "kinematic_viscosity": KINEMATIC_VISCOSITY_UNITS,
    "shear_stress": STRESS_UNITS,
    "temperature": TEMPERATURE_UNITS,
}
"""Column name -> accepted units (lower case) -> factor to SI (offset to K for temperature)."""

MEASURED = ("viscosity", "dynamic_viscosity", "kinematic_viscosity", "shear_stress")
QUANTITY_SI = {
    "viscosity": "dynamic_viscosity_Pas",
    "dynamic_viscosity": "dynamic_viscosity_Pas",
    "kinematic_viscosity": "kinematic_viscosity_m2ps",
    "shear_stress": "shear_stress_Pa",
}


@dataclass
class RheometerStep:
    """One temperature step of a flow sweep, SI.

    Attributes
    ----------
    name : str
        Step label.
    temperature_K : float
        Mean temperature of the step [K].
    shear_rate_1ps : numpy.ndarray
        Shear rate [1/s].
    quantity : str
        What ``values`` holds: ``dynamic_viscosity_Pas``, ``kinematic_viscosity_m2ps`` or
        ``shear_stress_Pa``.
    values : numpy.ndarray
        The measured quantity [Pa s], [m^2/s] or [Pa].
    temperatures_K : numpy.ndarray
        Temperature of each point [K].
    rows : numpy.ndarray
        File row (CSV) or line (TRIOS) number of each point.
    """

    name: str
    temperature_K: float
    shear_rate_1ps: np.ndarray
    quantity: str
    values: np.ndarray
    temperatures_K: np.ndarray
    rows: np.ndarray = field(default_factory=lambda: np.zeros(0, dtype=int))


@dataclass
class RheometerData:
    """A rheometer file: its kind, header metadata and steps by rising temperature."""

    path: str
    kind: str
    encoding: str
    steps: list
    metadata: dict = field(default_factory=dict)


def _number(cell: str) -> float | None:
    c = cell.strip()
    if not c:
        return None
    try:
        v = float(c)
    except ValueError:
        return None
    return v if np.isfinite(v) else None


def _positive_column(values, file, column, what, row_numbers):
    arr = np.asarray(values, dtype=float)
    reject_rows(arr > 0.0, arr, row_numbers, f"{what} must be > 0, got {{value:g}}", file, column)
    return arr


def _measured_column(found: dict) -> str | None:
    for q in MEASURED:
        if q in found:
            return q
    return None


def _header_columns(cells: list[str]) -> dict:
    """Map quantity -> (column index, header text, unit text) for recognised columns."""
    found = {}
    for i, c in enumerate(cells):
        name, unit = split_name_unit(c, {**QUANTITIES, "step": None})
        if name is not None and name not in found:
            found[name] = (i, c.strip(), unit)
    return found


def _sweeps(idx: list, g) -> list:
    """Split point indices (in file order) into monotone sweeps of the shear rate.

    A sweep runs up or down in shear rate; a rate that turns back or repeats starts the
    next sweep.
    """
    out, cur, direction = [], [idx[0]], 0
    for a, b in zip(idx, idx[1:]):
        d = np.sign(g[b] - g[a])
        if d == 0 or (direction and d != direction):
            out.append(cur)
            cur, direction = [b], 0
            continue
        direction = direction or d
        cur.append(b)
    out.append(cur)
    return out


def _read_plain(text: str, file: str, encoding: str) -> RheometerData | None:
    rows = csv_rows(text)
    if not rows:
        return None
    found = _header_columns(rows[0])
    if "shear_rate" not in found or "temperature" not in found:
        return None
    meas = _measured_column(found)
    if meas is None:
        raise InputError(
            "no viscosity, kinematic_viscosity or shear_stress column", file=file, field="header"
        )
    factors = {}
    for q in ("shear_rate", meas, "temperature"):
        idx, col, unit = found[q]
        factors[q] = unit_factor(q, unit, QUANTITIES[q], file, col)
    i_g, col_g, _ = found["shear_rate"]
    i_v, col_v, _ = found[meas]
    i_t, col_t, _ = found["temperature"]
    i_s = found["step"][0] if "step" in found else None
    g, v, t, labels, rownum = [], [], [], [], []
    for r, cells in enumerate(rows[1:], start=2):
        vals = [_number(cells[i]) if i < len(cells) else None for i in (i_g, i_v, i_t)]
        if all(x is None for x in vals):
            continue
        for x, idx, col in zip(vals, (i_g, i_v, i_t), (col_g, col_v, col_t)):
            if x is None:
                cell = cells[idx].strip() if idx < len(cells) else ""
                raise InputError(f"row {r}: not a number: {cell!r}", file=file, field=col)
        g.append(vals[0] * factors["shear_rate"])
        v.append(vals[1] * factors[meas])
        t.append(vals[2] + factors["temperature"])
        labels.append(cells[i_s].strip() if i_s is not None and i_s < len(cells) else None)
        rownum.append(r)
    if not g:
        raise InputError("no numeric data rows", file=file)
    g = _positive_column(g, file, col_g, "shear rate", rownum)
    what = "shear stress" if meas == "shear_stress" else "viscosity"
    v = _positive_column(v, file, col_v, what, rownum)
    t = np.asarray(t, dtype=float)
    reject_rows(t > 0.0, t, rownum, "temperature below absolute zero", file, col_t)
    groups: dict = {}
    if i_s is not None:
        for k, lab in enumerate(labels):
            groups.setdefault(lab or "", []).append(k)
    else:
        order = np.argsort(t, kind="stable")
        bands: list = []
        start = None
        for k in order:
            if start is None or t[k] - start > STEP_TOLERANCE_K:
                start = t[k]
                bands.append([])
            bands[-1].append(int(k))
        for band in bands:
            sweeps = _sweeps(sorted(band), g)
            for n, idx in enumerate(sweeps, start=1):
                label = f"{np.mean(t[idx]) - 273.15:.1f} C"
                if len(sweeps) > 1:
                    label += f" (sweep {n}, rows {rownum[idx[0]]}-{rownum[idx[-1]]})"
                groups[label] = idx
    steps = []
    for name, idx in groups.items():
        idx = np.asarray(sorted(idx))
        steps.append(
            RheometerStep(
                name=str(name),
                temperature_K=float(np.mean(t[idx])),
                shear_rate_1ps=g[idx],
                quantity=QUANTITY_SI[meas],
                values=v[idx],
                temperatures_K=t[idx],
                rows=np.asarray(rownum, dtype=int)[idx],
            )
        )
    steps.sort(key=lambda s: s.temperature_K)
    return RheometerData(path=file, kind="csv", encoding=encoding, steps=steps)


_TEMP_IN_NAME = re.compile(r"(-?\d+(?:\.\d+)?)\s*(?:°|º|deg)?\s*C\b", re.IGNORECASE)


_TEMP_IN_KELVIN = re.compile(r"(\d+(?:\.\d+)?)\s*K\b")


def _temperature_from_text(text: str) -> float | None:
    """Temperature [K] written in a text (``50 °C``, ``50 C``, ``323.15 K``), else None."""
    m = _TEMP_IN_NAME.search(text.replace("Â°", "°"))
    if m:
        return float(m.group(1)) + 273.15
    m = _TEMP_IN_KELVIN.search(text)
    return float(m.group(1)) if m else None


def _read_trios(text: str, file: str, encoding: str) -> RheometerData:
    raw_lines = text.splitlines()
    delim = "\t" if any("\t" in ln for ln in raw_lines[:200]) else ","
    lines = [next(csv.reader([ln], delimiter=delim), []) if ln.strip() else [] for ln in raw_lines]
    metadata: dict = {}
    steps: list = []
    i, n = 0, len(lines)
    pending_name: str | None = None
    block_meta: dict = {}
    saw_block = False
    while i < n:
        cells = [c.strip() for c in lines[i]]
        nonempty = [c for c in cells if c]
        if not nonempty:
            i += 1
            continue
        if nonempty[0].startswith("[") and nonempty[0].endswith("]"):
            # section marker: "[step]" opens a step block, others ("[File Parameters]")
            # are header sections whose key/value lines are metadata
            saw_block = nonempty[0].lower() == "[step]"
            pending_name, block_meta = None, {}
            i += 1
            continue
        found = _header_columns(cells)
        if "shear_rate" in found:
            saw_block = True
            i = _trios_block(lines, i, found, pending_name, block_meta, file, steps)
            pending_name, block_meta = None, {}
            continue
        if len(nonempty) == 1 and not saw_block and len(cells) == 2:
            metadata[nonempty[0]] = ""  # header key with an empty value ("Operator<TAB>")
        elif len(nonempty) == 1:
            pending_name = nonempty[0]
            saw_block = True
        elif len(nonempty) >= 2:
            key, val = nonempty[0], " ".join(nonempty[1:])
            if saw_block:
                block_meta[key] = val
            else:
                metadata[key] = val
        i += 1
    if not steps:
        raise InputError(
            "no numeric data rows (no block with a shear rate column and data found)", file=file
        )
    steps.sort(key=lambda s: s.temperature_K)
    return RheometerData(path=file, kind="trios", encoding=encoding, steps=steps, metadata=metadata)


def _trios_block(lines, i, found, name, block_meta, file, steps) -> int:
    """Read one block whose column line is ``lines[i]``; return the index after it."""
    meas = _measured_column(found)
    if meas is None:
        raise InputError(
            "no viscosity or shear stress column in step", file=file, field=name or f"line {i + 1}"
        )
    units = [c.strip() for c in lines[i + 1]] if i + 1 < len(lines) else []
    unit_row_is_numeric = any(_number(c) is not None for c in units if c)

    def unit_of(q):
        idx, col, unit_in_header = found[q]
        if unit_in_header:
            return unit_in_header
        if unit_row_is_numeric or idx >= len(units):
            return None
        return units[idx]

    factors = {}
    use = ["shear_rate", meas] + (["temperature"] if "temperature" in found else [])
    for q in use:
        factors[q] = unit_factor(q, unit_of(q), QUANTITIES[q], file, found[q][1])
    j = i + 1 if unit_row_is_numeric else i + 2
    g, v, t, rownum = [], [], [], []
    while j < len(lines):
        cells = lines[j]
        if not any(c.strip() for c in cells):
            break
        first = cells[0].strip() if cells else ""
        vals = [
            _number(cells[found[q][0]]) if found[q][0] < len(cells) else None for q in use
        ]
        if all(x is None for x in vals):
            if first.lower() == "[step]" or (first and sum(1 for c in cells if c.strip()) == 1):
                break
            raise InputError(f"line {j + 1}: no numeric data", file=file, field=found[meas][1])
        for x, q in zip(vals, use):
            if x is None:
                raise InputError(f"line {j + 1}: not a number", file=file, field=found[q][1])
        g.append(vals[0] * factors["shear_rate"])
        v.append(vals[1] * factors[meas])
        if "temperature" in found:
            t.append(vals[2] + factors["temperature"])
        rownum.append(j + 1)
        j += 1
    label = name or f"step {len(steps) + 1}"
    if not g:
        raise InputError("no numeric data rows", file=file, field=label)
    g_arr = _positive_column(g, file, found["shear_rate"][1], "shear rate", rownum)
    what = "shear stress" if meas == "shear_stress" else "viscosity"
    v_arr = _positive_column(v, file, found[meas][1], what, rownum)
    if t:
        t_arr = np.asarray(t, dtype=float)
    else:
        t_val = None
        for key, val in block_meta.items():
            if normalise_name(key).startswith("temperature"):
                t_val = _temperature_from_text(val) or _temperature_from_text(val + " C")
        if t_val is None and name:
            t_val = _temperature_from_text(name)
        if t_val is None:
            raise InputError(
                "no temperature column, Temperature entry or temperature in the step name",
                file=file,
                field=label,
            )
        t_arr = np.full(g_arr.size, t_val)
    reject_rows(t_arr > 0.0, t_arr, rownum, "temperature below absolute zero", file, label, "line")
    steps.append(
        RheometerStep(
            name=label,
            temperature_K=float(np.mean(t_arr)),
            shear_rate_1ps=g_arr,
            quantity=QUANTITY_SI[meas],
            values=v_arr,
            temperatures_K=t_arr,
            rows=np.asarray(rownum, dtype=int),
        )
    )
    return j


def _duplicates(data: RheometerData, merge: bool) -> RheometerData:
    """Refuse (or, with ``merge``, merge) steps at the same temperature."""
    clusters: list = []
    for s in data.steps:  # by rising temperature
        if clusters and s.temperature_K - clusters[-1][-1].temperature_K <= STEP_TOLERANCE_K:
            clusters[-1].append(s)
        else:
            clusters.append([s])
    dup = next((c for c in clusters if len(c) > 1), None)
    if dup is None:
        return data
    if not merge:
        names = " and ".join(f"{s.name!r} ({s.temperature_K - 273.15:.1f} C)" for s in dup)
        raise InputError(
            f"steps {names} are flow sweeps at the same temperature; fit them as one step "
            "with --merge-duplicates, or remove one",
            file=data.path, field="step",
        )
    steps = []
    for c in clusters:
        if len(c) == 1:
            steps.append(c[0])
            continue
        cat = lambda attr: np.concatenate([getattr(s, attr) for s in c])  # noqa: E731
        t = cat("temperatures_K")
        steps.append(
            RheometerStep(
                name=" + ".join(s.name for s in c), temperature_K=float(np.mean(t)),
                shear_rate_1ps=cat("shear_rate_1ps"), quantity=c[0].quantity,
                values=cat("values"), temperatures_K=t, rows=cat("rows"),
            )
        )
    data.steps = steps
    return data


PLAUSIBLE_TEMPERATURE_C = (-60.0, 300.0)
"""Temperatures outside this range [C] are almost surely a units mistake."""

PLAUSIBLE_MIN_VISCOSITY_M2PS = 1.0e-6
"""Kinematic viscosities below 1 cSt [m^2/s] are almost surely a units mistake."""


def _rows_text(rows) -> str:
    rows = [int(r) for r in rows]
    return ", ".join(str(r) for r in rows[:5]) + (f" and {len(rows) - 5} more" if len(rows) > 5 else "")


def implausible_rows(data: RheometerData, nu_m2ps_per_step) -> list[str]:
    """Warnings naming the rows whose temperature or viscosity is almost surely mistyped.

    Parameters
    ----------
    data : RheometerData
    nu_m2ps_per_step : sequence of numpy.ndarray
        Kinematic viscosity of each point of each step [m^2/s].

    Returns
    -------
    list of str
        One message per step and kind: a temperature outside -60..300 C, a kinematic
        viscosity below 1 cSt.
    """
    word = "row" if data.kind == "csv" else "line"
    out = []
    lo, hi = PLAUSIBLE_TEMPERATURE_C
    for s, nu in zip(data.steps, nu_m2ps_per_step):
        rows = s.rows if s.rows.size == s.shear_rate_1ps.size else np.arange(s.shear_rate_1ps.size)
        t_c = s.temperatures_K - 273.15
        bad = (t_c < lo) | (t_c > hi)
        if np.any(bad):
            out.append(
                f"step {s.name!r}: {word} {_rows_text(rows[bad])}: temperature "
                f"{t_c[bad][0]:g} C outside {lo:g}..{hi:g} C (a units mistake? C and K are read)"
            )
        bad = np.asarray(nu) < PLAUSIBLE_MIN_VISCOSITY_M2PS
        if np.any(bad):
            out.append(
                f"step {s.name!r}: {word} {_rows_text(rows[bad])}: kinematic viscosity "
                f"{np.asarray(nu)[bad][0] * 1e6:.3g} cSt below 1 cSt (a units mistake?)"
            )
    return out


def load_rheometer(path: str | Path, merge_duplicates: bool = False) -> RheometerData:
    """Read a plain-CSV or TRIOS-style rheometer file.

    Parameters
    ----------
    path : str or path-like
        The file.
    merge_duplicates : bool
        Fit flow sweeps at the same temperature as one step instead of refusing them.

    Returns
    -------
    RheometerData
        Steps by rising temperature, SI arrays.

    Raises
    ------
    InputError
        Unreadable file, no numeric data, unknown or missing units, non-positive shear rate
        or viscosity, missing temperature, two sweeps at one temperature.
    """
    file = str(path)
    text, encoding = read_text(path)
    if not text.strip():
        raise InputError("empty file: no numeric data", file=file)
    data = _read_plain(text, file, encoding)
    if data is None:
        data = _read_trios(text, file, encoding)
    return _duplicates(data, merge_duplicates)
