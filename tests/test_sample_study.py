"""Sampled studies end to end with an analytic case runner: ordinary cases with ids, hashes
and time series; indices, percentiles, probabilities and robustness against closed forms;
cache reuse, resume after a killed run, ``awdcli report``; the one-line input errors."""

import math
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
from scipy import stats
from typer.testing import CliRunner

from awdcli.cli.app import app
from awdcli.sample.analysis import sobol_indices
from awdcli.sample.outputs import evaluate
from awdcli.sample.plan import prepare_file, write_plan
from awdcli.study.engine import run_study
from awdcli.study.executors import SerialExecutor
from test_sample_runners import linear_response

ROOT = Path(__file__).resolve().parents[1]
TESTS = Path(__file__).resolve().parent
RUNNER = "test_sample_runners:linear_run_case"

STUDY = """\
kind: study
name: linear
base:
  vehicle: defender110
  soil: loam
  layout: O-L-O
  manoeuvre: {{type: acceleration, duration_s: 1.0}}
matrix:
  layout: {layouts}
metrics: [max_speed_kmh]
sample:
  design: {design}
  n: {n}
  seed: 3
  parameters:
    soil.cohesion_N_per_cm2: {{dist: truncnormal, mean: 23, std: 5, low: 0, unit: kPa}}
    soil.friction_angle_deg: {{dist: normal, mean: 25, std: 1.5}}
  go: ["max_speed_kmh > 30"]
  robustness:
    - {{metric: max_speed_kmh, reference: {{layout: O-L-O}}}}
"""
# Y = 2 c + phi with c ~ N(2.3, 0.5) N/cm^2 (truncated at 0, 4.6 sigma away) and phi ~ N(25, 1.5) deg
MEAN, VAR_C, VAR_PHI = 2 * 2.3 + 25.0, 4 * 0.25, 2.25
SD = math.sqrt(VAR_C + VAR_PHI)


def write(tmp_path, design="saltelli", n=16, layouts="[O-L-O, O-O-O]", extra=""):
    p = tmp_path / "study.yaml"
    p.write_text(STUDY.format(design=design, n=n, layouts=layouts) + extra)
    return p


@pytest.fixture
def calls(tmp_path, monkeypatch):
    f = tmp_path / "calls.txt"
    monkeypatch.setenv("AWDCLI_TEST_CALLS", str(f))

    def read():
        return sorted(f.read_text().split()) if f.exists() else []

    read.reset = lambda: f.exists() and f.unlink()
    return read


def run(path, out, figures=False):
    prepared, plan = prepare_file(path, runner=RUNNER)
    write_plan(prepared, plan, out)
    res = run_study(prepared, out, SerialExecutor(), progress=False, figures=False)
    return prepared, plan, res, evaluate(out, figures=figures)


