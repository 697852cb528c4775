"""Study execution with a test case runner: cache, invalidation, resume, failure isolation,
executors (serial, local processes, Dask) giving identical summaries."""

import json
import os
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

import pandas as pd
import pytest

from awdcli.study.engine import run_study
from awdcli.study.executors import ProcessExecutor, SerialExecutor
from awdcli.study.load import prepare_study_file

ROOT = Path(__file__).resolve().parents[1]
TESTS = Path(__file__).resolve().parent
RUNNER = "test_study_runners:toy_run_case"

STUDY = """\
kind: study
name: toy
base:
  vehicle: defender110
  soil: {soil}
  layout: O-L-O
  manoeuvre: {{type: drawbar_pull}}
matrix:
  layout: [O-O-O, O-L-O]
  manoeuvre.speed_kmh: {speeds}
"""


def write_study(tmp_path, speeds="[15, 16]", soil="mysoil.yaml"):
    shutil.copy(ROOT / "soils" / "clay.yaml", tmp_path / "mysoil.yaml")
    p = tmp_path / "study.yaml"
    p.write_text(STUDY.format(speeds=speeds, soil=soil))
    return p


@pytest.fixture
def calls(tmp_path, monkeypatch):
    f = tmp_path / "calls.txt"
    monkeypatch.setenv("AWDCLI_TEST_CALLS", str(f))
    monkeypatch.setenv("AWDCLI_TEST_SLEEP", "0")

    def read():
        return sorted(f.read_text().split()) if f.exists() else []

    def reset():
        if f.exists():
            f.unlink()

    read.reset = reset
    return read


def run(path, out, executor=None, force=False, figures=False):
    st = prepare_study_file(path, runner=RUNNER)
    return run_study(st, out, executor or SerialExecutor(), force=force, progress=False, figures=figures)


def test_outputs_and_metrics(tmp_path, calls):
    res = run(write_study(tmp_path), tmp_path / "out", figures=True)
    s = res.summary
    assert list(s["case_id"]) == ["O-O-O_speed-kmh15", "O-O-O_speed-kmh16", "O-L-O_speed-kmh15", "O-L-O_speed-kmh16"]
    assert (s["status"] == "ok").all() and res.exit_code == 0
    assert {"layout", "manoeuvre.speed_kmh", "soil", "manoeuvre", "max_drawbar_pull_N",
            "motion_efficiency", "wall_time_s", "hash"} <= set(s.columns)
    out = tmp_path / "out"
    for name in ("summary.csv", "summary.parquet", "ratings.csv", "study.resolved.yaml"):
        assert (out / name).is_file()
    assert (out / "cases" / "O-L-O_speed-kmh15" / "timeseries.parquet").is_file()
    doc = json.loads((out / "cases" / "O-L-O_speed-kmh15" / "result.json").read_text())
    assert doc["status"] == "ok" and len(doc["hash"]) == 64
    r = pd.read_csv(out / "ratings.csv")
    # default rating: layouts against O-L-O per speed
    assert set(r.loc[r.case_id.str.startswith("O-L-O"), "rating_pct"]) == {100.0}
    assert any(p.name.startswith("rating_") for p in res.figures)
    assert res.figure_errors == []


def test_default_rating_does_not_group_by_what_is_zipped_with_the_layout(tmp_path, calls):
    p = write_study(tmp_path)
    p.write_text(p.read_text().replace("manoeuvre.speed_kmh: [15, 16]",
                                       "manoeuvre.speed_kmh: [15, 16]\n  manoeuvre.initial_towing_force_N: [1000, 2000]"
                                       "\nzip: [[layout, manoeuvre.initial_towing_force_N]]"))
    res = run(p, tmp_path / "out")
    assert res.exit_code == 0
    r = pd.read_csv(tmp_path / "out" / "ratings.csv")
    # grouped by speed only: each group holds both layouts, the O-O-O rated against O-L-O
    assert len(r) == 4 and set(r.loc[r.case_id.str.startswith("O-L-O"), "rating_pct"]) == {100.0}
    assert r.loc[r.case_id.str.startswith("O-O-O"), "rating_pct"].notna().all()


def test_cache_hits_and_force(tmp_path, calls):
    p = write_study(tmp_path)
    run(p, tmp_path / "out")
    assert len(calls()) == 4
    calls.reset()
    res = run(p, tmp_path / "out")
    assert calls() == [] and res.cached == 4 and res.computed == 0
    res = run(p, tmp_path / "out", force=True)
    assert len(calls()) == 4 and res.computed == 4


