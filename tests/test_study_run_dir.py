"""Run directories shared between people and processes: file permissions from the umask, one
writer at a time, no stale aggregates after a changed study, workers that end with their
parent, a Dask run that does not wait for ever on lost workers, and progress output that
survives a closed pipe."""

import os
import signal
import subprocess
import sys
import threading
import time
from pathlib import Path

import pytest
from typer.testing import CliRunner

from awdcli.cli.app import app
from awdcli.errors import InputError
from awdcli.outputs import save_figure, write_text
from awdcli.study.engine import run_study
from awdcli.study.executors import SerialExecutor
from awdcli.study.load import prepare_study_file
from awdcli.study.report import rerender
from awdcli.study.store import RunDir

from test_study_engine import RUNNER, write_study

TESTS = Path(__file__).resolve().parent


def _env(**extra) -> dict:
    return dict(os.environ, PYTHONPATH=os.pathsep.join([str(TESTS), os.environ.get("PYTHONPATH", "")]),
                **extra)


def pid_sleep_run_case(case):
    """Records its process id in ``$AWDCLI_TEST_PIDS/<pid>`` and sleeps (a long case)."""
    d = Path(os.environ["AWDCLI_TEST_PIDS"])
    (d / str(os.getpid())).write_text("")
    time.sleep(float(os.environ.get("AWDCLI_TEST_SLEEP", "60")))
    raise RuntimeError("slept to the end")


def _alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    try:  # a zombie waiting for its reaper counts as gone
        return Path(f"/proc/{pid}/stat").read_text().split(") ")[-1][0] != "Z"
    except OSError:
        return False


@pytest.fixture
def umask():
    old = os.umask(0o022)
    try:
        yield os.umask
    finally:
        os.umask(old)


def test_written_files_honour_the_umask(tmp_path, umask):
    p = write_text(tmp_path / "a.txt", "x")
    assert p.stat().st_mode & 0o777 == 0o644
    umask(0o077)
    assert write_text(tmp_path / "b.txt", "x").stat().st_mode & 0o777 == 0o600
    umask(0o002)
    assert write_text(tmp_path / "a.txt", "y").stat().st_mode & 0o777 == 0o664  # rewritten file too


def test_run_directory_files_readable_by_the_group(tmp_path, umask, monkeypatch):
    monkeypatch.setenv("AWDCLI_TEST_SLEEP", "0")
    st = prepare_study_file(write_study(tmp_path, speeds="[15]"), runner=RUNNER)
    out = tmp_path / "out"
    run_study(st, out, SerialExecutor(), progress=False, figures=False)
    import matplotlib.pyplot as plt

    save_figure(plt.figure(), out / "figures" / "f.png")
    files = [p for p in out.rglob("*") if p.is_file()]
    assert {"f.png", "result.json", "summary.parquet", ".awdcli.lock"} <= {p.name for p in files}
    assert {oct(p.stat().st_mode & 0o777) for p in files} == {oct(0o644)}


def test_second_writer_of_a_run_directory_is_refused(tmp_path, monkeypatch):
    monkeypatch.setenv("AWDCLI_TEST_SLEEP", "0")
    p = write_study(tmp_path, speeds="[15]")
    out = tmp_path / "out"
    st = prepare_study_file(p, runner=RUNNER)
    with RunDir(out).lock():
        with pytest.raises(InputError, match=rf"in use by another awdcli command \(pid {os.getpid()} "):
            run_study(st, out, SerialExecutor(), progress=False, figures=False)
        res = CliRunner().invoke(app, ["run", str(p), "--out", str(out), "--runner", RUNNER, "-j", "1", "-q"])
        assert res.exit_code == 2
        assert f"error: {out}: in use by another awdcli command (pid {os.getpid()}" in res.stderr
        assert not (out / "cases").exists()  # nothing computed
    res = run_study(st, out, SerialExecutor(), progress=False, figures=False)  # released
    assert res.exit_code == 0
    with RunDir(out).lock():
        with pytest.raises(InputError, match="in use"):
            rerender(out)


def test_lock_of_a_killed_run_does_not_block(tmp_path):
    code = ("import sys, time; from awdcli.study.store import RunDir\n"
            "with RunDir(sys.argv[1]).lock():\n    print('locked', flush=True); time.sleep(60)\n")
    proc = subprocess.Popen([sys.executable, "-c", code, str(tmp_path)], stdout=subprocess.PIPE, text=True)
    try:
        assert proc.stdout.readline().strip() == "locked"
        with pytest.raises(InputError, match=f"pid {proc.pid} "):
            with RunDir(tmp_path).lock():
                pass
    finally:
        proc.kill()
        proc.wait()
    with RunDir(tmp_path).lock():  # the kernel released the flock of the killed process
        pass


class _InterruptAfterOne:
    """Executor that stores one case and is then interrupted (Ctrl-C)."""

    slots = 1

    def run(self, tasks):
        yield from SerialExecutor().run(tasks[:1])
        raise KeyboardInterrupt