def test_saltelli_study_cases_indices_go_and_robustness(tmp_path, calls):
    out = tmp_path / "out"
    prepared, plan, res, rep = run(write(tmp_path), out, figures=True)
    rows = 16 * (2 + 2)
    assert len(prepared.cases) == 2 * rows and res.exit_code == 0
    assert prepared.cases[5].case_id == "O-L-O_sample5" and prepared.cases[rows].case_id == "O-O-O_sample0"
    assert len({c.case_hash for c in prepared.cases}) == 2 * rows
    assert (out / "cases" / "O-O-O_sample7" / "timeseries.parquet").is_file()
    # every case saw its design row, converted from kPa to the field's N/cm^2
    samples = pd.read_csv(out / "samples.csv").set_index("case_id")
    c7 = next(c for c in prepared.cases if c.case_id == "O-O-O_sample7")
    assert c7.resolved.soil.cohesion_N_per_cm2 == pytest.approx(samples.loc["O-O-O_sample7", "soil.cohesion_N_per_cm2"])
    np.testing.assert_allclose(samples.loc[[f"O-L-O_sample{i}" for i in range(rows)], "soil.cohesion_N_per_cm2"],
                               plan.values[:, 0])
    assert 1.0 < plan.values[:, 0].mean() < 4.0  # N/cm^2, not kPa

    sens = pd.read_csv(out / "sensitivity.csv")
    ref = sens[sens.layout == "O-L-O"].set_index("parameter")
    direct = sobol_indices([linear_response(c, p, "O-L-O") for c, p in plan.values], plan.names)
    np.testing.assert_allclose(ref.loc[plan.names, "S1"], direct["S1"], rtol=1e-9)
    analytic = np.array([VAR_C, VAR_PHI]) / (VAR_C + VAR_PHI)
    np.testing.assert_allclose(ref.loc[plan.names, "S1"], analytic, atol=0.3)  # N = 16: coarse
    np.testing.assert_allclose(ref.loc[plan.names, "ST"], analytic, atol=0.3)
    assert ref.loc["soil.friction_angle_deg", "rank_correlation"] > ref.loc["soil.cohesion_N_per_cm2", "rank_correlation"] > 0

    go = pd.read_csv(out / "go.csv").set_index("layout")
    p_go = 1 - stats.norm.cdf((30 - MEAN) / SD)
    assert abs(go.loc["O-L-O", "probability"] - p_go) < 3 * math.sqrt(p_go * (1 - p_go) / rows)
    rob = pd.read_csv(out / "robustness.csv").set_index("layout")
    p_beats = stats.norm.cdf(0.5)  # O-O-O adds 0.5 + (phi - 25) / 1.5
    assert abs(rob.loc["O-O-O", "p_beats"] - p_beats) < 3 * math.sqrt(p_beats * (1 - p_beats) / rows)
    assert np.isnan(rob.loc["O-L-O", "p_beats"]) and rob.loc["O-O-O", "n"] == rows
    names = sorted(p.name for p in rep.figures)
    assert names == ["go_probability.png", "mobility_map.png", "rating_bars.png", "sobol.png",
                     "uncertainty_bars.png"] and rep.errors == []

    # awdcli report re-renders the tables and charts from the stored results
    before = {n: pd.read_csv(out / n) for n in ("uncertainty.csv", "go.csv", "robustness.csv", "sensitivity.csv")}
    for p in (out / "figures").glob("*.png"):
        p.unlink()
    (out / "uncertainty.csv").unlink()
    calls.reset()
    r = CliRunner().invoke(app, ["report", str(out)])
    assert r.exit_code == 0, r.output
    assert calls() == []
    for n, df in before.items():
        pd.testing.assert_frame_equal(pd.read_csv(out / n), df)
    assert {p.name for p in (out / "figures").glob("*.png")} >= set(names)


def test_lhs_percentiles_within_sampling_error(tmp_path, calls):
    n = 64
    _, _, _, rep = run(write(tmp_path, design="lhs", n=n, layouts="[O-L-O]"), tmp_path / "out")
    u = rep.tables["uncertainty.csv"].set_index("metric").loc["max_speed_kmh"]
    for p in (5, 50, 95):
        q = stats.norm.ppf(p / 100, MEAN, SD)
        se = math.sqrt(p / 100 * (1 - p / 100) / n) / stats.norm.pdf(q, MEAN, SD)
        assert abs(u[f"p{p}"] - q) < 3 * se, (p, u[f"p{p}"], q)
    assert abs(u["mean"] - MEAN) < 3 * SD / math.sqrt(n) and abs(u["std"] / SD - 1) < 0.25
    assert "S1" not in rep.tables["sensitivity.csv"].columns  # rank correlations only without saltelli