def test_changed_code_invalidates_the_cache(tmp_path, calls, monkeypatch):
    """Results of other code (an upgrade from source, a local edit) are not reused."""
    from awdcli.study import hashing

    p = write_study(tmp_path)
    first = run(p, tmp_path / "out").summary
    calls.reset()
    monkeypatch.setattr(hashing, "code_fingerprint", lambda root=hashing.PACKAGE_DIR: "other code")
    res = run(p, tmp_path / "out")
    assert len(calls()) == 4 and res.cached == 0 and res.computed == 4
    assert (first["hash"] != res.summary["hash"]).all()


def test_changed_input_file_invalidates_only_its_cases(tmp_path, calls):
    p = write_study(tmp_path)
    first = run(p, tmp_path / "out").summary
    calls.reset()
    soil = tmp_path / "mysoil.yaml"
    soil.write_text(soil.read_text().replace("cohesion_N_per_cm2: 3.5", "cohesion_N_per_cm2: 3.6"))
    second = run(p, tmp_path / "out").summary
    assert len(calls()) == 4  # every case uses the soil
    assert (first["hash"] != second["hash"]).all()
    calls.reset()
    p.write_text(p.read_text().replace("[15, 16]", "[15, 16, 18]"))
    third = run(p, tmp_path / "out")
    assert calls() == ["18", "18"] and third.cached == 4


def test_changed_metric_list_recomputes_metrics_not_cases(tmp_path, calls):
    p = write_study(tmp_path)
    run(p, tmp_path / "out")
    calls.reset()
    p.write_text(p.read_text() + "metrics: [max_drawbar_pull_N, slip_at_max_drawbar_pull]\n")
    res = run(p, tmp_path / "out")
    assert calls() == []
    assert "motion_efficiency" not in res.summary.columns
    assert res.summary["max_drawbar_pull_N"].notna().all()


def test_failure_isolated_and_recorded(tmp_path, calls):
    res = run(write_study(tmp_path, speeds="[13, 15]"), tmp_path / "out")
    s = res.summary.set_index("case_id")
    assert s.loc["O-L-O_speed-kmh15", "status"] == "ok"
    assert s.loc["O-L-O_speed-kmh13", "status"] == \
        "failed: step size underflow at t=1.25 s (channel omega_FL_radps)"
    assert pd.isna(s.loc["O-L-O_speed-kmh13", "max_drawbar_pull_N"])
    assert res.failed == 2 and res.exit_code == 1
    calls.reset()
    run(write_study(tmp_path, speeds="[13, 15]"), tmp_path / "out")
    assert calls() == ["13", "13"]  # failed cases are computed again, ok ones are cached


def test_local_processes_and_dead_worker(tmp_path, calls, monkeypatch):
    monkeypatch.setenv("PYTHONPATH", os.pathsep.join([str(TESTS), os.environ.get("PYTHONPATH", "")]))
    p = write_study(tmp_path, speeds="[13, 15]")
    st = prepare_study_file(p, runner="test_study_runners:crashing_run_case")
    res = run_study(st, tmp_path / "out", ProcessExecutor(2), progress=False, figures=False)
    s = res.summary.set_index("case_id")
    assert s.loc["O-O-O_speed-kmh15", "status"] == "ok"
    assert s.loc["O-L-O_speed-kmh15", "status"] == "ok"
    assert s.loc["O-O-O_speed-kmh13", "status"].startswith("failed: worker process terminated")
    serial = run(write_study(tmp_path, speeds="[15]"), tmp_path / "serial").summary
    par = res.summary[res.summary.case_id.str.endswith("15")].reset_index(drop=True)
    cols = [c for c in serial.columns if c not in ("wall_time_s", "hash")]  # runners differ
    pd.testing.assert_frame_equal(serial[cols], par[cols])


