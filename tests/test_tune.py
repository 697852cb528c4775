"""`awdcli tune` end to end with a synthetic case runner of known optimum.

``quadratic_run_case`` turns the drawbar-pull manoeuvre's speed x [km/h] and towing-force
rate y [N/s] into a constant time history: ``speed_kmh = 50 - (x - 20)^2 / 4 - 8 (log10 y - 2)^2
+ soil offset`` (clay +1, loam -1, so the mean over the two soils has no offset) and
``ax_mps2 = x / 10``.  The unconstrained optimum of the mean ``max_speed_kmh`` is 50 at
x = 20, y = 100; the constraint ``max_acceleration_mps2 <= 1.5`` moves it to x = 15 (43.75).
The runner appends each call's x, y to ``AWDCLI_TEST_CALLS`` and sleeps
``AWDCLI_TEST_SLEEP`` seconds (so a subprocess can be killed mid-run).
"""

from __future__ import annotations

import json
import math
import os
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from typer.testing import CliRunner

from awdcli.cli.app import app

TESTS = Path(__file__).resolve().parent
RUNNER = "test_tune:quadratic_run_case"
cli = CliRunner()


def quadratic_run_case(case):
    x = float(case.manoeuvre.speed_kmh)
    y = float(case.manoeuvre.towing_force_rate_N_per_s)
    calls = os.environ.get("AWDCLI_TEST_CALLS")
    if calls:
        with open(calls, "a", encoding="utf-8") as fh:
            fh.write(f"{x!r} {y!r} {case.soil.name}\n")
    time.sleep(float(os.environ.get("AWDCLI_TEST_SLEEP", "0") or 0))
    off = {"clay": 1.0, "loam": -1.0}.get(case.soil.name, 0.0)
    f = 50.0 - (x - 20.0) ** 2 / 4.0 - 8.0 * (math.log10(y) - 2.0) ** 2 + off
    t = np.linspace(0.0, 1.0, 11)
    return pd.DataFrame({"time_s": t, "speed_kmh": np.full(11, f), "ax_mps2": np.full(11, x / 10.0)})


def viscosity_run_case(case):
    """A drawbar-pull time history whose force level grows with the centre fluid's log nu0."""
    from test_study_runners import synthetic_drawbar

    nu0 = float(case.fluids["centre"].nominal_viscosity_m2_per_s)
    level = 2000.0 + 500.0 * math.log10(nu0 / 0.001) + {"clay": 100.0}.get(case.soil.name, 0.0)
    return synthetic_drawbar(level, 15.0)


STUDY = """\
kind: study
name: quad
base:
  vehicle: defender110
  soil: clay
  layout: O-L-O
  manoeuvre: {{type: drawbar_pull}}
matrix:
  soil: [clay, loam]
tune:
  variables:
    - {{path: manoeuvre.speed_kmh, low: {low}, high: {high}}}
    - {{path: manoeuvre.towing_force_rate_N_per_s, low: 10, high: 10000, scale: log}}
  objectives:
    - {{metric: max_speed_kmh, goal: maximize, reduce: mean}}
{constraints}  budget: {{trials: {trials}, seed: {seed}}}
"""


def write(tmp_path, name="tune.yaml", low=2, high=30, trials=30, seed=1, constraints=""):
    p = tmp_path / name
    p.write_text(STUDY.format(low=low, high=high, trials=trials, seed=seed, constraints=constraints))
    return p


def invoke(*args):
    return cli.invoke(app, [str(a) for a in args])


@pytest.fixture(autouse=True)
def _env(monkeypatch):
    monkeypatch.setenv("AWDCLI_TEST_SLEEP", "0")
    monkeypatch.delenv("AWDCLI_TEST_CALLS", raising=False)


