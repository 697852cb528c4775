"""Frozen results of the validation studies (docs/validation.md): a physics change that moves a
validated result beyond the solver's accuracy fails here.

What is frozen
--------------
Every study behind docs/validation.md has a reduced version below (`REDUCED`): the shipped
study file with fewer cases (a smaller matrix) and a shorter or faster manoeuvre (8 s of
acceleration instead of 30 s, the load's capacity starting at 4 kN and growing at up to 2000
instead of 200 N/s, without a hold, the
ramp steer at 2 instead of 0.5 deg/s, one or two steady-state speeds), run through
``awdcli run`` (in process, ``--jobs 1``). Every metric of its ``summary.csv`` is compared
with ``tests/reference/validation/<name>.json``. The device rig (`RIG`, the LSD II capacity
at 25 and 150 C, the model levels of fig. 5.7, the VC hump of fig. 5.30) and the tyre alone
(`TYRE`, the soil orderings) are frozen the same way from their ``--format json`` output.
The reduced cases are not the page's numbers (those come from the full studies run by
docs/figures/validation/regenerate.sh) but exercise the same code paths: acceleration with
up-shifts, drawbar pull to full slip, ramp steer, steady state, step steer, lane change, every
layout family and both visco devices.

How the tolerances are chosen
-----------------------------
Not by luck: from the accuracy of the fixed-step RK4 integrator the studies use (1 ms). When
the references are written, every reduced study is run a second time at half the step
(0.5 ms). For a fourth-order scheme the error of the 1 ms result is
``e(1 ms) = 16/15 |v(1 ms) - v(0.5 ms)|``, so the step-halving difference ``d`` is stored
with each value and the tolerance is

    tol = max(3 d, rtol_floor |v|, atol_floor)

3 d covers the discretisation error with a margin for the metrics that are not smooth in the
step (events such as gear shifts, clutch lock-up, hump onset, thresholds crossed between two
output samples). The floors are there because many metrics are computed from 10 ms output
samples and a step-halving difference can vanish by chance: ``rtol_floor`` is 2e-3 (1e-2
for metrics taken at the location of a maximum, ``*_at_*`` and hump onsets, which move along
a flat curve), ``atol_floor`` per unit is about two output samples or the last digit a
figure shows (0.02 s, 0.01 m, 0.01 km/h, 1 N, 0.05 N m, 0.05 C, 200 Pa, 1e-3 for
dimensionless values). A change that keeps the model equal within the tyre solver's root
tolerance (about 1e-9 relative) or reorders floating-point sums passes; a change of the
physics that moves a validated result by more than the integrator's own error fails, and
must update the references (and docs/validation.md) deliberately.

Measured when the references were written: the drawbar pull, ramp steer, steady-state, step
steer and lane change runs change by at most 1e-6 relative between 1 and 0.5 ms (mostly
1e-8), so the floors set their tolerances; in the acceleration runs the metrics fixed by
events move much more (maximum speed in a gear, i.e. the up-shift instant: 0.5 %; the
wind-up torque, which peaks at the shifts: 2-20 %) and get 3 d. A ramp steer at 4 ms diverges,
so 1 ms is not far inside the stability limit either: a change of the physics that alters
the stiff modes shows up here.

The rig runs at its default 1 ms and is checked at 0.5 ms in the same way (``--dt``; its
largest difference is 6e-5 relative, the peak bulk pressure after the hump); the tyre sweep
has no integrator, its tolerance is the floor.

Regenerating the references
---------------------------
After a deliberate change of the physics::

    AWDCLI_UPDATE_REFERENCES=1 pytest tests/test_validation_regression.py -o addopts=""

rewrites ``tests/reference/validation/*.json`` (values, step-halving differences and
tolerances; it runs every reduced case twice, about 2 minutes). The normal run of this
module takes about 35 s on one core of the development machine. Then re-run
docs/figures/validation/regenerate.sh and update docs/validation.md.
"""

from __future__ import annotations

import copy
import json
import math
import os
from pathlib import Path

import pandas as pd
import pytest
import yaml
from typer.testing import CliRunner

from awdcli.cli.app import app

ROOT = Path(__file__).resolve().parents[1]
REFERENCE_DIR = Path(__file__).resolve().parent / "reference" / "validation"
UPDATE = os.environ.get("AWDCLI_UPDATE_REFERENCES", "") not in ("", "0")