def test_resume_after_killed_run(tmp_path, calls):
    p = write_study(tmp_path, speeds="[15, 16, 17, 18]")
    out = tmp_path / "out"
    env = dict(os.environ, PYTHONPATH=os.pathsep.join([str(TESTS), os.environ.get("PYTHONPATH", "")]),
               AWDCLI_TEST_SLEEP="60")
    proc = subprocess.Popen([sys.executable, "-m", "awdcli", "run", str(p), "--out", str(out), "-j", "1",
                             "--runner", RUNNER, "-q"], env=env, stdout=subprocess.DEVNULL,
                            stderr=subprocess.PIPE, start_new_session=True)
    # wait until the two cases before the sleeping one are stored, then kill the run
    deadline = time.time() + 60
    done = lambda: [d.name for d in (out / "cases").glob("*") if (d / "result.json").exists()]  # noqa: E731
    while time.time() < deadline and len(done()) < 2:
        time.sleep(0.1)
    os.killpg(proc.pid, signal.SIGKILL)
    proc.wait()
    assert sorted(done()) == ["O-O-O_speed-kmh15", "O-O-O_speed-kmh16"]
    assert not (out / "summary.csv").exists()  # no summary that looks complete
    calls.reset()
    res = run(p, out)
    assert sorted(calls()) == ["15", "16", "17", "17", "18", "18"]
    assert res.cached == 2 and (res.summary["status"] == "ok").all() and len(res.summary) == 8


@pytest.mark.slow
def test_dask_and_local_executors_identical(tmp_path, calls, monkeypatch):
    distributed = pytest.importorskip("distributed")
    from awdcli.study.executors import DaskExecutor

    monkeypatch.setenv("PYTHONPATH", os.pathsep.join([str(TESTS), os.environ.get("PYTHONPATH", "")]))
    p = write_study(tmp_path, speeds="[13, 15, 16]")
    local = run(p, tmp_path / "local").summary
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                  dashboard_address=None, silence_logs=40) as cluster:
        st = prepare_study_file(p, runner=RUNNER)
        res = run_study(st, tmp_path / "dask", DaskExecutor(cluster.scheduler_address), progress=False,
                        figures=False)
    cols = [c for c in local.columns if c != "wall_time_s"]
    pd.testing.assert_frame_equal(local[cols], res.summary[cols])
    assert res.exit_code == 1  # the 13 km/h cases fail on both


def test_ctrl_c_while_an_outcome_is_stored_stops_the_running_cases_at_once(tmp_path, calls, monkeypatch):
    """A Ctrl-C that arrives between two outcomes (the study storing one) must not wait for
    the cases still running in the workers (here one sleeping 60 s)."""
    import multiprocessing

    from awdcli.study import engine

    monkeypatch.setenv("AWDCLI_TEST_SLEEP", "60")

    def interrupted(self, *args, **kwargs):
        raise KeyboardInterrupt

    monkeypatch.setattr(engine.StudyProgress, "case_done", interrupted)
    p = write_study(tmp_path, speeds="[15, 17]")
    st = prepare_study_file(p, runner=RUNNER)
    t0 = time.monotonic()
    with pytest.raises(KeyboardInterrupt):
        run_study(st, tmp_path / "out", ProcessExecutor(2), progress=False, figures=False)
    assert time.monotonic() - t0 < 30
    deadline = time.monotonic() + 10
    while multiprocessing.active_children() and time.monotonic() < deadline:
        time.sleep(0.1)
    assert multiprocessing.active_children() == []


def _terminal_sigint() -> None:
    """Start the child with Ctrl-C handled as from a terminal: an ignored SIGINT is inherited
    (a test runner's worker process may ignore it), and Python keeps it ignored."""
    signal.signal(signal.SIGINT, signal.SIG_DFL)


def test_ctrl_c_exits_130_and_resumes(tmp_path, calls):
    p = write_study(tmp_path, speeds="[15, 17]")
    out = tmp_path / "out"
    env = dict(os.environ, PYTHONPATH=os.pathsep.join([str(TESTS), os.environ.get("PYTHONPATH", "")]),
               AWDCLI_TEST_SLEEP="60")
    proc = subprocess.Popen([sys.executable, "-m", "awdcli", "run", str(p), "--out", str(out), "-j", "2",
                             "--runner", RUNNER, "--no-figures"], env=env, stdout=subprocess.DEVNULL,
                            stderr=subprocess.PIPE, text=True, start_new_session=True,
                            preexec_fn=_terminal_sigint)
    deadline = time.time() + 90
    while time.time() < deadline and len(list((out / "cases").glob("*/result.json"))) < 2:
        time.sleep(0.1)
    time.sleep(0.3)
    os.killpg(proc.pid, signal.SIGINT)  # what Ctrl-C in a terminal sends
    try:
        _, err = proc.communicate(timeout=30)
    finally:
        if proc.poll() is None:
            os.killpg(proc.pid, signal.SIGKILL)
    assert proc.returncode == 130, err
    assert "error: interrupted" in err and "Traceback" not in err
    assert not (out / "summary.csv").exists()
    calls.reset()
    res = run(p, out)
    assert sorted(calls()) == ["17", "17"] and res.cached == 2


