"""The first run: kernel compilation shown once and kept out of the case timings; per-case
progress in simulated seconds."""

import io
import sys
import time

import numba
import numpy as np
import pandas as pd
import pytest

from awdcli.sim.compile_watch import CompileWatch
from awdcli.study import runner as runner_mod
from awdcli.study.progress import COMPILING, StudyProgress, compile_notice
from awdcli.study.runner import CaseTask, ProgressFile, execute_case


def fresh_kernel(slow_s: float = 0.0):
    """A kernel never compiled before (a new function object each call); with ``slow_s`` its
    compilation takes at least that many seconds (a helper whose typing sleeps)."""
    import time

    from numba.extending import overload

    def pause():
        pass

    @overload(pause)
    def _pause():
        time.sleep(slow_s)
        return lambda: None

    @numba.njit(cache=False)
    def kernel(x):
        pause()
        s = 0.0
        for i in range(x.size):
            s += np.sin(x[i]) * np.cos(x[i]) + np.sqrt(abs(x[i]))
        return s

    return kernel


def test_compile_watch_counts_compilation_and_its_time():
    k = fresh_kernel()
    names = []
    with CompileWatch(lambda name, n: names.append((name, n))) as w:
        t0 = time.perf_counter()
        k(np.ones(3))
        total = time.perf_counter() - t0
    assert w.count >= 1 and names[0][0].endswith("fresh_kernel.<locals>.kernel")
    assert 0 < w.seconds <= total
    with CompileWatch() as again:
        k(np.ones(3))  # compiled already: nothing to count
    assert again.count == 0 and again.seconds == 0


COMPILE_TIME = {}


def compiling_runner(case, progress=None):
    """A case runner whose run is mostly the compilation of a kernel."""
    k = fresh_kernel()
    t0 = time.perf_counter()
    k(np.ones(3))
    COMPILE_TIME["s"] = time.perf_counter() - t0
    if progress is not None:
        progress(2.0, 4.0)
    return pd.DataFrame({"time_s": [0.0, 1.0], "speed_kmh": [0.0, 1.0]})


def _task(progress_file=None):
    from awdcli.metrics import MetricContext
    from awdcli.metrics.registry import MetricRequest

    return CaseTask("c", "h", {}, compiling_runner, MetricRequest((), ()),
                    MetricContext(wheelbase_m=2.8, mass_kg=2000.0, drag_factor_N_per_mps2=1.0),
                    progress_file=progress_file)


def test_case_wall_time_leaves_out_the_compilation():
    oc = execute_case(_task())
    assert oc.ok, oc.status
    assert oc.wall_time_s < 0.5 * COMPILE_TIME["s"], (oc.wall_time_s, COMPILE_TIME["s"])


def test_simulation_timings_leave_out_the_compilation(monkeypatch):
    """``wall_time_s`` and ``real_time_factor`` of a simulation whose stages compile a kernel
    count the simulation only; ``compile_s`` holds the compile."""
    from awdcli.sim import run as sim_run
    from awdcli.sim.result import SimResult

    def compiling_stages(case, stages, progress):
        fresh_kernel()(np.ones(3))
        return SimResult(pd.DataFrame({"time_s": [0.0, 1.0]}), {"duration_s": 1.0})

    monkeypatch.setattr(sim_run, "_run_stages", compiling_stages)
    meta = sim_run.run_stages(None, []).meta
    assert meta["compile_s"] > 0 and meta["wall_time_s"] < 0.5 * meta["compile_s"]
    assert meta["real_time_factor"] == pytest.approx(1.0 / meta["wall_time_s"])


def test_running_case_reports_simulated_seconds(tmp_path):
    f = tmp_path / "0.txt"
    oc = execute_case(_task(str(f)))
    assert oc.ok
    assert f.read_text().split() == ["2", "4"]


def test_progress_file_throttled_and_tolerant(tmp_path):
    f = tmp_path / "p.txt"
    cb = ProgressFile(str(f), interval_s=60.0)
    cb(1.0, 8.0)
    cb(5.0, 8.0)  # within the interval: not written
    assert f.read_text().split() == ["1", "8"]
    ProgressFile(str(tmp_path / "missing" / "p.txt"))(1.0, 2.0)  # no folder: no error