def test_rerun_uses_the_cache_and_a_killed_run_resumes(tmp_path, calls):
    p = write(tmp_path, design="lhs", n=6, layouts="[O-L-O]")
    out = tmp_path / "out"
    env = dict(os.environ, PYTHONPATH=os.pathsep.join([str(TESTS), os.environ.get("PYTHONPATH", "")]),
               AWDCLI_TEST_SLEEP="60", AWDCLI_TEST_SLEEP_CASE="_sample3")
    proc = subprocess.Popen([sys.executable, "-m", "awdcli", "run", str(p), "--out", str(out), "-j", "1",
                             "--runner", RUNNER, "-q"], env=env, stdout=subprocess.DEVNULL,
                            stderr=subprocess.PIPE, start_new_session=True)
    done = lambda: sorted(d.name for d in (out / "cases").glob("*") if (d / "result.json").exists())  # noqa: E731
    deadline = time.time() + 90
    while time.time() < deadline and len(done()) < 3:
        time.sleep(0.1)
    os.killpg(proc.pid, signal.SIGKILL)
    proc.wait()
    assert done() == ["O-L-O_sample0", "O-L-O_sample1", "O-L-O_sample2"]
    assert (out / "samples.csv").is_file() and not (out / "uncertainty.csv").exists()
    calls.reset()
    _, _, res, first = run(p, out)
    assert calls() == ["O-L-O_sample3", "O-L-O_sample4", "O-L-O_sample5"] and res.cached == 3
    calls.reset()
    _, _, res, again = run(p, out)
    assert calls() == [] and res.cached == 6 and res.computed == 0
    pd.testing.assert_frame_equal(first.tables["uncertainty.csv"], again.tables["uncertainty.csv"])
    # a changed distribution is a new sample: its cases are new cache entries
    p.write_text(p.read_text().replace("std: 1.5", "std: 1.6"))
    calls.reset()
    _, _, res, _ = run(p, out)
    assert len(calls()) == 6 and res.cached == 0


def _error(tmp_path, text):
    p = tmp_path / "bad.yaml"
    p.write_text(text)
    r = CliRunner().invoke(app, ["run", str(p), "--out", str(tmp_path / "o"), "--runner", RUNNER, "-q"])
    assert r.exit_code == 2, r.output
    lines = r.stderr.strip().splitlines()
    assert len(lines) == 1 and "Traceback" not in r.output
    assert not (tmp_path / "o").exists()
    return lines[0], str(p)


BASE = STUDY.format(design="lhs", n=8, layouts="[O-L-O]")


@pytest.mark.parametrize("old, new, field, problem", [
    ("std: 1.5", "std: -1.5", "sample.parameters.soil.friction_angle_deg.std",
     "a standard deviation must be > 0, got -1.5"),
    ("{dist: normal, mean: 25, std: 1.5}", "{dist: lognormal, median: 0, cv: 0.1}",
     "sample.parameters.soil.friction_angle_deg.median", "a lognormal median must be > 0, got 0"),
    ("design: lhs\n  n: 8", "design: saltelli\n  n: 12", "sample.n",
     "the saltelli design needs a power-of-two base count (e.g. 8 or 16), got 12"),
    ("layout: [O-L-O]", "layout: [O-L-O]\n  soil.friction_angle_deg: [24, 26]",
     "sample.parameters.soil.friction_angle_deg",
     "the matrix also varies 'soil.friction_angle_deg': a path is varied by the matrix or sampled, not both"),
    ("layout: [O-L-O]", "layout: [O-L-O]\n  soil: [loam, clay]", "sample.parameters.soil.cohesion_N_per_cm2",
     "the matrix also varies 'soil': a path is varied by the matrix or sampled, not both (a relative "
     "distribution may scale a field of a value the matrix varies)"),
    ("soil.friction_angle_deg: {", "soil.friction_angle: {", "sample.parameters.soil.friction_angle",
     "the case has no field 'soil.friction_angle'"),
    ("mean: 25, std: 1.5}", "mean: 25, std: 1.5, unit: kPa}", "sample.parameters.soil.friction_angle_deg.unit",
     "cannot convert kPa (pressure) to deg (angle)"),
    ("{dist: normal, mean: 25, std: 1.5}", "{dist: normal, mean: 1, std: 1.5}",
     "sample.parameters.soil.friction_angle_deg", "the sampled value"),
    ('go: ["max_speed_kmh > 30"]', 'go: ["max_speed > 30"]', "sample.go[0]", "unknown metric 'max_speed'"),
])
def test_bad_sample_input_is_one_line(tmp_path, old, new, field, problem):
    assert old in BASE
    line, path = _error(tmp_path, BASE.replace(old, new))
    assert line.startswith(f"error: {path}: ") and f": {field}: " in line and problem in line, line


