"""Bad input is caught before anything runs, the same way by `validate` and by `run`.

Each case here used to pass `validate` and fail later, or was accepted and mis-stored, or
ended as an internal error (exit 1); each must now be one line `error: FILE: FIELD: problem`
with exit code 2.
"""

import json
import os
import subprocess
import sys
import time
from pathlib import Path

import pytest
from typer.testing import CliRunner

from awdcli.cli.app import app

ROOT = Path(__file__).resolve().parents[1]
TESTS = Path(__file__).resolve().parent
TOY = "test_study_runners:toy_run_case"

BASE = "base: {vehicle: defender110, soil: clay, layout: O-O-O, manoeuvre: {type: acceleration, duration_s: 1.0}}\n"


def study(tmp_path, body, name="study.yaml"):
    p = tmp_path / name
    p.write_text("kind: study\nname: s\n" + BASE + body, encoding="utf-8")
    return p


def invoke(*args):
    return CliRunner().invoke(app, [str(a) for a in args])


def one_error_line(result):
    lines = [ln for ln in result.stderr.splitlines() if ln.strip()]
    assert len(lines) == 1, result.output
    assert lines[0].startswith("error: ") and "Traceback" not in result.output
    return lines[0]


# --- validate accepts exactly what run accepts -------------------------------------------

REJECTED_BY_RUN = {
    "exclusions remove every case": (BASE + "matrix: {soil: [clay, loam]}\nexclude: [{soil: clay}, {soil: loam}]\n",
                                     "exclude: the exclusions remove every case"),
    "unknown metric": (BASE + "matrix: {soil: [clay, loam]}\nmetrics: [max_foo_N]\n", "metrics: unknown metric"),
    "reference matches no case": (BASE + "matrix: {soil: [clay, loam]}\n"
                                  "ratings: [{metric: max_speed_kmh, reference: {soil: sand}}]\n",
                                  "ratings[0].reference: no case matches the reference soil=sand"),
    "inertia not positive definite": (
        "base: {vehicle: defender110, soil: clay, layout: O-O-O, manoeuvre: {type: acceleration, duration_s: 1.0}, "
        "overrides: {vehicle.inertia.Ixz_kgm2: 1.0e4}}\nmatrix: {soil: [clay, loam]}\n",
        "inertia tensor is not positive definite"),
}


@pytest.mark.parametrize("name", list(REJECTED_BY_RUN))
def test_validate_rejects_what_run_rejects(tmp_path, name):
    body, fragment = REJECTED_BY_RUN[name]
    p = tmp_path / "study.yaml"
    p.write_text("kind: study\nname: s\n" + body, encoding="utf-8")
    v = invoke("validate", p)
    assert v.exit_code == 2, v.output
    line = one_error_line(v)
    assert fragment in line and str(p) in line
    r = invoke("run", p, "--out", tmp_path / "out", "-j", "1", "-q")
    assert r.exit_code == 2, r.output
    assert one_error_line(r) == line
    assert not (tmp_path / "out").exists()


def test_bad_input_is_one_line_on_a_fresh_install(tmp_path):
    """With nothing compiled yet (an empty kernel cache), `validate` and `run` of a bad study
    still print the error line alone: the few small kernels compiled on the package's first
    import are not announced around it."""
    p = study(tmp_path, "matrix: {soil: [clay, loam]}\nexclude: [{soil: clay}, {soil: loam}]\n")
    env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
    env["NUMBA_CACHE_DIR"] = str(tmp_path / "empty_cache")
    for args in (["validate", str(p)], ["run", str(p), "--out", str(tmp_path / "out"), "-j", "1"]):
        r = subprocess.run([sys.executable, "-m", "awdcli", *args], capture_output=True, text=True,
                           env=env, cwd=tmp_path)
        assert r.returncode == 2, r.stderr
        lines = [ln for ln in r.stderr.splitlines() if ln.strip()]
        assert lines == [f"error: {p}: exclude: the exclusions remove every case"], r.stderr
    assert not (tmp_path / "out").exists()