def test_notice_shown_only_when_something_compiles():
    buf = io.StringIO()
    with compile_notice(stream=buf, delay_s=0):
        fresh_kernel()(np.ones(2))
    text = buf.getvalue()
    assert text.startswith(COMPILING) and "compiled " in text and " in " in text
    buf = io.StringIO()
    with compile_notice(stream=buf, delay_s=0):
        np.ones(2).sum()
    assert buf.getvalue() == ""


def test_on_a_terminal_the_compile_has_its_own_live_line(monkeypatch):
    """On a terminal the notice is a live line of its own: spinner, elapsed time, the count
    and name of the kernel compiling (the log line is for files and pipes)."""
    from rich.console import Console

    from awdcli.study import progress as progress_mod

    buf = io.StringIO()
    monkeypatch.setattr(progress_mod, "_console",
                        lambda stream: Console(file=stream, force_terminal=True, width=100))
    with compile_notice(stream=buf, delay_s=0):
        fresh_kernel()(np.ones(2))
    text = buf.getvalue()
    assert COMPILING in text and "kernels  kernel" in text
    assert "cached for later runs ..." not in text  # no log line on a terminal
    assert "compiled " in text


def test_study_progress_shows_running_cases_in_simulated_seconds(tmp_path):
    f = tmp_path / "0.txt"
    f.write_text("4 8\n")
    buf = io.StringIO()
    pr = StudyProgress(2, slots=2, stream=buf, progress_files={"clay": str(f), "loam": str(tmp_path / "1.txt")})
    try:
        pr._read()
        assert pr.running_line() == "running: clay 4.0/8.0 s (simulated)"
        assert pr.time_left_s() is not None  # estimated before the first case ends
        pr.case_done("clay", "ok", 1.0)
        assert not f.exists() and pr.running_line() == ""
    finally:
        pr.close()


def warm_runner(case, progress=None):
    WARM["cases"].append(len(WARM["warm"]))
    return pd.DataFrame({"time_s": [0.0, 1.0], "speed_kmh": [0.0, 1.0]})


WARM = {"warm": [], "cases": []}


def _warm(case):
    WARM["warm"].append(case)
    fresh_kernel(slow_s=1.2)(np.ones(2))  # longer than the notice's delay


warm_runner.warm_up = _warm


def test_study_compiles_once_visibly_before_its_cases(tmp_path, capsys, monkeypatch):
    from awdcli.study.engine import run_study
    from awdcli.study.executors import SerialExecutor
    from awdcli.study.spec import StudySpec, prepare
    from awdcli.metrics import MetricContext

    monkeypatch.setattr(runner_mod, "_WARM", set())
    WARM["warm"].clear()
    WARM["cases"].clear()
    spec = StudySpec(name="w", base={"soil": "clay"}, matrix={"soil": ["clay", "loam", "sand"]},
                     metrics=["max_speed_kmh"], figures=[])
    ctx = MetricContext(wheelbase_m=2.8, mass_kg=2000.0, drag_factor_N_per_mps2=1.0)
    study = prepare(spec, lambda cspec, values, cid: dict(cspec), lambda case: ctx, warm_runner)
    res = run_study(study, tmp_path / "out", SerialExecutor(), progress=True, figures=False)
    assert res.exit_code == 0
    assert len(WARM["warm"]) == 1 and WARM["cases"] == [1, 1, 1]  # warmed once, before every case
    err = capsys.readouterr().err
    assert err.index(COMPILING) < err.index("[1/3]")


def progress_runner(case, progress=None):
    """A case of 4 simulated seconds that takes about 1.2 s, reporting as it goes."""
    for k in range(1, 5):
        if progress is not None:
            progress(float(k), 4.0)
        time.sleep(0.3)
    return pd.DataFrame({"time_s": [0.0, 1.0], "speed_kmh": [0.0, 1.0]})


def test_a_study_run_shows_its_running_case_in_simulated_seconds(tmp_path, capsys, monkeypatch):
    """End to end: the engine gives the case a progress file, the display reads it while the
    case runs and logs the simulated seconds (here every 0.1 s instead of 15 s)."""
    from awdcli.metrics import MetricContext
    from awdcli.study import progress as progress_mod
    from awdcli.study.engine import run_study
    from awdcli.study.executors import SerialExecutor
    from awdcli.study.spec import StudySpec, prepare

    monkeypatch.setattr(progress_mod, "POLL_S", 0.05)
    monkeypatch.setattr(progress_mod, "LOG_EVERY_S", 0.1)
    spec = StudySpec(name="p", base={"soil": "clay"}, matrix={"soil": ["clay"]}, metrics=["max_speed_kmh"],
                     figures=[])
    ctx = MetricContext(wheelbase_m=2.8, mass_kg=2000.0, drag_factor_N_per_mps2=1.0)
    study = prepare(spec, lambda cspec, values, cid: dict(cspec), lambda case: ctx, progress_runner)
    res = run_study(study, tmp_path / "out", SerialExecutor(), progress=True, figures=False)
    assert res.exit_code == 0
    lines = [ln for ln in capsys.readouterr().err.splitlines() if ln.startswith("running: ")]
    assert lines and all(ln.endswith("/4.0 s (simulated)") for ln in lines), lines