FAST_DRAWBAR = {"towing_force_rate_N_per_s": 2000.0, "initial_towing_force_N": 4000.0,
                "duration_s": 90.0, "hold_s": 0.0}
FAST_RAMP = {"steer_rate_deg_per_s": 2.0, "duration_s": 6.0}

# name -> shipped study, replaced matrix (and zip), manoeuvre changes, metrics (None: keep)
REDUCED: dict[str, dict] = {
    "soils": {
        "study": "studies/thesis/soils.yaml",
        "matrix": {"soil": ["clay", "loam", "sand"]},
        "manoeuvre": {"duration_s": 8.0},
    },
    "baseline_acceleration": {
        "study": "studies/validation/baseline_acceleration.yaml",
        "manoeuvre": {"duration_s": 8.0},
    },
    "inflation_pressure": {
        "study": "studies/thesis/inflation_pressure.yaml",
        "manoeuvre": {"duration_s": 8.0},
    },
    "centre_diff_lock": {
        "study": "studies/thesis/centre_diff_lock.yaml",
        "manoeuvre": {"duration_s": 8.0},
    },
    "weight_distribution": {
        "study": "studies/thesis/weight_distribution.yaml",
        "matrix": {"vehicle.mass.front_axle_load_kg": [1200, 1770],
                   "vehicle.mass.rear_axle_load_kg": [1750, 1180]},
        "manoeuvre": {"speeds_kmh": [20.0], "duration_s": 8.0},
    },
    "weight_distribution_soils": {
        "study": "studies/validation/weight_distribution_soils.yaml",
        "matrix": {"soil": ["clay"], "vehicle.mass.front_axle_load_kg": [1770],
                   "vehicle.mass.rear_axle_load_kg": [1180]},
        "manoeuvre": {"speeds_kmh": [40.0], "duration_s": 8.0},
    },
    "driveline_steady_state": {
        "study": "studies/validation/driveline_steady_state.yaml",
        "matrix": {"soil": ["clay"], "layout": ["RWD"]},
        "manoeuvre": {"speeds_kmh": [40.0], "duration_s": 8.0},
    },
    "step_steer_sand": {
        "study": "studies/validation/step_steer_sand.yaml",
        "matrix": {"vehicle.mass.front_axle_load_kg": [1770],
                   "vehicle.mass.rear_axle_load_kg": [1180]},
        "manoeuvre": {"duration_s": 5.0},
    },
    "lane_change_soils": {
        "study": "studies/validation/lane_change_soils.yaml",
        "matrix": {"soil": ["clay"]},
        "manoeuvre": {"start_time_s": 1.0, "triangle_time_s": 1.0, "duration_s": 6.0},
    },
    "vc_acceleration": {
        "study": "studies/validation/vc_acceleration.yaml",
        "manoeuvre": {"duration_s": 8.0},
    },
    "layouts_traction": {
        "study": "studies/thesis/layouts_traction.yaml",
        "matrix": {"soil": ["clay", "loam"], "layout": ["O-L-O"]},
        "manoeuvre": FAST_DRAWBAR,
    },
    "layouts_handling": {
        "study": "studies/thesis/layouts_handling.yaml",
        "matrix": {"layout": ["O-O-O", "RWD"]},
        "manoeuvre": FAST_RAMP,
    },
    "static_split": {
        "study": "studies/thesis/static_split.yaml",
        "matrix": {"soil": ["sand"], "layout": ["O-O-O@30:70"]},
        "manoeuvre": FAST_DRAWBAR,
    },
    "static_split_handling": {
        "study": "studies/thesis/static_split_handling.yaml",
        "matrix": {"manoeuvre.speed_kmh": [75.0], "manoeuvre.gear": [4],
                   "layout": ["O-O-O@20:80"]},
        "manoeuvre": FAST_RAMP,
    },
    "vc_fluid_tuning": {
        "study": "studies/thesis/vc_fluid_tuning.yaml",
        "matrix": {"soil": ["loam"], "fluid": ["A"]},
        "manoeuvre": FAST_DRAWBAR,
    },
    "vc_fluid_handling": {
        "study": "studies/thesis/vc_fluid_handling.yaml",
        "matrix": {"fluid": ["D"]},
        "manoeuvre": FAST_RAMP,
    },
    "lsd_fluid_tuning": {
        "study": "studies/thesis/lsd_fluid_tuning.yaml",
        "matrix": {"soil": ["clay"], "fluid": ["C"]},
        "manoeuvre": FAST_DRAWBAR,
    },
    "lsd_fluid_handling": {
        "study": "studies/thesis/lsd_fluid_handling.yaml",
        "matrix": {"fluid": ["A"]},
        "manoeuvre": FAST_RAMP,
    },
    "locking_combinations": {
        "study": "studies/thesis/locking_combinations.yaml",
        "matrix": {"layout": ["L-L-L"]},
        "manoeuvre": FAST_RAMP,
    },
    "tight_turn": {
        "study": "studies/thesis/tight_turn.yaml",
        "matrix": {"soil": ["clay"], "layout": ["O-L-O"]},
        "manoeuvre": {"steer_rate_deg_per_s": 3.0, "final_steer_deg": 16.0, "duration_s": 8.0},
    },
    "gradeability": {
        "study": "studies/thesis/gradeability.yaml",
        "matrix": {"soil": ["clay"], "layout": ["RWD"]},
        "manoeuvre": {"first_grade_pct": 20.0, "max_grade_pct": 35.0},
    },
}

