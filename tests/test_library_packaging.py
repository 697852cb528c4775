"""The data library wherever awdcli is installed, the shipped example files the README uses,
and where `fit-rheology` writes without --out."""

import glob
import os
import re
import shutil
import subprocess
import sys
import sysconfig
import zipfile
from pathlib import Path

import pytest
import yaml
from typer.testing import CliRunner

from awdcli.cli.app import app

ROOT = Path(__file__).resolve().parents[1]
README = (ROOT / "README.md").read_text(encoding="utf-8")


def _yaml_blocks(kind: str) -> list[str]:
    return [b for b in re.findall(r"```yaml\n(.*?)```", README, flags=re.S) if b.startswith(f"kind: {kind}\n")]


def test_readme_study_example_validates_as_written(tmp_path, monkeypatch):
    (block,) = _yaml_blocks("study")
    monkeypatch.chdir(tmp_path)  # saved anywhere: its base case is found by library name
    Path("layouts-on-soils.yaml").write_text(block, encoding="utf-8")
    res = CliRunner().invoke(app, ["validate", "layouts-on-soils.yaml"])
    assert res.exit_code == 0, res.output
    base = yaml.safe_load(block)["base"]
    assert (ROOT / "cases" / f"{base}.yaml").is_file()


def test_readme_case_example_is_shipped():
    (block,) = _yaml_blocks("case")
    shipped = [p for p in (ROOT / "cases").glob("*.yaml") if yaml.safe_load(p.read_text()) == yaml.safe_load(block)]
    assert shipped, "the README case example is not among cases/*.yaml"
    assert f"cases/{shipped[0].name}" in README


def test_readme_validate_example_runs(monkeypatch):
    # the command reference's example (later ones read outputs of earlier commands)
    line = [ln for ln in README.splitlines() if ln.startswith("awdcli validate ")][0]
    monkeypatch.chdir(ROOT)
    args = [a for arg in line.split()[2:] for a in (sorted(glob.glob(arg)) if "*" in arg else [arg])]
    res = CliRunner().invoke(app, ["validate", *args])
    assert res.exit_code == 0, res.output
    assert res.stdout.count("ok ") == len(args)


def test_empty_library_is_explained_naming_awdcli_library(tmp_path, monkeypatch):
    monkeypatch.setenv("AWDCLI_LIBRARY", str(tmp_path))
    res = CliRunner().invoke(app, ["list", "vehicles"])
    assert res.exit_code == 0 and res.stdout == ""
    assert f"note: the library has no vehicles: {tmp_path} (from AWDCLI_LIBRARY)" in res.stderr
    res = CliRunner().invoke(app, ["show", "vehicle", "defender110"])
    assert res.exit_code == 2
    assert "the library has no vehicles" in res.stderr and "AWDCLI_LIBRARY" in res.stderr


def test_fit_rheology_without_out_writes_into_a_run_folder(tmp_path, monkeypatch):
    src = tmp_path / "sweep.csv"  # one flow sweep, Tung-Linden shaped (eq. 5.4)
    rates = [0.1, 1.0, 3.0, 10.0, 30.0, 100.0, 300.0, 1000.0]
    src.write_text("shear_rate_1ps,viscosity_Pas,temperature_C\n"
                   + "".join(f"{g},{82.0 / (1 + g / 5.0) ** 0.3:.6g},25\n" for g in rates))
    monkeypatch.chdir(tmp_path)
    res = CliRunner().invoke(app, ["fit-rheology", str(src), "--no-fit-temperature", "--base", "lsd2"])
    assert res.exit_code == 0, res.output
    assert not (tmp_path / "fluid.yaml").exists()
    out = Path("runs") / "fit-rheology" / "fluid.yaml"
    assert (tmp_path / out).is_file()
    assert f"wrote {out}" in res.output


@pytest.mark.slow
def test_built_wheel_carries_the_library_and_runs_the_quick_start(tmp_path):
    """Build a wheel, install it (no dependencies: those of this interpreter are reused) into
    a fresh venv and run `list vehicles` and the quick start from another folder."""
    env = {k: v for k, v in os.environ.items() if k not in ("PYTHONPATH", "AWDCLI_LIBRARY")}
    src = tmp_path / "src"  # a copy of what the build reads, so the checkout gets no build/ folder
    for name in ("awdcli", "vehicles", "soils", "fluids", "devices", "cases"):
        shutil.copytree(ROOT / name, src / name, ignore=shutil.ignore_patterns("__pycache__", "examples"))
    for name in ("pyproject.toml", "setup.py", "MANIFEST.in", "README.md"):
        shutil.copy(ROOT / name, src / name)
    wheels = tmp_path / "wheels"
    build = subprocess.run([sys.executable, "-m", "pip", "wheel", "--no-deps", "-q", "-w", str(wheels), str(src)],
                           capture_output=True, text=True, cwd=tmp_path, env=env)
    assert build.returncode == 0, build.stderr
    (wheel,) = wheels.glob("awdcli-*.whl")
    with zipfile.ZipFile(wheel) as zf:
        packaged = {n for n in zf.namelist() if n.startswith("awdcli/library/")}
    shipped = {f"awdcli/library/{p.parent.name}/{p.name}" for d in ("vehicles", "soils", "fluids", "devices", "cases")
               for p in (ROOT / d).glob("*.yaml")}
    assert packaged == shipped
    venv = tmp_path / "venv"
    subprocess.run([sys.executable, "-m", "venv", "--without-pip", str(venv)], check=True)
    vpy = venv / "bin" / "python"
    purelib = subprocess.run([str(vpy), "-c", "import sysconfig; print(sysconfig.get_path('purelib'))"],
                             capture_output=True, text=True, check=True).stdout.strip()
    inst = subprocess.run([sys.executable, "-m", "pip", "--python", str(vpy), "install", "--no-deps", "-q",
                           str(wheel)], capture_output=True, text=True, env=env)
    assert inst.returncode == 0, inst.stderr
    # then the dependencies: this interpreter's (its own awdcli, if any, comes after the wheel's)
    deps = {sysconfig.get_path("purelib"), sysconfig.get_path("platlib")}
    Path(purelib, "awdcli_test_dependencies.pth").write_text("\n".join(sorted(deps)) + "\n")
    env["PATH"] = f"{venv / 'bin'}{os.pathsep}{env.get('PATH', '')}"
    elsewhere = tmp_path / "elsewhere"
    elsewhere.mkdir()
    where = subprocess.run([str(vpy), "-c", "import awdcli; print(awdcli.__file__)"], capture_output=True,
                           text=True, env=env, cwd=elsewhere)
    assert where.stdout.startswith(purelib), where.stdout + where.stderr  # the wheel, not the checkout
    listed = subprocess.run(["awdcli", "list", "vehicles"], capture_output=True, text=True, env=env, cwd=elsewhere)
    assert listed.returncode == 0 and listed.stdout.split() == ["defender110"], listed.stderr
    # one worker: the fresh install compiles its kernels once, not once per worker process
    run = subprocess.run(["awdcli", "run", str(ROOT / "studies" / "quickstart.yaml"), "-q", "--jobs", "1"],
                         capture_output=True, text=True, env=env, cwd=elsewhere)
    assert run.returncode == 0, run.stderr
    summary = (elsewhere / "runs" / "quickstart" / "summary.csv").read_text().splitlines()
    assert len(summary) == 4 and all(",ok," in row for row in summary[1:])