def test_every_command_says_when_it_compiles(monkeypatch):
    """A command of any kind (here `list`) that compiles kernels on first use says so."""
    from typer.testing import CliRunner

    import awdcli.cli.catalogue as catalogue
    from awdcli.cli.app import app

    def entries(kind):
        fresh_kernel(slow_s=1.2)(np.ones(2))
        return [{"name": "x"}]

    monkeypatch.setattr(catalogue, "_entries", entries)
    r = CliRunner().invoke(app, ["list", "soils"])
    assert r.exit_code == 0 and r.stdout == "x\n"
    assert r.stderr.count(COMPILING) == 1 and "compiled " in r.stderr


def test_nested_notices_show_once():
    """The outer notice shows the compiling, each one at its end what was compiled inside it
    and not yet said."""
    outer, inner = io.StringIO(), io.StringIO()
    with compile_notice(stream=outer, delay_s=0):
        with compile_notice(stream=inner, delay_s=0):
            fresh_kernel()(np.ones(2))
        assert outer.getvalue().count(COMPILING) == 1 and COMPILING not in inner.getvalue()
        assert inner.getvalue().startswith("compiled ")
        n_said = len(outer.getvalue())
    assert len(outer.getvalue()) == n_said  # nothing more compiled: nothing more said
    with compile_notice(stream=outer, delay_s=0):
        with compile_notice(stream=inner, delay_s=0):
            pass
        fresh_kernel()(np.ones(2))
    assert outer.getvalue()[n_said:].count("compiled ") == 1


def test_a_short_compile_is_not_announced():
    """Compiling that takes less than the notice's delay in all (the small kernels compiled
    when the package is first imported) shows nothing; a longer one shows the log line once
    the delay has passed, and the summary at the end."""
    buf = io.StringIO()
    with compile_notice(stream=buf, delay_s=30.0):
        fresh_kernel()(np.ones(2))
    assert buf.getvalue() == ""
    buf = io.StringIO()
    with compile_notice(stream=buf, delay_s=0.05):
        fresh_kernel(slow_s=0.5)(np.ones(2))
    text = buf.getvalue()
    assert text.startswith(COMPILING) and text.count("\n") == 2 and "compiled " in text


def test_an_error_is_the_last_word():
    """A block that ends with an error prints no compile summary after the error's line."""
    buf = io.StringIO()
    with pytest.raises(ValueError):
        with compile_notice(stream=buf, delay_s=0):
            fresh_kernel()(np.ones(2))
            raise ValueError("bad input")
    assert buf.getvalue().startswith(COMPILING) and "compiled " not in buf.getvalue()


def test_log_says_at_once_that_cases_start():
    buf = io.StringIO()
    pr = StudyProgress(3, slots=2, stream=buf)
    pr.close()
    assert buf.getvalue() == "3 case(s) to compute, 2 at a time\n"


def keyed_runner(case, progress=None):
    return pd.DataFrame({"time_s": [0.0, 1.0], "speed_kmh": [0.0, 1.0]})


keyed_runner.warm_up = lambda case: WARM["warm"].append(case["soil"])
keyed_runner.warm_up_key = lambda case: "sandy" if case["soil"] == "sand" else "firm"


def test_study_warms_up_once_per_kind_of_case(tmp_path, capsys, monkeypatch):
    from awdcli.metrics import MetricContext
    from awdcli.study.engine import run_study
    from awdcli.study.executors import SerialExecutor
    from awdcli.study.spec import StudySpec, prepare

    monkeypatch.setattr(runner_mod, "_WARM", set())
    WARM["warm"].clear()
    spec = StudySpec(name="k", base={"soil": "clay"}, matrix={"soil": ["clay", "loam", "sand"]},
                     metrics=["max_speed_kmh"], figures=[])
    ctx = MetricContext(wheelbase_m=2.8, mass_kg=2000.0, drag_factor_N_per_mps2=1.0)
    study = prepare(spec, lambda cspec, values, cid: dict(cspec, **values), lambda case: ctx, keyed_runner)
    assert run_study(study, tmp_path / "out", SerialExecutor(), progress=False, figures=False).exit_code == 0
    assert WARM["warm"] == ["clay", "sand"]