def test_relative_sample_scales_each_soil_of_the_matrix(tmp_path):
    text = BASE.replace("layout: [O-L-O]", "soil: [loam, clay]").replace(
        "{dist: truncnormal, mean: 23, std: 5, low: 0, unit: kPa}",
        "{dist: lognormal, median: 1.0, cv: 0.1, relative: true}").replace(
        "{dist: normal, mean: 25, std: 1.5}", "{dist: normal, mean: 1.0, std: 0.05, relative: true}").replace(
        "{metric: max_speed_kmh, reference: {layout: O-L-O}}", "{metric: max_speed_kmh, reference: {soil: loam}}")
    p = tmp_path / "rel.yaml"
    p.write_text(text)
    prepared, plan = prepare_file(p, runner=RUNNER)
    by = {c.case_id: c.resolved.soil.cohesion_N_per_cm2 for c in prepared.cases}
    from awdcli.config import load_soil

    for soil in ("loam", "clay"):
        nominal = load_soil(soil).cohesion_N_per_cm2
        np.testing.assert_allclose([by[f"{soil}_sample{i}"] for i in range(8)], nominal * plan.values[:, 0])


def test_shipped_uncertainty_study_validates_and_prepares():
    path = ROOT / "studies" / "uncertainty" / "layouts_loam.yaml"
    r = CliRunner().invoke(app, ["validate", str(path)])
    assert r.exit_code == 0, r.output
    prepared, plan = prepare_file(path)
    layouts = {c.descriptors["layout"] for c in prepared.cases}
    assert len(layouts) == 7 and plan.config.design == "saltelli" and plan.config.go
    assert len(prepared.cases) == 7 * plan.rows
    assert {c.resolved.soil.name for c in prepared.cases} == {"loam"}
    assert plan.robustness[0]["reference"] == {"layout": "O-L-O"}


def test_the_road_grade_of_a_manoeuvre_can_be_sampled_for_a_map_of_soil_strength_against_grade(tmp_path, calls):
    p = tmp_path / "study.yaml"
    p.write_text(STUDY.format(design="lhs", n=12, layouts="[O-L-O]").replace(
        "    soil.friction_angle_deg: {dist: normal, mean: 25, std: 1.5}\n",
        "    soil.friction_angle_deg: {dist: normal, mean: 25, std: 1.5}\n"
        "    manoeuvre.road.grade_pct: {dist: uniform, low: 0.0, high: 40.0}\n")
        + "  figures:\n    - {type: mobility_map, x: soil.cohesion_N_per_cm2, y: manoeuvre.road.grade_pct, z: go}\n")
    out = tmp_path / "out"
    prepared, plan, res, rep = run(p, out, figures=True)
    assert res.exit_code == 0 and "manoeuvre.road.grade_pct" in plan.names
    samples = pd.read_csv(out / "samples.csv").set_index("case_id")
    grades = [c.resolved.manoeuvre.road.grade_pct for c in prepared.cases]
    np.testing.assert_allclose(grades, samples.loc[[c.case_id for c in prepared.cases], "manoeuvre.road.grade_pct"])
    assert 0.0 <= min(grades) < 10.0 and 30.0 < max(grades) <= 40.0
    assert [f.name for f in rep.figures] == ["mobility_map.png"] and rep.errors == []