def test_finds_the_known_optimum(tmp_path):
    out = tmp_path / "o"
    r = invoke("tune", write(tmp_path, trials=22), "--out", out, "-j", "1", "--runner", RUNNER,
               "-q", "--format", "json", "--no-figures")
    assert r.exit_code == 0, r.stderr
    doc = json.loads(r.stdout)
    best = doc["best"]
    assert best["mean_max_speed_kmh"] > 50.0 - 1.5
    assert abs(best["manoeuvre.speed_kmh"] - 20.0) < 2.5
    assert abs(math.log10(best["manoeuvre.towing_force_rate_N_per_s"]) - 2.0) < 0.45
    trials = pd.read_csv(out / "trials.csv")
    assert len(trials) == 22 and (trials["state"] == "complete").all()
    assert set(trials["case_ids"]) == {"clay;loam"}
    # the objective is the mean over the two soils of the runner's function
    x, y = trials["manoeuvre.speed_kmh"], np.log10(trials["manoeuvre.towing_force_rate_N_per_s"])
    np.testing.assert_allclose(trials["mean_max_speed_kmh"], 50 - (x - 20) ** 2 / 4 - 8 * (y - 2) ** 2, atol=1e-9)
    # a trial is an ordinary study run directory with its cases
    run = out / trials.loc[0, "run_dir"]
    assert (run / "summary.csv").is_file() and (run / "cases" / "clay" / "result.json").is_file()
    best_doc = json.loads((out / "best" / "best.json").read_text())
    assert best_doc["trial"] == best["trial"]
    assert invoke("validate", out / "best" / "study.yaml", "--runner", RUNNER).exit_code == 0


def test_constraint_excludes_the_unconstrained_optimum(tmp_path):
    out = tmp_path / "o"
    cons = "  constraints:\n    - {metric: max_acceleration_mps2, max: 1.5}\n"
    r = invoke("tune", write(tmp_path, trials=30, constraints=cons), "--out", out, "-j", "1",
               "--runner", RUNNER, "-q", "--format", "json")
    assert r.exit_code == 0, r.stderr
    best = json.loads(r.stdout)["best"]
    assert best["manoeuvre.speed_kmh"] <= 15.0
    assert best["mean_max_speed_kmh"] > 43.75 - 2.0
    trials = pd.read_csv(out / "trials.csv")
    # feasibility is the bound on x / 10, and the violation its distance to the bound
    np.testing.assert_array_equal(trials["feasible"], trials["manoeuvre.speed_kmh"] <= 15.0)
    np.testing.assert_allclose(trials["violation_max_acceleration_mps2"], trials["manoeuvre.speed_kmh"] / 10 - 1.5)
    assert trials["mean_max_speed_kmh"].max() > best["mean_max_speed_kmh"]  # infeasible trials did better
    front = pd.read_csv(out / "pareto.csv")
    assert front["feasible"].all() and front.loc[0, "trial"] == best["trial"]
    assert (out / "figures" / "pareto.png").is_file() and (out / "figures" / "convergence.png").is_file()