def test_huge_matrix_refused_at_once_with_its_count(tmp_path):
    values = ", ".join(str(1.0 + i / 10) for i in range(10))
    keys = [f"vehicle.tyre.inflation_pressure_{a}_bar" for a in ("front", "rear")]
    keys += [f"manoeuvre.{k}" for k in ("duration_s",)]
    body = "matrix:\n" + "".join(f"  {k}: [{values}]\n" for k in keys)
    body += "  soil: [" + ", ".join(["clay"] * 10) + "]\n  layout: [" + ", ".join(["O-O-O"] * 10) + "]\n"
    body += "  fluid: [" + ", ".join(["A"] * 10) + "]\n"
    p = study(tmp_path, body)
    t0 = time.perf_counter()
    for cmd in (["validate", p], ["run", p, "--out", tmp_path / "out", "-q", "--runner", TOY]):
        r = invoke(*cmd)
        assert r.exit_code == 2, r.output
        line = one_error_line(r)
        assert "1,000,000 combinations" in line and "--max-cases" in line and "matrix" in line
    assert time.perf_counter() - t0 < 30  # refused before expansion, not after minutes


def test_max_cases_override(tmp_path):
    p = study(tmp_path, "matrix: {soil: [clay, loam, sand]}\n")
    r = invoke("validate", p, "--max-cases", "2")
    assert r.exit_code == 2 and "3 combinations" in one_error_line(r)
    assert invoke("validate", p, "--max-cases", "3").exit_code == 0
    assert invoke("validate", p, "--max-cases", "0").exit_code == 2


ALIAS_BOMB = "".join(
    f"{chr(98 + i)}: &{chr(98 + i)} [" + ", ".join([f"*{chr(97 + i)}"] * 9) + "]\n" for i in range(9))


@pytest.mark.parametrize("where,field", [
    ("exclude: [{soil: [*a, *a]}]\n", "exclude[0].soil"),
    ("ratings: [{metric: max_speed_kmh, reference: {soil: [*a, *a]}}]\n", "reference.soil"),
])
def test_exclude_and_reference_values_are_type_checked(tmp_path, where, field):
    """A list of lists (aliases of the matrix list) where one value belongs is refused."""
    p = tmp_path / "study.yaml"
    p.write_text("kind: study\nname: s\n" + BASE + "matrix: {soil: &a [clay, loam]}\n" + where)
    r = invoke("validate", p)
    assert r.exit_code == 2
    assert field in one_error_line(r)


def test_yaml_alias_expansion_is_capped(tmp_path):
    p = tmp_path / "bomb.yaml"
    p.write_text("kind: soil\na: &a [x, x, x, x, x, x, x, x, x]\n" + ALIAS_BOMB, encoding="utf-8")
    assert len(p.read_bytes()) < 600
    t0 = time.perf_counter()
    r = invoke("validate", p)
    assert r.exit_code == 2 and "aliases expand to more than 1,000,000 values" in one_error_line(r)
    assert time.perf_counter() - t0 < 10


def test_exclude_value_must_be_a_matrix_value(tmp_path):
    r = invoke("validate", study(tmp_path, "matrix: {soil: [clay, loam]}\nexclude: [{soil: sandy}]\n"))
    assert r.exit_code == 2 and "exclude[0].soil: 'sandy' is not one of the values" in one_error_line(r)


@pytest.mark.parametrize("code,fragment", [
    ("o-l-o", "must be written as 'O-L-O'"),
    ("fwd", "must be written as 'FWD'"),
    ("O-O-O@30:80", "must add up to 100, got 30 + 80 = 110"),
    ("O-O-O@30.0:70.0", "must be written as 'O-O-O@30:70'"),
])
def test_layout_codes_canonical_or_rejected(tmp_path, code, fragment):
    p = study(tmp_path, f"matrix: {{layout: [O-L-O, '{code}']}}\n")
    r = invoke("validate", p)
    assert r.exit_code == 2 and fragment in one_error_line(r)


@pytest.mark.parametrize("suffix,text", [
    (".yaml", "kind: case\nvehicle: defender110\nsoil: clay\nmanoeuvre: {type: acceleration, duration_s: 1.0e0}\n"
              "overrides: {vehicle.inertia.Ixx_kgm2: 1.17e3, vehicle.inertia.Iyy_kgm2: 4.511E3}\n"),
    (".toml", "kind = 'case'\nvehicle = 'defender110'\nsoil = 'clay'\n[manoeuvre]\ntype = 'acceleration'\n"
              "duration_s = 1.0e0\n[overrides]\n'vehicle.inertia.Ixx_kgm2' = 1.17e3\n"),
])
def test_exponents_without_sign_are_numbers(tmp_path, suffix, text):
    p = tmp_path / f"case{suffix}"
    p.write_text(text, encoding="utf-8")
    r = invoke("validate", p)
    assert r.exit_code == 0, r.output