def test_simulator_kernels_depend_on_solver_and_layout():
    from awdcli.config import load_case
    from awdcli.manoeuvres.simulate import run_case

    a = load_case({"vehicle": "defender110", "soil": "clay", "layout": "O-O-O"})
    b = load_case({"vehicle": "defender110", "soil": "sand", "layout": "O-O-O"})
    c = load_case({"vehicle": "defender110", "soil": "clay", "layout": "O-SS-O"})
    assert run_case.warm_up_key(a) == run_case.warm_up_key(b) != run_case.warm_up_key(c)


def marker_runner(case, progress=None):
    return pd.DataFrame({"time_s": [0.0, 1.0], "speed_kmh": [0.0, 1.0]})


def _marker_warm(case):
    import os

    fresh_kernel()(np.ones(2))  # every kind needs compiling
    try:  # the process that warmed a kind first
        with open(os.path.join(case["dir"], f"{case['soil']}.pid"), "x") as fh:
            fh.write(str(os.getpid()))
    except FileExistsError:
        pass


marker_runner.warm_up = _marker_warm
marker_runner.warm_up_key = lambda case: case["soil"]


def test_kinds_after_the_first_compile_in_parallel(tmp_path, monkeypatch):
    import os

    from awdcli.study.runner import warm_up_all

    monkeypatch.setattr(runner_mod, "_WARM", set())
    said = []
    cases = [{"soil": s, "dir": str(tmp_path)} for s in ("clay", "loam", "clay")]
    assert warm_up_all(marker_runner, cases, processes=2, say=said.append) == 2
    pids = {p.stem: p.read_text() for p in tmp_path.glob("*.pid")}
    assert pids["clay"] == str(os.getpid()) and pids["loam"] != str(os.getpid())
    assert said and "1 more kind(s) of case in parallel" in said[0]
    monkeypatch.setattr(runner_mod, "_WARM", set())
    for p in tmp_path.glob("*.pid"):
        p.unlink()
    warm_up_all(marker_runner, cases, processes=1)
    assert {p.read_text() for p in tmp_path.glob("*.pid")} == {str(os.getpid())}


def _marker_part(case, part):
    import os

    with open(os.path.join(case["dir"], f"{case['soil']}.{part}.pid"), "x") as fh:
        fh.write(str(os.getpid()))


def parted_runner(case, progress=None):
    return marker_runner(case, progress)


parted_runner.warm_up = _marker_warm
parted_runner.warm_up_key = lambda case: case["soil"]
parted_runner.warm_up_part = _marker_part
parted_runner.warm_up_parts = ("modes", "extra")


def test_a_single_kind_compiles_its_parts_in_a_helper_process(tmp_path, monkeypatch):
    import os

    from awdcli.study.runner import warm_up_all

    monkeypatch.setattr(runner_mod, "_WARM", set())
    said = []
    cases = [{"soil": "clay", "dir": str(tmp_path)}] * 3
    assert warm_up_all(parted_runner, cases, processes=2, say=said.append) == 1
    pids = {p.name: p.read_text() for p in tmp_path.glob("*.pid")}
    # the first part here, the other in the helper
    assert pids["clay.pid"] == pids["clay.modes.pid"] == str(os.getpid()) != pids["clay.extra.pid"]
    assert said and "1 part(s) of the first kind's" in said[0]
    # with a second kind, the one helper takes the kind, not the parts
    monkeypatch.setattr(runner_mod, "_WARM", set())
    for p in tmp_path.glob("*.pid"):
        p.unlink()
    cases = [{"soil": s, "dir": str(tmp_path)} for s in ("clay", "loam")]
    assert warm_up_all(parted_runner, cases, processes=2) == 2
    assert sorted(p.name for p in tmp_path.glob("*.pid")) == ["clay.pid", "loam.pid"]
    # one process: no helper, no parts
    monkeypatch.setattr(runner_mod, "_WARM", set())
    for p in tmp_path.glob("*.pid"):
        p.unlink()
    warm_up_all(parted_runner, cases[:1], processes=1)
    assert [p.name for p in tmp_path.glob("*.pid")] == ["clay.pid"]