# name -> awdcli rig options (the page's rig commands, ramp 0 -> 100 rpm in 10 s)
RIG: dict[str, list[str]] = {
    "rig_lsd2_25C": ["--device", "lsd2", "--profile", "ramp:100:10", "--temperature", "25"],
    "rig_lsd2_150C": ["--device", "lsd2", "--profile", "ramp:100:10", "--temperature", "150"],
    "rig_lsd2_150C_shift": ["--device", "lsd2", "--profile", "ramp:100:10", "--temperature", "150",
                            "--shift-critical-rate"],
    "rig_vc_newtonian": ["--device", "vc", "--profile", "ramp:100:10", "--temperature", "26",
                         "--model", "newtonian"],
    "rig_vc_hump": ["--device", "vc", "--profile", "ramp:100:10,hold:590", "--temperature", "26",
                    "--drive-torque-limit", "500"],
}
RIG_METRICS = ["peak_torque_Nm", "final_core_temp_C", "max_pressure_Pa", "hump_onset_s", "work_J"]

# name -> awdcli tyre sweep options (reference tyre and load of docs/soils.md)
TYRE: dict[str, list[str]] = {
    f"tyre_{soil}": ["--soil", soil, "--load", "6000", "--slip", "0:1:0.25"] for soil in ("clay", "loam", "sand")
}
TYRE_COLUMNS = ["sinkage_m", "Fx_N", "drive_torque_Nm", "rolling_resistance_N"]

NOT_METRICS = {"case_id", "layout", "soil", "manoeuvre", "status", "wall_time_s", "hash", "fluid",
               "limit_events", "energy_residual_pct"}  # the audit is tested on its own

cli = CliRunner()


# ---- tolerances ------------------------------------------------------------------------------

#: Absolute floors of the tolerance by unit suffix of the metric name (first match wins).
ATOL_FLOORS = (
    (("_mps2", "_mps2_per_deg"), 2e-3), (("_degps", "_deg"), 0.01), (("_s",), 0.02),
    (("_kmh",), 0.01), (("_m",), 0.01), (("_Nm",), 0.05), (("_N",), 1.0), (("_W",), 5.0),
    (("_J",), 0.5), (("_C",), 0.05), (("_Pa",), 200.0), (("_pct",), 0.1), (("_1ps",), 1e-3),
)


def _atol_floor(metric: str) -> float:
    for suffixes, floor in ATOL_FLOORS:
        if metric.endswith(suffixes):
            return floor
    return 1e-3  # dimensionless: slips, efficiencies, gains per g


def _rtol_floor(metric: str) -> float:
    return 1e-2 if ("_at_" in metric or "hump_onset" in metric or "response_time" in metric
                    or "settling_time" in metric or "rise_time" in metric) else 2e-3


def tolerance(metric: str, value: float, step_diff: float) -> float:
    """Allowed deviation of `metric` from its reference `value` [unit of the metric]."""
    return max(3.0 * step_diff, _rtol_floor(metric) * abs(value), _atol_floor(metric))


def _finite(v) -> bool:
    return v is not None and isinstance(v, (int, float)) and math.isfinite(v)