def test_yaml_exponent_forms():
    from awdcli.config.files import parse_text

    data = parse_text("a: 1.2e3\nb: 1.0e6\nc: 1e6\nd: -2.5E-3\ne: 10\nf: 1e3x\ng: '1e3'\n", ".yaml", "f")
    assert data == {"a": 1200.0, "b": 1e6, "c": 1e6, "d": -0.0025, "e": 10, "f": "1e3x", "g": "1e3"}
    assert isinstance(data["e"], int)


@pytest.mark.parametrize("args", [
    ["tyre", "sweep", "--soil", "clay", "--load", "inf"],
    ["tyre", "sweep", "--soil", "clay", "--pressure", "nan"],
    ["tyre", "sweep", "--soil", "clay", "--speed", "-inf"],
    ["rig", "--temperature", "nan"],
    ["rig", "--dt", "inf"],
])
def test_non_finite_numbers_on_the_command_line(args):
    r = invoke(*args)
    assert r.exit_code == 2
    assert "must be a finite number" in one_error_line(r)


def test_json_never_holds_nan_or_infinity(tmp_path, capsys):
    import numpy as np

    from awdcli.cli.contract import print_json
    from awdcli.outputs import write_json

    data = {"a": float("inf"), "b": [np.float64("nan"), 1.5], "c": np.array([1.0, -np.inf]), "d": np.int64(3)}
    print_json(data)

    def strict(text):
        return json.loads(text, parse_constant=lambda c: pytest.fail(f"{c} in JSON"))

    assert strict(capsys.readouterr().out) == {"a": None, "b": [None, 1.5], "c": [1.0, None], "d": 3}
    assert strict(write_json(tmp_path / "x.json", data).read_text())["c"] == [1.0, None]


def test_run_json_with_nan_metrics_is_strict_json(tmp_path, monkeypatch):
    monkeypatch.syspath_prepend(str(TESTS))
    monkeypatch.setenv("AWDCLI_TEST_SLEEP", "0")
    p = tmp_path / "s.yaml"
    p.write_text("kind: study\nname: s\nbase: {vehicle: defender110, soil: clay, manoeuvre: {type: drawbar_pull}}\n"
                 "matrix: {manoeuvre.speed_kmh: [13, 15]}\n")
    r = invoke("run", p, "--out", tmp_path / "out", "-j", "1", "--runner", TOY, "--format", "json", "-q",
               "--no-figures")
    assert r.exit_code == 1  # the 13 km/h case fails: its metrics are NaN
    json.loads(r.stdout, parse_constant=lambda c: pytest.fail(f"{c} in JSON"))


@pytest.mark.parametrize("value", [".", ".."])
def test_case_ids_of_dots_are_not_folders(value):
    from awdcli.study.matrix import CasePoint, case_ids

    ids = case_ids([CasePoint((("description", value),)), CasePoint((("description", "x"),))])
    assert all(i.strip(".") for i in ids) and len(set(ids)) == 2
    from awdcli.study.spec import _safe_name

    assert _safe_name(value) == "base"


def test_run_out_an_existing_file_is_an_input_error(tmp_path, monkeypatch):
    monkeypatch.syspath_prepend(str(TESTS))
    p = study(tmp_path, "matrix: {soil: [clay, loam]}\n")
    f = tmp_path / "taken.txt"
    f.write_text("x")
    r = invoke("run", p, "--out", f, "-q", "--runner", TOY)
    assert r.exit_code == 2 and f"{f} exists and is not a folder" in one_error_line(r)
    r = invoke("run", p, "--out", f / "sub", "-q", "--runner", TOY)
    assert r.exit_code == 2 and str(f) in one_error_line(r)
    assert f.read_text() == "x"