def test_the_mode_kernel_part_has_the_signature_the_simulation_calls():
    """The part compiled in a helper process must be the one the simulating process then looks
    up: a different signature would be compiled a second time there."""
    from awdcli.config import load_case
    from awdcli.manoeuvres.simulate import run_case, warm_up

    from awdcli.manoeuvres.plan import plan_manoeuvre
    from awdcli.sim.build import build_model
    from awdcli.sim.compile_watch import CompileWatch
    from awdcli.sim.precompile import PARTS, part_kernels

    def stage(case):
        return plan_manoeuvre(case.manoeuvre, case.vehicle)[0]

    assert PARTS == ("rhs", "modes")
    for solver in ({"method": "rk4"}, {"method": "LSODA"}):
        case = load_case({"vehicle": "defender110", "soil": "clay", "layout": "O-VC-O",
                          "manoeuvre": {"type": "acceleration", "duration_s": 1.0}, "solver": solver})
        for part in PARTS:
            run_case.warm_up_part(case, part)
        kernels = [k for part in PARTS for k, _ in part_kernels(build_model(case, stage(case)), part,
                                                                 solver["method"])]
        before = [list(k.signatures) for k in kernels]
        assert all(before)
        compiled = []
        with CompileWatch(on_compile=lambda name, _n: compiled.append(name)):
            warm_up(case)
        assert [list(k.signatures) for k in kernels] == before
        # after the parts, a run compiles at most the fixed-step loop (and numba's own helpers)
        ours = {n for n in compiled if n.startswith("awdcli.")}
        assert ours <= ({"awdcli.sim.fixed_step.rk4_chunk"} if solver["method"] == "rk4" else set()), ours
    with pytest.raises(ValueError, match="unknown kernel part"):
        run_case.warm_up_part(case, "nosuch")


def test_a_fixed_step_run_calls_no_mode_kernel_from_python(monkeypatch):
    """numba compiles a kernel with the kernels it calls linked in: every kernel called from
    Python that calls the right-hand side compiles it once more. A fixed-step run calls the
    right-hand side itself (static equilibrium, channel sampler) and the loop, which applies
    the mode switches at the start of the run itself and inlines its steps, the stick test
    and the mode update; the variable-step integrator's mode update is not called."""
    from awdcli.config import load_case
    from awdcli.manoeuvres.simulate import run_case
    from awdcli.sim import fixed_step, modes

    def no(*_a, **_k):
        raise AssertionError("the variable-step integrator's mode update was called")

    monkeypatch.setattr(modes, "update_modes", no)
    case = load_case({"vehicle": "defender110", "soil": "clay", "layout": "O-O-O",
                      "manoeuvre": {"type": "acceleration", "duration_s": 0.2}, "solver": {"method": "rk4"}})
    res = run_case(case)
    assert len(res.channels) == 21
    assert not hasattr(fixed_step.sample, "signatures")  # the sampler is rhs_eval's row
    for name in ("_rk4_step", "_rk4_chunk"):
        assert getattr(fixed_step, name).targetoptions.get("inline") == "always"
    for name in ("stuck_margin", "try_stick", "update_modes_into"):
        assert getattr(modes, name).targetoptions.get("inline") == "always"


def test_warm_up_of_a_bad_runner_leaves_the_failure_to_the_case():
    from awdcli.metrics import MetricContext
    from awdcli.metrics.registry import MetricRequest

    oc = execute_case(CaseTask("c", "h", {}, "nosuch.module:f", MetricRequest((), ()),
                               MetricContext(wheelbase_m=2.8, mass_kg=2000.0, drag_factor_N_per_mps2=1.0)))
    assert oc.status.startswith("failed: ") and "nosuch" in oc.status


def test_kernels_compile_at_the_package_optimisation_level_unless_numba_opt_is_set():
    import os
    import subprocess

    import awdcli

    code = "import awdcli, numba.core.config as c; print(int(c.OPT))"
    env = {k: v for k, v in os.environ.items() if k != "NUMBA_OPT"}
    out = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True, check=True)
    assert out.stdout.strip() == awdcli.NUMBA_OPT_DEFAULT
    out = subprocess.run([sys.executable, "-c", code], env=dict(env, NUMBA_OPT="3"), capture_output=True,
                         text=True, check=True)
    assert out.stdout.strip() == "3"