def compare(reference: dict, values: dict, where: str) -> list[str]:
    """Messages for every metric of `values` outside the tolerance of `reference`."""
    errors = []
    for key, ref in reference.items():
        got = values.get(key, float("nan"))
        if not _finite(ref["value"]):
            if _finite(got):
                errors.append(f"{where}: {key} = {got:.6g}, reference has none")
            continue
        if not _finite(got):
            errors.append(f"{where}: {key} missing (reference {ref['value']:.6g})")
            continue
        if abs(got - ref["value"]) > ref["tol"]:
            errors.append(f"{where}: {key} = {got:.6g}, reference {ref['value']:.6g} "
                          f"+- {ref['tol']:.3g} (step-halving difference {ref['step_diff']:.3g})")
    missing = set(values) - set(reference)
    for key in sorted(missing):
        if _finite(values[key]):
            errors.append(f"{where}: {key} = {values[key]:.6g} is new: update the references")
    return errors


def freeze(values: dict, fine: dict) -> dict:
    out = {}
    for key, v in values.items():
        v = float(v) if _finite(v) else None
        f = fine.get(key)
        d = abs(v - float(f)) if (v is not None and _finite(f)) else 0.0
        out[key] = {"value": v, "step_diff": d,
                    "tol": tolerance(key, v, d) if v is not None else None}
    return out


def _load_reference(name: str) -> dict:
    path = REFERENCE_DIR / f"{name}.json"
    if not path.is_file():
        pytest.fail(f"no reference {path}: run with AWDCLI_UPDATE_REFERENCES=1")
    return json.loads(path.read_text())


def _write_reference(name: str, doc: dict) -> None:
    REFERENCE_DIR.mkdir(parents=True, exist_ok=True)
    (REFERENCE_DIR / f"{name}.json").write_text(json.dumps(doc, indent=1, sort_keys=True) + "\n")


# ---- studies ---------------------------------------------------------------------------------

def reduced_study(name: str, step_s: float | None = None) -> dict:
    """The reduced study `name` as a mapping (the shipped file with the changes of REDUCED)."""
    spec = REDUCED[name]
    doc = yaml.safe_load((ROOT / spec["study"]).read_text())
    doc = copy.deepcopy(doc)
    doc["name"] = f"{doc['name']}-reduced"
    base = doc["base"]
    if isinstance(base, str):
        raise AssertionError("reduced studies need an inline base case")
    base["manoeuvre"] = {**base["manoeuvre"], **spec.get("manoeuvre", {})}
    if step_s is not None:
        base["solver"] = {"method": "rk4", "step_s": step_s}
    if "matrix" in spec:
        doc["matrix"] = copy.deepcopy(spec["matrix"])
        zips = [[k for k in group if k in doc["matrix"]] for group in doc.get("zip", [])]
        doc["zip"] = [g for g in zips if len(g) > 1]
        if not doc["zip"]:
            doc.pop("zip")
    if not doc.get("matrix"):
        doc.pop("matrix", None)
    if spec.get("metrics") is not None:
        doc["metrics"] = spec["metrics"]
    doc.pop("ratings", None)
    doc.pop("figures", None)
    doc.pop("exclude", None)
    return doc


def run_reduced(name: str, tmp_path: Path, step_s: float | None = None) -> dict:
    """Run the reduced study; {case_id: {metric: value}}."""
    doc = reduced_study(name, step_s)
    tag = "fine" if step_s else "ref"
    study = tmp_path / f"{name}_{tag}.yaml"
    study.write_text(yaml.safe_dump(doc, sort_keys=False))
    out = tmp_path / f"{name}_{tag}"
    r = cli.invoke(app, ["run", str(study), "--out", str(out), "--jobs", "1", "--quiet",
                         "--no-figures", "--format", "json"])
    assert r.exit_code == 0, f"{name}: awdcli run failed ({r.exit_code}): {r.stderr}"
    summary = pd.read_csv(out / "summary.csv")
    varied = set(doc.get("matrix", {}))
    cols = [c for c in summary.columns
            if c not in NOT_METRICS and c not in varied and pd.api.types.is_numeric_dtype(summary[c])]
    result = {}
    for _, row in summary.iterrows():
        assert row["status"] == "ok", f"{name}: case {row['case_id']}: {row['status']}"
        result[row["case_id"]] = {c: (float(row[c]) if pd.notna(row[c]) else None) for c in cols}
    return result