def test_resumes_after_a_kill_without_repeating_finished_trials(tmp_path):
    p = write(tmp_path, trials=8)
    out = tmp_path / "o"
    calls = tmp_path / "calls.txt"
    env = dict(os.environ, PYTHONPATH=os.pathsep.join([str(TESTS), os.environ.get("PYTHONPATH", "")]),
               AWDCLI_TEST_CALLS=str(calls), AWDCLI_TEST_SLEEP="0.4")
    cmd = [sys.executable, "-m", "awdcli", "tune", str(p), "--out", str(out), "-j", "1", "--runner", RUNNER,
           "--no-figures"]
    proc = subprocess.Popen(cmd, env=env, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    deadline = time.monotonic() + 90
    done_before: pd.DataFrame = pd.DataFrame()
    try:
        while time.monotonic() < deadline:
            if (out / "trials.csv").is_file():
                done_before = pd.read_csv(out / "trials.csv")
                done_before = done_before[done_before["state"] == "complete"]
                if len(done_before) >= 3:
                    break
            time.sleep(0.05)
    finally:
        proc.kill()
        proc.communicate()
    assert proc.returncode != 0 and 3 <= len(done_before) < 8
    n_calls_before = len(calls.read_text().splitlines())
    env["AWDCLI_TEST_SLEEP"] = "0"
    again = subprocess.run(cmd + ["--format", "json", "-q"], env=env, capture_output=True, text=True, timeout=120)
    assert again.returncode == 0, again.stderr
    trials = pd.read_csv(out / "trials.csv")
    complete = trials[trials["state"] == "complete"]
    assert len(complete) == 8  # the budget, over both runs
    # the trials finished before the kill are kept as they were
    kept = complete.set_index("trial").loc[done_before["trial"]]
    np.testing.assert_array_equal(kept["manoeuvre.speed_kmh"], done_before["manoeuvre.speed_kmh"].to_numpy())
    # each computed once: the second run computes only the new trials' cases (2 per trial);
    # a trial caught by the kill is marked interrupted and its values run again
    lines = calls.read_text().splitlines()
    new_trials = 8 - len(done_before)
    assert len(lines) - n_calls_before <= 2 * new_trials
    for _, row in done_before.iterrows():
        x = row["manoeuvre.speed_kmh"]
        assert sum(1 for ln in lines if float(ln.split()[0]) == x) == 2  # clay and loam, once each
    interrupted = trials[trials["error"] == "interrupted"]
    assert len(interrupted) <= 1


def test_a_trial_created_but_never_claimed_holds_no_place_of_the_budget():
    """A process killed between Optuna's ask and its claim of the trial leaves a running trial
    without a worker: it is not counted, and once stale it is marked interrupted."""
    import datetime

    import optuna

    from awdcli.tune import search

    optuna.logging.set_verbosity(optuna.logging.WARNING)
    study = optuna.create_study()
    dist = {"x": optuna.distributions.FloatDistribution(0.0, 1.0)}
    done = study.ask(dist)
    study.tell(done, 1.0)
    study.ask(dist)  # the kill came here
    claimed = study.ask(dist)
    claimed.set_user_attr("worker", "otherhost:1")
    assert search.counted(study) == 2
    assert search.recover_interrupted(study) == 0  # just created: perhaps being claimed now
    orphan = [t for t in study.get_trials() if t.state.name == "RUNNING" and "worker" not in t.user_attrs][0]
    later = datetime.datetime.now() + datetime.timedelta(seconds=search.UNCLAIMED_AGE_S + 1)
    assert search.recover_interrupted(study, now=later) == 1
    states = {t.number: (t.state.name, t.user_attrs.get("interrupted")) for t in study.get_trials()}
    assert states[orphan.number] == ("FAIL", True)
    assert search.counted(study) == 2


BAD = [
    ("    - {path: manoeuvre.speed_kmhh, low: 2, high: 30}\n", "tune.variables[0].path", "unknown path"),
    ("    - {path: manoeuvre.speed_kmh, low: 30, high: 2}\n", "tune.variables.0", "wrong way round"),
    ("    - {path: fluid, choices: [A, NOFLUID]}\n", "tune.variables[0].path", "unknown fluid 'NOFLUID'"),
    ("    - {path: whatever.speed, low: 1, high: 2}\n", "tune.variables[0].path", "unknown path"),
]


@pytest.mark.parametrize("variable, field, problem", BAD)
def test_bad_variables_exit_2_with_one_line(tmp_path, variable, field, problem):
    text = STUDY.format(low=2, high=30, trials=3, seed=0, constraints="")
    text = text.replace("    - {path: manoeuvre.speed_kmh, low: 2, high: 30}\n", variable)
    p = tmp_path / "bad.yaml"
    p.write_text(text)
    out = tmp_path / "o"
    r = invoke("tune", p, "--out", out, "--runner", RUNNER, "-q")
    assert r.exit_code == 2
    lines = r.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith(f"error: {p}: {field}") and problem in lines[0], r.stderr
    assert not out.exists()


def test_constraint_on_an_unknown_metric_exits_2(tmp_path):
    cons = "  constraints:\n    - {metric: max_sped_kmh, max: 1.5}\n"
    p = write(tmp_path, constraints=cons)
    r = invoke("tune", p, "--out", tmp_path / "o", "--runner", RUNNER, "-q")
    assert r.exit_code == 2
    assert r.stderr.startswith(f"error: {p}: tune.constraints[0].metric: ") and "max_sped_kmh" in r.stderr
    assert len(r.stderr.strip().splitlines()) == 1


def test_a_selection_of_no_case_and_a_study_without_tune_exit_2(tmp_path):
    text = STUDY.format(low=2, high=30, trials=3, seed=0, constraints="")
    p = tmp_path / "sel.yaml"
    p.write_text(text.replace("reduce: mean}", "reduce: mean, where: {soil: sand}}"))
    r = invoke("tune", p, "--runner", RUNNER, "-q")
    assert r.exit_code == 2 and "tune.objectives[0].where: selects no case" in r.stderr
    plain = tmp_path / "plain.yaml"
    plain.write_text(text.split("tune:")[0])
    r = invoke("tune", plain, "--runner", RUNNER, "-q")
    assert r.exit_code == 2 and r.stderr.startswith(f"error: {plain}: tune: the study has no tune: block")


def test_tune_file_with_fluid_variable_and_references_writes_valid_best_files(tmp_path):
    """A kind: tune file naming its study; the best files reproduce the best trial."""
    (tmp_path / "base.yaml").write_text(
        "kind: study\nname: vc\nbase:\n  vehicle: defender110\n  soil: clay\n  layout: O-VC-O\n"
        "  fluid: B\n  manoeuvre: {type: drawbar_pull}\nmatrix:\n  soil: [clay, sand]\n")
    (tmp_path / "t.yaml").write_text(
        "kind: tune\nname: vc-nu0\nstudy: base.yaml\ntune:\n  variables:\n"
        "    - {path: fluids.centre.nominal_viscosity_m2_per_s, low: 0.01, high: 3.0, scale: log}\n"
        "  objectives:\n    - {metric: max_drawbar_pull_N, goal: maximize, reduce: min}\n"
        "  references:\n    A: {fluid: A}\n    D: {fluid: D}\n"
        "    B at 1: {fluids.centre.nominal_viscosity_m2_per_s: 1.0}\n"
        "  start: [{fluids.centre.nominal_viscosity_m2_per_s: 1.0}]\n"
        "  budget: {trials: 4, seed: 3}\n")
    out = tmp_path / "o"
    runner = "test_tune:viscosity_run_case"
    r = invoke("tune", tmp_path / "t.yaml", "--out", out, "-j", "1", "--runner", runner, "-q", "--format", "json")
    assert r.exit_code == 0, r.stderr
    doc = json.loads(r.stdout)
    refs = {x["reference"]: x for x in doc["references"]}
    assert refs["A"]["fluids.centre.nominal_viscosity_m2_per_s"] == 1.0
    assert refs["D"]["fluids.centre.nominal_viscosity_m2_per_s"] == 0.001
    # the references' objective from the runner's law: each wheel's force grows by 500 N a decade
    assert refs["A"]["min_max_drawbar_pull_N"] - refs["D"]["min_max_drawbar_pull_N"] == pytest.approx(4 * 1500.0, rel=0.01)
    # the start point is trial 0: fluid B with fluid A's nu0 scores as A under this runner
    trials = pd.read_csv(out / "trials.csv")
    assert trials.loc[0, "fluids.centre.nominal_viscosity_m2_per_s"] == 1.0
    assert trials.loc[0, "min_max_drawbar_pull_N"] == pytest.approx(refs["A"]["min_max_drawbar_pull_N"])
    # ... and has the cases of the reference at the same values: taken over, not computed again
    ref_case = json.loads((out / "references" / "B-at-1" / "cases" / "clay" / "result.json").read_text())
    trial_case = json.loads((out / trials.loc[0, "run_dir"] / "cases" / "clay" / "result.json").read_text())
    assert trial_case["hash"] == ref_case["hash"] and trial_case["wall_time_s"] == ref_case["wall_time_s"]
    best = out / "best"
    r = invoke("validate", best / "fluid_centre.yaml", best / "study.yaml", "--runner", RUNNER)
    assert r.exit_code == 0, r.stderr
    import yaml

    fluid = yaml.safe_load((best / "fluid_centre.yaml").read_text())
    assert fluid["kind"] == "fluid"
    assert fluid["nominal_viscosity_m2_per_s"] == pytest.approx(doc["best"]["fluids.centre.nominal_viscosity_m2_per_s"])
    assert fluid["critical_shear_rate_per_s"] == 100  # the rest is the base fluid B
    # the best study reproduces the best trial's objective with the written fluid file
    r = invoke("run", best / "study.yaml", "--out", tmp_path / "again", "-j", "1", "--runner", runner,
               "-q", "--no-figures", "--format", "json")
    assert r.exit_code == 0, r.stderr
    pulls = [row["max_drawbar_pull_N"] for row in json.loads(r.stdout)["summary"]]
    assert min(pulls) == pytest.approx(doc["best"]["min_max_drawbar_pull_N"])
    assert invoke("validate", tmp_path / "t.yaml").exit_code == 0


def test_pareto_mask_and_reductions():
    from awdcli.tune.problem import reduce_values
    from awdcli.tune.tables import pareto_mask

    v = np.array([[1.0, 5.0], [2.0, 4.0], [1.5, 3.0], [3.0, 1.0], [0.5, 5.0]])
    assert pareto_mask(v, ["maximize", "maximize"]).tolist() == [True, True, False, True, False]
    assert pareto_mask(v, ["minimize", "minimize"]).tolist() == [False, False, True, True, True]
    vals = {"a": 1.0, "b": 4.0, "c": 7.0}
    assert reduce_values(vals, "mean") == 4.0 and reduce_values(vals, "spread") == 6.0
    assert reduce_values(vals, "weighted_sum", {"a": 2.0, "b": 0.5, "c": 0.0}) == 4.0


def test_two_objectives_use_nsga2_and_the_front_is_not_dominated(tmp_path):
    text = STUDY.format(low=2, high=30, trials=12, seed=0, constraints="")
    text = text.replace("reduce: mean}\n", "reduce: mean}\n    - {metric: max_acceleration_mps2, goal: minimize, reduce: max}\n")
    p = tmp_path / "two.yaml"
    p.write_text(text)
    out = tmp_path / "o"
    r = invoke("tune", p, "--out", out, "-j", "1", "--runner", RUNNER, "-q", "--no-figures")
    assert r.exit_code == 0, r.stderr
    trials = pd.read_csv(out / "trials.csv")
    front = pd.read_csv(out / "pareto.csv")
    objs = trials[["mean_max_speed_kmh", "max_max_acceleration_mps2"]].to_numpy()
    for _, f in front.iterrows():
        better = (objs[:, 0] >= f["mean_max_speed_kmh"]) & (objs[:, 1] <= f["max_max_acceleration_mps2"])
        strictly = (objs[:, 0] > f["mean_max_speed_kmh"]) | (objs[:, 1] < f["max_max_acceleration_mps2"])
        assert not (better & strictly).any()
    assert 1 <= len(front) <= len(trials)


def test_help_has_an_example_and_bad_flags_exit_2(tmp_path):
    r = invoke("tune", "--help")
    assert r.exit_code == 0 and "Example: awdcli tune" in r.stdout
    p = write(tmp_path)
    for args in (["--jobs", "0"], ["--format", "xml"], ["--scheduler", "tcp://x:1"], ["--runner", "nomodule_xyz:run"]):
        r = invoke("tune", p, "--out", tmp_path / "o", *args)
        assert r.exit_code == 2 and r.stderr.startswith("error: <command line>: "), (args, r.stderr)
    assert not (tmp_path / "o").exists()


def pid_run_case(case):
    """The worker's process id as the speed: which process computed a case."""
    t = np.linspace(0.0, 1.0, 3)
    x = float(case.manoeuvre.speed_kmh)
    return pd.DataFrame({"time_s": t, "speed_kmh": np.full(3, float(os.getpid())), "ax_mps2": np.full(3, x)})


def test_jobs_2_keeps_its_two_worker_processes_over_the_trials(tmp_path):
    out = tmp_path / "o"
    r = invoke("tune", write(tmp_path, trials=4), "--out", out, "-j", "2", "--runner", "test_tune:pid_run_case",
               "-q", "--no-figures")
    assert r.exit_code == 0, r.stderr
    trials = pd.read_csv(out / "trials.csv")
    pids = set()
    for d in trials["run_dir"]:
        pids |= set(pd.read_csv(out / d / "summary.csv")["max_speed_kmh"].astype(int))
    assert len(pids) <= 2 and os.getpid() not in pids  # computed in two workers, started once


@settings(max_examples=60, deadline=None)
@given(st.lists(st.tuples(st.floats(-1e3, 1e3), st.floats(-1e3, 1e3)), min_size=1, max_size=25),
       st.sampled_from(["maximize", "minimize"]), st.sampled_from(["maximize", "minimize"]))
def test_pareto_mask_keeps_exactly_the_non_dominated_points(points, g0, g1):
    from awdcli.tune.tables import pareto_mask

    v = np.array(points, dtype=float)
    keep = pareto_mask(v, [g0, g1])
    s = np.array([1.0 if g0 == "maximize" else -1.0, 1.0 if g1 == "maximize" else -1.0])
    x = v * s  # all maximised
    for i in range(len(x)):
        dominated = any(np.all(x[j] >= x[i]) and np.any(x[j] > x[i]) for j in range(len(x)))
        assert keep[i] == (not dominated)
    assert keep.any()  # a finite set always has a front


@settings(max_examples=60, deadline=None)
@given(st.floats(-1e6, 1e6), st.floats(-1e6, 1e6), st.sampled_from(["linear", "log"]))
def test_variable_bounds_are_accepted_exactly_when_ordered(low, high, scale):
    from pydantic import ValidationError

    from awdcli.config.schemas.tune import VariableConfig

    ok = low < high and (scale == "linear" or low > 0)
    try:
        VariableConfig(path="manoeuvre.speed_kmh", low=low, high=high, scale=scale)
    except ValidationError as exc:
        assert not ok, exc
        assert ("wrong way round" in str(exc)) == (not low < high)
    else:
        assert ok


@settings(max_examples=60, deadline=None)
@given(st.lists(st.floats(-100, 100), min_size=1, max_size=6), st.floats(-50, 50), st.floats(0, 50))
def test_constraint_all_is_feasible_exactly_when_every_case_is_within_the_bounds(xs, lo, width):
    """Violation of reduce 'all' = worst distance outside [lo, hi] over the cases (<= 0 inside)."""
    from awdcli.config.schemas.tune import ConstraintConfig
    from awdcli.tune.problem import Evaluation, evaluate

    hi = lo + width + 1e-3
    ids = [f"c{i}" for i in range(len(xs))]

    class _P:  # the parts of a TuneProblem that evaluate() reads
        objectives = []
        constraints = [ConstraintConfig(metric="max_speed_kmh", min=lo, max=hi)]
        rows = [{"case_id": c} for c in ids]

    summary = pd.DataFrame({"case_id": ids, "status": "ok", "max_speed_kmh": xs})
    ev: Evaluation = evaluate(_P(), summary)  # type: ignore[arg-type]
    worst = max(max(x - hi, lo - x) for x in xs)
    assert ev.violations[0] == pytest.approx(worst)
    assert ev.feasible == all(lo <= x <= hi for x in xs)


@pytest.mark.slow
def test_dask_executor_gives_the_local_search(tmp_path):
    distributed = pytest.importorskip("distributed")
    p = write(tmp_path, trials=4, seed=5)
    r = invoke("tune", p, "--out", tmp_path / "local", "-j", "1", "--runner", RUNNER, "-q", "--no-figures")
    assert r.exit_code == 0, r.stderr
    with distributed.LocalCluster(n_workers=1, threads_per_worker=2, processes=False,
                                  dashboard_address=None, silence_logs=40) as cluster:
        r = invoke("tune", p, "--out", tmp_path / "dask", "--executor", "dask", "--scheduler",
                   cluster.scheduler_address, "--runner", RUNNER, "-q", "--no-figures")
    assert r.exit_code == 0, r.stderr
    cols = ["trial", "manoeuvre.speed_kmh", "manoeuvre.towing_force_rate_N_per_s", "mean_max_speed_kmh"]
    a = pd.read_csv(tmp_path / "local" / "trials.csv")[cols]
    b = pd.read_csv(tmp_path / "dask" / "trials.csv")[cols]
    pd.testing.assert_frame_equal(a, b)


def test_categorical_fluid_file_and_integer_tab_count_give_fluid_and_device_files(tmp_path):
    (tmp_path / "t.yaml").write_text(
        "kind: study\nname: vc-choice\nbase:\n  vehicle: defender110\n  soil: clay\n  layout: O-VC-O\n"
        "  manoeuvre: {type: drawbar_pull}\n"
        "tune:\n  variables:\n    - {path: fluid, choices: [D, A, C]}\n"
        "    - {path: devices.centre.inner_plate.n_tabs, type: int, low: 18, high: 30}\n"
        "  objectives:\n    - {metric: max_drawbar_pull_N, goal: maximize}\n"
        "  sampler: {startup_trials: 3}\n  budget: {trials: 6, seed: 2}\n")
    out = tmp_path / "o"
    r = invoke("tune", tmp_path / "t.yaml", "--out", out, "-j", "1", "--runner", "test_tune:viscosity_run_case",
               "-q", "--no-figures", "--format", "json")
    assert r.exit_code == 0, r.stderr
    best = json.loads(r.stdout)["best"]
    import yaml

    from awdcli.config import load_fluid

    fluid = yaml.safe_load((out / "best" / "fluid_centre.yaml").read_text())
    device = yaml.safe_load((out / "best" / "device_centre.yaml").read_text())
    assert fluid["nominal_viscosity_m2_per_s"] == load_fluid(best["fluid"]).nominal_viscosity_m2_per_s
    assert device["kind"] == "device" and device["inner_plate"]["n_tabs"] == best["devices.centre.inner_plate.n_tabs"]
    assert isinstance(device["inner_plate"]["n_tabs"], int)
    trials = pd.read_csv(out / "trials.csv")
    # the runner rewards the stiffest fluid: the best trial has the best choice among those tried
    assert best["fluid"] == min(set(trials["fluid"]), key="ACD".index)
    r = invoke("validate", out / "best" / "fluid_centre.yaml", out / "best" / "device_centre.yaml",
               out / "best" / "study.yaml")
    assert r.exit_code == 0, r.stderr


def test_two_workers_share_one_study_and_its_budget(tmp_path):
    p = write(tmp_path, trials=6)
    out = tmp_path / "o"
    env = dict(os.environ, PYTHONPATH=os.pathsep.join([str(TESTS), os.environ.get("PYTHONPATH", "")]),
               AWDCLI_TEST_SLEEP="0.5")
    cmd = [sys.executable, "-m", "awdcli", "tune", str(p), "--out", str(out), "-j", "1", "--runner", RUNNER,
           "--no-figures", "-q"]
    out.mkdir()
    procs = [subprocess.Popen(cmd, env=env, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
             for _ in range(2)]
    for proc in procs:
        _, err = proc.communicate(timeout=180)
        assert proc.returncode == 0, err
    trials = pd.read_csv(out / "trials.csv")
    assert (trials["state"] == "complete").sum() == 6
    assert trials["worker"].nunique() == 2  # both took trials of the one study


def test_no_feasible_trial_exits_1_without_best_files(tmp_path):
    cons = "  constraints:\n    - {metric: max_acceleration_mps2, max: 0.1}\n"  # x / 10 >= 0.2
    out = tmp_path / "o"
    r = invoke("tune", write(tmp_path, trials=3, constraints=cons), "--out", out, "-j", "1", "--runner", RUNNER,
               "--no-figures")
    assert r.exit_code == 1 and "no feasible trial among 3 finished" in r.stderr
    assert len(pd.read_csv(out / "trials.csv")) == 3 and not (out / "best").exists()
    assert pd.read_csv(out / "pareto.csv").empty


def test_shipped_tune_examples_validate_and_pick_their_samplers():
    import optuna

    from awdcli.config.tuning import load_tune
    from awdcli.tune.problem import build_problem
    from awdcli.tune.search import make_sampler

    root = TESTS.parent / "studies" / "tune"
    r = invoke("validate", root / "vc_fluid.yaml", root / "split_and_fluid.yaml")
    assert r.exit_code == 0, r.stderr
    vc = build_problem(load_tune(root / "vc_fluid.yaml"))
    assert isinstance(make_sampler(vc), optuna.samplers.TPESampler)
    assert sorted(vc.tune.references) == ["A", "B", "C", "D"] and len(vc.base.cases) == 4
    split = build_problem(load_tune(root / "split_and_fluid.yaml"))
    assert len(split.objectives) == 2 and isinstance(make_sampler(split), optuna.samplers.NSGAIISampler)


def test_a_constraint_on_the_energy_residual_is_accepted(tmp_path):
    # energy_residual_pct is a run diagnostic of every summary (docs/model.md), not a metric
    # group, and the example of a constraint
    p = tmp_path / "t.yaml"
    p.write_text(
        "kind: study\nname: energy\nbase:\n  vehicle: defender110\n  soil: clay\n  layout: O-VC-O\n"
        "  manoeuvre: {type: acceleration, duration_s: 2.0}\n"
        "tune:\n  variables:\n    - {path: fluids.centre.nominal_viscosity_m2_per_s, low: 0.003, high: 10.0, scale: log}\n"
        "  objectives:\n    - {metric: max_speed_kmh, goal: maximize}\n"
        "  constraints:\n    - {metric: energy_residual_pct, max: 1.0}\n  budget: {trials: 2}\n")
    r = invoke("validate", p)
    assert r.exit_code == 0, r.stderr