def test_interrupted_rerun_of_a_changed_study_leaves_no_stale_aggregates(tmp_path, monkeypatch):
    monkeypatch.setenv("AWDCLI_TEST_SLEEP", "0")
    out = tmp_path / "out"
    st = prepare_study_file(write_study(tmp_path, speeds="[15]"), runner=RUNNER)
    run_study(st, out, SerialExecutor(), progress=False, figures=False)
    for name in ("rating_max_drawbar_pull_N.png", "force_slip.svg"):  # charts of this study
        write_text(out / "figures" / name, "chart")
    assert (out / "summary.csv").exists()
    # an unchanged study keeps its (still valid) aggregates while it reruns
    with pytest.raises(KeyboardInterrupt):
        run_study(st, out, _InterruptAfterOne(), force=True, progress=False, figures=False)
    assert (out / "summary.csv").exists() and len(list((out / "figures").iterdir())) == 2
    changed = prepare_study_file(write_study(tmp_path, speeds="[15, 16]"), runner=RUNNER)
    with pytest.raises(KeyboardInterrupt):
        run_study(changed, out, _InterruptAfterOne(), force=True, progress=False, figures=False)
    left = sorted(p.name for p in out.iterdir())
    assert not {"summary.csv", "summary.parquet", "ratings.csv"} & set(left)
    assert not list((out / "figures").iterdir())
    with pytest.raises(InputError, match="no summary yet: it was interrupted"):
        rerender(out)


def test_workers_end_when_the_main_process_is_killed(tmp_path):
    pids = tmp_path / "pids"
    pids.mkdir()
    p = write_study(tmp_path, speeds="[15]")
    proc = subprocess.Popen([sys.executable, "-m", "awdcli", "run", str(p), "--out", str(tmp_path / "out"),
                             "-j", "2", "-q", "--no-figures", "--runner", "test_study_run_dir:pid_sleep_run_case"],
                            env=_env(AWDCLI_TEST_PIDS=str(pids), AWDCLI_TEST_SLEEP="120"),
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    workers: list[int] = []
    try:
        deadline = time.time() + 90
        while time.time() < deadline and len(workers) < 2:
            time.sleep(0.2)
            workers = [int(f.name) for f in pids.iterdir()]
        assert len(workers) == 2, "the workers did not start"
        proc.send_signal(signal.SIGKILL)  # the main process only, not its process group
        proc.wait()
        deadline = time.time() + 15
        while time.time() < deadline and any(_alive(w) for w in workers):
            time.sleep(0.2)
        assert not [w for w in workers if _alive(w)], "orphaned workers still running"
    finally:
        for w in workers:
            if _alive(w):
                os.kill(w, signal.SIGKILL)
        if proc.poll() is None:
            proc.kill()


@pytest.mark.slow
def test_dask_run_with_its_only_worker_killed_fails_the_cases(tmp_path, monkeypatch):
    distributed = pytest.importorskip("distributed")
    from awdcli.study.executors import DaskExecutor

    pids = tmp_path / "pids"
    pids.mkdir()
    st = prepare_study_file(write_study(tmp_path, speeds="[15]"), runner="test_study_run_dir:pid_sleep_run_case")
    with distributed.LocalCluster(n_workers=0, processes=False, protocol="tcp", host="127.0.0.1",
                                  dashboard_address=None, silence_logs=50) as cluster:
        worker = subprocess.Popen([sys.executable, "-m", "distributed.cli.dask_worker", cluster.scheduler_address,
                                   "--no-nanny", "--nthreads", "1", "--no-dashboard"],
                                  env=_env(AWDCLI_TEST_PIDS=str(pids), AWDCLI_TEST_SLEEP="120"),
                                  stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        try:
            with distributed.Client(cluster.scheduler_address, set_as_default=False) as c:
                c.wait_for_workers(1, timeout=60)

            def kill_when_busy():
                deadline = time.time() + 60
                while time.time() < deadline and not list(pids.iterdir()):
                    time.sleep(0.1)
                worker.kill()

            killer = threading.Thread(target=kill_when_busy, daemon=True)
            killer.start()
            t0 = time.monotonic()
            res = run_study(st, tmp_path / "out", DaskExecutor(cluster.scheduler_address, lost_worker_timeout_s=1.0),
                            progress=False, figures=False)
            assert time.monotonic() - t0 < 60
        finally:
            worker.kill()
            worker.wait()
    assert res.exit_code == 1 and res.failed == 2
    assert res.summary["status"].str.contains("no worker for 1 s").all()


def test_closed_output_pipe_does_not_stop_the_run(tmp_path):
    p = write_study(tmp_path, speeds="[15, 17]")
    out = tmp_path / "out"
    # `awdcli run ... 2>&1 | head -1`: the reader goes after the first progress line
    proc = subprocess.Popen([sys.executable, "-m", "awdcli", "run", str(p), "--out", str(out), "-j", "1",
                             "--no-figures", "--runner", RUNNER], env=_env(AWDCLI_TEST_SLEEP="0.5"),
                            stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    first = proc.stdout.readline()
    proc.stdout.close()
    assert first.startswith("4 case(s) to compute")  # the first progress line
    assert proc.wait(timeout=120) == 0
    summary = (out / "summary.csv").read_text().splitlines()
    assert len(summary) == 5


def test_out_that_is_a_file_or_read_only_is_an_input_error(tmp_path):
    f = tmp_path / "taken"
    f.write_text("")
    with pytest.raises(InputError, match=f"{f}: is a file, not a run directory"):
        with RunDir(f).lock():
            pass
    if os.geteuid() != 0:  # root writes anywhere
        ro = tmp_path / "ro"
        ro.mkdir(mode=0o555)
        with pytest.raises(InputError, match="cannot write the run directory"):
            with RunDir(ro / "out").lock():
                pass