@pytest.mark.slow
@pytest.mark.parametrize("name", list(REDUCED))
def test_validation_study_metrics_are_frozen(name, tmp_path):
    values = run_reduced(name, tmp_path)
    if UPDATE:
        fine = run_reduced(name, tmp_path, step_s=0.0005)
        doc = {"study": REDUCED[name]["study"], "reduced": reduced_study(name),
               "cases": {cid: freeze(v, fine.get(cid, {})) for cid, v in values.items()}}
        _write_reference(name, doc)
        return
    ref = _load_reference(name)
    assert set(values) == set(ref["cases"]), f"{name}: cases {sorted(values)} != {sorted(ref['cases'])}"
    errors = []
    for cid, v in values.items():
        errors += compare(ref["cases"][cid], v, f"{name}/{cid}")
    assert not errors, "validated results moved:\n" + "\n".join(errors)


# ---- rig and tyre ----------------------------------------------------------------------------

def run_rig(name: str, tmp_path: Path, dt: float | None = None) -> dict:
    args = ["rig", *RIG[name], "--out", str(tmp_path / f"{name}_{dt}"), "--format", "json", "--no-figure"]
    if dt is not None:
        args += ["--dt", str(dt)]
    r = cli.invoke(app, args)
    assert r.exit_code == 0, f"{name}: awdcli rig failed ({r.exit_code}): {r.stderr}"
    doc = json.loads(r.stdout)
    return {k: doc.get(k) for k in RIG_METRICS}


def run_tyre(name: str, tmp_path: Path) -> dict:
    r = cli.invoke(app, ["tyre", "sweep", *TYRE[name], "--out", str(tmp_path / name), "--format", "json"])
    assert r.exit_code == 0, f"{name}: awdcli tyre sweep failed ({r.exit_code}): {r.stderr}"
    rows = json.loads(r.stdout)
    return {f"{c}_slip{row['slip']:.2f}": row[c] for row in rows for c in TYRE_COLUMNS}


def _frozen_device_results(tmp_path) -> dict[str, dict]:
    values = {}
    for name in RIG:
        values[name] = run_rig(name, tmp_path)
    for name in TYRE:
        values[name] = run_tyre(name, tmp_path)
    return values


@pytest.mark.slow
def test_rig_and_tyre_results_are_frozen(tmp_path):
    values = _frozen_device_results(tmp_path)
    if UPDATE:
        fine = {name: run_rig(name, tmp_path, dt=0.0005) for name in RIG}
        doc = {"rig": RIG, "tyre": TYRE,
               "results": {n: freeze(v, fine.get(n, {})) for n, v in values.items()}}
        _write_reference("rig_and_tyre", doc)
        return
    ref = _load_reference("rig_and_tyre")
    errors = []
    for name, v in values.items():
        errors += compare(ref["results"][name], v, name)
    assert not errors, "validated results moved:\n" + "\n".join(errors)


# ---- the comparison itself -------------------------------------------------------------------

def test_compare_flags_a_value_beyond_tolerance():
    ref = freeze({"max_drawbar_pull_N": 11607.35, "slip_efficiency": 0.797},
                 {"max_drawbar_pull_N": 11607.10, "slip_efficiency": 0.7971})
    assert compare(ref, {"max_drawbar_pull_N": 11607.35 + 20.0, "slip_efficiency": 0.797}, "x") == []
    moved = compare(ref, {"max_drawbar_pull_N": 11607.35 * 1.01, "slip_efficiency": 0.797}, "x")
    assert len(moved) == 1 and "max_drawbar_pull_N" in moved[0]
    assert compare(ref, {"max_drawbar_pull_N": 11607.35, "slip_efficiency": 0.797,
                         "new_metric": 1.0}, "x")  # a new metric needs a deliberate update


def test_tolerance_is_at_least_three_step_halving_differences():
    assert tolerance("max_drawbar_pull_N", 10000.0, 50.0) == 150.0
    assert tolerance("max_drawbar_pull_N", 10000.0, 0.0) == pytest.approx(20.0)
    assert tolerance("slip_at_max_drawbar_pull", 0.8, 0.0) == pytest.approx(8e-3)
    assert tolerance("time_to_20kmh_s", 1.0, 0.0) == 0.02


def test_every_validation_study_has_a_reduced_version():
    page = (ROOT / "docs" / "validation.md").read_text()
    shipped = {p.stem for p in (ROOT / "studies" / "thesis").glob("*.yaml")}
    shipped |= {p.stem for p in (ROOT / "studies" / "validation").glob("*.yaml")}
    referenced = {s for s in shipped if f"/{s}.yaml" in page}
    assert referenced, "docs/validation.md references no study"
    assert referenced <= set(REDUCED), f"no reduced version for {sorted(referenced - set(REDUCED))}"