def test_rated_metric_added_and_unknown_rating_metric_rejected(tmp_path):
    from awdcli.errors import InputError

    p = write_study(tmp_path)
    p.write_text(p.read_text() + "metrics: [max_drawbar_power_W]\n"
                 "ratings: [{metric: max_tractive_efficiency, reference: {layout: O-L-O}}]\n")
    st = prepare_study_file(p, runner=RUNNER)
    assert st.cases[0].request.singles == ("max_drawbar_power_W", "max_tractive_efficiency")
    p.write_text(p.read_text().replace("metric: max_tractive_efficiency", "metric: best_N"))
    with pytest.raises(InputError, match="unknown metric") as e:
        prepare_study_file(p, runner=RUNNER)
    assert e.value.field == "ratings[0].metric"


def test_progress_lines_when_not_a_terminal():
    import io

    from awdcli.study.progress import StudyProgress

    buf = io.StringIO()
    pr = StudyProgress(3, slots=2, cached=1, stream=buf)
    pr.case_done("a", "ok", 1.0)
    pr.case_done("b", "failed: diverged", 2.0)
    pr.close()
    text = buf.getvalue()
    assert "1 case(s) up to date in the cache" in text
    assert "[1/3] a: ok (1.0 s; running 2, failed 0, left" in text
    assert "[2/3] b: failed: diverged (2.0 s; running 1, failed 1, left" in text
    assert pr.time_left_s() is not None and pr.time_left_s() >= 0


def test_mixed_type_matrix_values_still_write_parquet(tmp_path, calls):
    p = write_study(tmp_path)
    p.write_text(p.read_text().replace("manoeuvre.speed_kmh: [15, 16]", "manoeuvre.speed_kmh: [15, 16.5]")
                 + "  solver: [{method: rk4}, {method: RK45}]\n")
    res = run(p, tmp_path / "out")
    back = pd.read_parquet(tmp_path / "out" / "summary.parquet")
    assert len(back) == 8 and set(back["solver"]) == {"methodrk4", "methodRK45"}
    assert list(back["manoeuvre.speed_kmh"].unique()) == [15.0, 16.5]
    assert res.exit_code == 0


def test_steady_state_gains_figure_from_summary_columns():
    from awdcli.study.figures import steady_state_gains_figure

    summary = pd.DataFrame({"case_id": ["a", "b"], "vehicle.mass.front_axle_load_kg": [1200, 1475],
                            "yaw_rate_gain_20kmh_1ps": [1.5, 1.8], "yaw_rate_gain_40kmh_1ps": [2.5, 2.9],
                            "lateral_acceleration_gain_20kmh_mps2_per_deg": [0.14, 0.17],
                            "yaw_rate_gain_1ps": [9.0, 9.0]})
    fig, n = steady_state_gains_figure(summary, ["vehicle.mass.front_axle_load_kg"], {})
    assert n == 2
    line = fig.axes[0].lines[0]
    assert list(line.get_xdata()) == [20.0, 40.0] and list(line.get_ydata()) == [1.5, 2.5]
    assert fig.axes[0].get_legend().get_texts()[0].get_text() == "front_axle_load_kg 1200"
    assert "Speed [km/h]" == fig.axes[1].get_xlabel()


def test_two_charts_of_one_type_get_their_own_files(tmp_path, calls):
    p = write_study(tmp_path)
    p.write_text(p.read_text() + """\
figures:
  - {type: time_history, channels: [speed_kmh]}
  - {type: time_history, channels: [towing_force_N]}
  - {type: time_history, channels: [speed_kmh, towing_force_N], name: both}
""")
    res = run(p, tmp_path / "out", figures=True)
    names = sorted(f.name for f in res.figures)
    assert res.figure_errors == []
    for stem in ("time_history", "time_history_2", "both"):
        assert any(n.startswith(stem + "__") for n in names), (stem, names)


def test_duplicate_figure_name_is_an_input_error(tmp_path):
    from awdcli.errors import InputError

    p = write_study(tmp_path)
    p.write_text(p.read_text() + """\
figures:
  - {type: time_history, name: speeds}
  - {type: drawbar_pull_slip, name: speeds}
""")
    with pytest.raises(InputError, match=r"figure name 'speeds'") as e:
        prepare_study_file(p, runner=RUNNER)
    assert e.value.field == "figures[1].name"