def test_run_into_a_folder_that_cannot_be_written(tmp_path, monkeypatch):
    monkeypatch.syspath_prepend(str(TESTS))
    import awdcli.cli.contract as contract

    ro = tmp_path / "ro"
    ro.mkdir()

    def refuse(*a, **k):
        raise PermissionError(13, "Permission denied", str(ro))

    monkeypatch.setattr(contract.tempfile, "NamedTemporaryFile", refuse)  # as a read-only folder does
    r = invoke("run", study(tmp_path, "matrix: {soil: [clay, loam]}\n"), "--out", ro / "run", "-q", "--runner", TOY)
    assert r.exit_code == 2
    line = one_error_line(r)
    assert str(ro) in line and "Permission denied" in line and "--out" in line


@pytest.mark.skipif(os.geteuid() == 0, reason="root writes into read-only folders")
def test_run_into_a_read_only_folder(tmp_path, monkeypatch):
    monkeypatch.syspath_prepend(str(TESTS))
    ro = tmp_path / "ro"
    ro.mkdir()
    ro.chmod(0o555)
    try:
        r = invoke("run", study(tmp_path, "matrix: {soil: [clay, loam]}\n"), "--out", ro, "-q", "--runner", TOY)
        assert r.exit_code == 2 and str(ro) in one_error_line(r)
    finally:
        ro.chmod(0o755)


def test_validate_dev_null_is_not_a_folder():
    r = invoke("validate", "/dev/null")
    assert r.exit_code == 2
    assert one_error_line(r) == "error: /dev/null: is not a regular file (a device, pipe or socket)"


def test_awdcli_without_command_shows_the_help():
    r = invoke()
    assert r.exit_code == 2
    assert "error: awdcli:" not in r.output
    assert "Usage: awdcli" in r.stderr and "Commands:" in r.stderr and "validate" in r.stderr


def test_debug_does_not_ask_for_debug(monkeypatch):
    import awdcli.cli.catalogue as catalogue

    def boom(kind):
        raise RuntimeError("kaputt")

    monkeypatch.setattr(catalogue, "_entries", boom)
    r = invoke("list", "soils")
    assert r.exit_code == 1 and "(run with --debug for details)" in r.stderr
    r = invoke("--debug", "list", "soils")
    assert r.exit_code == 1 and "kaputt" in r.stderr and "run with --debug" not in r.stderr
    assert "Traceback" in r.stderr


WARNING_RUNNER = '''
import warnings
from test_study_runners import toy_run_case


def warning_run_case(case):
    warnings.warn("a library will change", FutureWarning)
    warnings.warn("a library is old", DeprecationWarning)
    return toy_run_case(case)
'''


def test_library_warnings_stay_off_stderr(tmp_path):
    """In the worker processes (--jobs 2) and in the main process (--jobs 1); --debug shows them."""
    (tmp_path / "warning_runner.py").write_text(WARNING_RUNNER)
    p = tmp_path / "s.yaml"
    p.write_text("kind: study\nname: s\nbase: {vehicle: defender110, soil: clay, manoeuvre: {type: drawbar_pull}}\n"
                 "matrix: {manoeuvre.speed_kmh: [14, 15]}\n")
    env = {k: v for k, v in os.environ.items() if k != "PYTHONWARNINGS"}
    env.update(PYTHONPATH=os.pathsep.join([str(ROOT), str(TESTS), str(tmp_path)]), AWDCLI_TEST_SLEEP="0")

    def run(root_options, jobs):
        cmd = [sys.executable, "-m", "awdcli", *root_options, "run", str(p), "--out", str(tmp_path / "out"),
               "--runner", "warning_runner:warning_run_case", "--no-figures", "-q", "--force", "--jobs", jobs]
        return subprocess.run(cmd, capture_output=True, text=True, env=env, timeout=300)

    for jobs in ("2", "1"):
        proc = run([], jobs)
        assert proc.returncode == 0, proc.stderr
        assert "Warning" not in proc.stderr, proc.stderr
    proc = run(["--debug"], "1")
    assert proc.returncode == 0, proc.stderr
    assert "FutureWarning: a library will change" in proc.stderr


@pytest.mark.parametrize("args", [
    ["rig", "--out"],
    ["tyre", "sweep", "--soil", "clay", "--out"],
    ["compare", "runs/none", "--metric", "m", "--reference", "a=b", "--out"],
])
def test_other_commands_out_an_existing_file(tmp_path, args):
    f = tmp_path / "taken.txt"
    f.write_text("x")
    r = invoke(*args, f)
    assert r.exit_code == 2 and f"--out: {f} exists and is not a folder" in one_error_line(r)
