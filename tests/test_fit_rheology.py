"""Rheometer fit (awdcli.visco.fit), rheometer readers and `awdcli fit-rheology`.

Synthetic data: the LSD II fluid of appendix A.2 (nu0 = 0.08 m^2/s, gc = 80 1/s,
m = -0.85, A = 1.37) sampled at 25 shear rates (0.1-3162 1/s) and six temperatures
(25-150 C) with 3 % log-normal noise.  Stated tolerances (worst of 40 seeds was
2.1 %, 14 %, 0.031, 0.018, 1.6 %): step viscosity 4 %, critical shear rate 20 %, slope
0.05, A 0.05, nu0 3 %; and every error within 4.5 standard errors.
"""

import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import yaml
from hypothesis import given, settings
from hypothesis import strategies as st
from typer.testing import CliRunner

from awdcli.cli.app import app
from awdcli.config.rheometer import load_rheometer
from awdcli.visco import fit
from awdcli.visco import rheology as r

ROOT = Path(__file__).resolve().parents[1]
EXAMPLES = ROOT / "fluids" / "examples"
LSD2 = r.make_fluid(0.08, 80.0, -0.85, loglog_constant_A=1.37)
TEMPS_K = np.array([25.0, 50.0, 75.0, 100.0, 125.0, 150.0]) + 273.15
RATES = np.logspace(-1, 3.5, 25)
runner = CliRunner()


def synthetic(seed, fluid=LSD2, temps=TEMPS_K, noise=0.03):
    rng = np.random.default_rng(seed)
    return [
        (RATES, r.kinematic_viscosity_array(RATES, t, fluid) * np.exp(noise * rng.standard_normal(RATES.size)))
        for t in temps
    ]


def test_exact_data_recovered_exactly():
    steps = synthetic(0, noise=0.0)
    res = fit.fit_rheometer(TEMPS_K, steps)
    for s in res.steps:
        assert s.slope_m == pytest.approx(-0.85, abs=1e-6)
        assert s.shear_rate_crit_1ps == pytest.approx(80.0, rel=1e-5)
        assert s.r2 == pytest.approx(1.0, abs=1e-10)
    assert res.temperature.loglog_constant_A == pytest.approx(1.37, rel=1e-6)
    assert res.nu0_m2ps == pytest.approx(0.08, rel=1e-6)


@pytest.mark.parametrize("seed", [1, 2, 3, 4, 5])
def test_noisy_data_recovered_within_tolerance(seed):
    res = fit.fit_rheometer(TEMPS_K, synthetic(seed))
    ref = res.steps[0]
    assert ref.nu_m2ps == pytest.approx(0.08, rel=0.04)
    assert ref.shear_rate_crit_1ps == pytest.approx(80.0, rel=0.20)
    assert ref.slope_m == pytest.approx(-0.85, abs=0.05)
    t = res.temperature
    assert t.loglog_constant_A == pytest.approx(1.37, abs=0.05)
    assert t.nu0_m2ps == pytest.approx(0.08, rel=0.03)
    for err, se in [
        (ref.nu_m2ps - 0.08, ref.nu_se_m2ps),
        (ref.shear_rate_crit_1ps - 80.0, ref.shear_rate_crit_se_1ps),
        (ref.slope_m + 0.85, ref.slope_m_se),
        (t.loglog_constant_A - 1.37, t.loglog_constant_A_se),
        (t.nu0_m2ps - 0.08, t.nu0_se_m2ps),
    ]:
        assert abs(err) < 4.5 * se
    # each step's zero-shear viscosity follows eq. 5.1
    for s in res.steps:
        assert s.nu_m2ps == pytest.approx(r.nu_loglog(s.temperature_K, 0.08, 1.37, 298.15), rel=0.04)


def test_dow_corning_law_fit_recovers_nu0():
    fluid = LSD2._replace(temperature_law=r.LAW_DOW_CORNING)
    res = fit.fit_rheometer(TEMPS_K, synthetic(7, fluid=fluid), law="dow_corning")
    assert res.temperature.loglog_constant_A is None
    assert res.temperature.nu0_m2ps == pytest.approx(0.08, rel=0.03)
    assert res.temperature.r2 > 0.99


def test_newtonian_fluid_gives_m_near_zero():
    fluid = r.make_fluid(0.001, 10000.0, 0.0, temperature_law="dow_corning")
    res = fit.fit_step(RATES, synthetic(3, fluid=fluid, temps=[298.15], noise=0.01)[0][1], 298.15)
    assert abs(res.slope_m) < 0.02
    assert res.nu_m2ps == pytest.approx(0.001, rel=0.02)


def test_no_temperature_fit_carries_reference_step_to_25C():
    # one step at 75 C; A given: eq. 5.1 inverted gives nu0 back
    steps = synthetic(0, temps=[348.15], noise=0.0)
    res = fit.fit_rheometer([348.15], steps, fit_temperature=False, loglog_constant_A=1.37)
    assert res.temperature is None
    assert res.nu0_m2ps == pytest.approx(0.08, rel=1e-5)
    dc = LSD2._replace(temperature_law=r.LAW_DOW_CORNING)
    res = fit.fit_rheometer([348.15], synthetic(0, fluid=dc, temps=[348.15], noise=0.0),
                            law="dow_corning", fit_temperature=False)
    assert res.nu0_m2ps == pytest.approx(0.08, rel=1e-5)


def test_shifted_critical_rate_is_carried_to_25C():
    fluid = LSD2._replace(shift_critical_rate=True)
    steps = synthetic(0, fluid=fluid, noise=0.0)
    res = fit.fit_rheometer(TEMPS_K[2:], steps[2:], shift_critical_rate=True)
    # reference step is 75 C: gc_T = 80 nu0 / nu_T there, carried back to 80
    assert res.shear_rate_crit_1ps == pytest.approx(80.0, rel=1e-4)
    assert res.steps[-1].shear_rate_crit_1ps > res.steps[0].shear_rate_crit_1ps


def test_fit_errors():
    with pytest.raises(ValueError, match="two temperature steps"):
        fit.fit_temperature_law([298.15], [0.08])
    with pytest.raises(ValueError, match="at least four points"):
        fit.fit_step([1.0, 2.0, 3.0], [1.0, 1.0, 1.0], 298.15)
    with pytest.raises(ValueError, match="> 0"):
        fit.fit_step([1.0, 2.0, 3.0, 4.0], [1.0, -1.0, 1.0, 1.0], 298.15)


def test_kinematic_from_measured():
    t = np.array([298.15, 398.15])
    rho = r.density_array(t, LSD2)
    g = np.array([10.0, 10.0])
    nu = np.array([0.05, 0.02])
    for q, v in [("dynamic_viscosity_Pas", nu * rho), ("shear_stress_Pa", nu * rho * g),
                 ("kinematic_viscosity_m2ps", nu)]:
        assert np.allclose(fit.kinematic_from_measured(q, g, v, t, LSD2), nu, rtol=1e-14)


# ---------------------------------------------------------------- readers


def test_example_files_read_alike():
    a = load_rheometer(EXAMPLES / "lsd2_rheometer.csv")
    b = load_rheometer(EXAMPLES / "lsd2_trios.txt")
    assert (a.kind, b.kind) == ("csv", "trios")
    assert b.encoding == "cp1252"
    assert b.metadata["Instrument name"] == "AR1000"
    assert len(a.steps) == len(b.steps) == 6
    for sa, sb in zip(a.steps, b.steps):
        assert sa.temperature_K == pytest.approx(sb.temperature_K, abs=1e-9)
        assert np.allclose(sa.values, sb.values)
        assert sa.quantity == "dynamic_viscosity_Pas"


def test_plain_csv_units_and_bracket_headers(tmp_path):
    f = tmp_path / "r.csv"
    f.write_text(
        "Shear rate [1/s];Kinematic viscosity [cSt];Temperature [K]\n"
        "1;80000;298.15\n10;70000;298.15\n100;40000;298.4\n1000;10000;298.0\n"
        "1;50000;323.15\n10;48000;323.15\n100;30000;323.2\n1000;9000;323.1\n",
        encoding="utf-8",
    )
    d = load_rheometer(f)
    assert [len(s.values) for s in d.steps] == [4, 4]
    assert d.steps[0].quantity == "kinematic_viscosity_m2ps"
    assert d.steps[0].values[0] == pytest.approx(0.08)
    assert d.steps[1].temperature_K == pytest.approx(323.15, abs=0.05)


def test_trios_comma_utf8_and_stress_column(tmp_path):
    text = (
        "Filename,x.tri\nInstrument name,AR1000\n\n"
        "Flow sweep - 50 °C\nVariables,Shear rate,Shear stress\n,1/s,kPa\n"
        ",1,0.05\n,10,0.5\n,100,4.0\n,1000,20\n"
    )
    f = tmp_path / "t.csv"
    f.write_text(text, encoding="utf-8")
    d = load_rheometer(f)
    assert d.kind == "trios" and d.encoding == "utf-8"
    s = d.steps[0]
    assert s.temperature_K == pytest.approx(323.15)
    assert s.quantity == "shear_stress_Pa"
    assert s.values[-1] == pytest.approx(20000.0)


def test_utf16_trios(tmp_path):
    f = tmp_path / "t.txt"
    f.write_bytes((EXAMPLES / "lsd2_trios.txt").read_bytes().decode("cp1252").encode("utf-16"))
    assert len(load_rheometer(f).steps) == 6


# ---------------------------------------------------------------- command line


def run(args):
    return runner.invoke(app, args)


# the example files give dynamic viscosity (density needed) of a fluid whose critical shear
# rate follows time-temperature superposition (fluids/examples/make_examples.py)
EXAMPLE_FLAGS = ("--density", "976", "--shift-critical-rate")


def test_cli_fit_both_examples_and_validate(tmp_path):
    for example in ("lsd2_rheometer.csv", "lsd2_trios.txt"):
        out = tmp_path / f"{example}.yaml"
        res = run(["fit-rheology", str(EXAMPLES / example), "--out", str(out), *EXAMPLE_FLAGS])
        assert res.exit_code == 0, res.output
        data = yaml.safe_load(out.read_text())
        assert data["kind"] == "fluid"
        assert data["temperature_constant_A"] == pytest.approx(1.37, abs=0.05)
        assert data["nominal_viscosity_m2_per_s"] == pytest.approx(0.08, rel=0.03)
        assert (tmp_path / f"{example}_fit.png").stat().st_size > 10000
        assert (tmp_path / f"{example}_fit.csv").exists()
        rep = json.loads((tmp_path / f"{example}_fit.json").read_text())
        assert len(rep["steps"]) == 6 and len(rep["steps"][0]["residuals_log10"]) == 25
        res = run(["validate", str(out)])
        assert res.exit_code == 0, res.output


def test_cli_json_dow_corning(tmp_path):
    res = run(["fit-rheology", str(EXAMPLES / "lsd2_rheometer.csv"), "--out", str(tmp_path / "f.yaml"),
               "--temperature-law", "dow_corning", "--format", "json", *EXAMPLE_FLAGS])
    assert res.exit_code == 0, res.output
    rep = json.loads(res.stdout)
    assert rep["temperature_fit"]["law"] == "dow_corning"
    assert rep["temperature_fit"]["temperature_constant_A"] is None
    assert rep["fluid"]["temperature_law"] == "dow_corning"


def _bad(tmp_path, text, *extra, encoding="utf-8"):
    f = tmp_path / "bad.csv"
    f.write_bytes(text.encode(encoding))
    res = run(["fit-rheology", str(f), "--out", str(tmp_path / "x.yaml"), "--base", "lsd2", *extra])
    return res


@pytest.mark.parametrize(
    "text, message",
    [
        ("shear_rate_1ps,viscosity_Pas,temperature_C\n", "no numeric data"),
        ("", "no numeric data"),
        ("hello\nworld\n", "no numeric data"),
        ("shear_rate_1ps,viscosity_Pas,temperature_C\n1,78,25\n10,-70,25\n", "viscosity_Pas: row 3: viscosity must be > 0"),
        ("shear_rate_1ps,viscosity_furlongs,temperature_C\n1,78,25\n", "viscosity_furlongs: unknown unit 'furlongs'"),
        ("shear_rate_1ps,viscosity_Pas,temperature_F\n1,78,25\n", "temperature_F: unknown unit 'F'"),
        ("shear_rate_1ps,viscosity_Pas,temperature_C\n1,abc,25\n", "viscosity_Pas: row 2: not a number"),
        ("shear_rate_1ps,speed_rpm,temperature_C\n1,78,25\n", "no viscosity, kinematic_viscosity or shear_stress"),
    ],
)
def test_cli_bad_files(tmp_path, text, message):
    res = _bad(tmp_path, text)
    assert res.exit_code == 2
    assert res.stderr.startswith("error: ")
    assert message in res.stderr
    assert "Traceback" not in res.stderr
    assert len(res.stderr.strip().splitlines()) == 1
    assert list(tmp_path.iterdir()) == [tmp_path / "bad.csv"]  # no output left behind


def test_cli_one_temperature_needs_no_fit_flag(tmp_path):
    rows = "\n".join(f"{g:g},{78 * (1 + g / 80) ** -0.85:.4g},25" for g in RATES)
    text = "shear_rate_1ps,viscosity_Pas,temperature_C\n" + rows + "\n"
    res = _bad(tmp_path, text)
    assert res.exit_code == 2
    assert "temperature: one temperature step only" in res.stderr
    res = _bad(tmp_path, text, "--no-fit-temperature")
    assert res.exit_code == 0, res.output
    assert yaml.safe_load((tmp_path / "x.yaml").read_text())["temperature_constant_A"] == 1.37


def test_cli_trios_without_temperature(tmp_path):
    text = "Flow sweep\nVariables\tShear rate\tViscosity\n\t1/s\tPa.s\n\t1\t78\n\t10\t70\n"
    res = _bad(tmp_path, text, encoding="cp1252")
    assert res.exit_code == 2
    assert "no temperature column" in res.stderr


def test_subprocess_fit_rheology(tmp_path):
    out = tmp_path / "sub.yaml"
    proc = subprocess.run(
        [sys.executable, "-m", "awdcli", "fit-rheology", str(EXAMPLES / "lsd2_trios.txt"),
         "--out", str(out), "--format", "json", *EXAMPLE_FLAGS],
        capture_output=True, text=True, timeout=120,
    )
    assert proc.returncode == 0, proc.stderr
    assert "kinematic viscosity from density 976 kg/m^3 at 25 C (--density)" in proc.stderr
    rep = json.loads(proc.stdout)
    assert rep["file_kind"] == "trios"
    assert rep["temperature_fit"]["temperature_constant_A"] == pytest.approx(1.37, abs=0.05)
    assert out.exists()
    proc = subprocess.run(
        [sys.executable, "-m", "awdcli", "fit-rheology", str(tmp_path / "missing.csv")],
        capture_output=True, text=True, timeout=120,
    )
    assert proc.returncode == 2
    assert proc.stderr.startswith("error: ") and "missing.csv" in proc.stderr


@settings(max_examples=50, deadline=None)
@given(
    text=st.text(alphabet=st.sampled_from(list("0123456789.,-\t\n ;e[]()/°CKsPa_abrtvynif")), max_size=300),
    header=st.sampled_from([
        "", "shear_rate_1ps,viscosity_Pas,temperature_C\n",
        "Variables\tShear rate\tViscosity\tTemperature\n\t1/s\tPa.s\t°C\n",
    ]),
)
def test_reader_never_fails_uncontrolled(tmp_path_factory, text, header):
    from awdcli.errors import InputError

    f = tmp_path_factory.mktemp("fuzz") / "f.csv"
    f.write_text(header + text, encoding="utf-8")
    try:
        d = load_rheometer(f)
    except InputError as exc:
        assert exc.file == str(f)
        return
    for s in d.steps:
        assert np.all(s.shear_rate_1ps > 0) and np.all(s.values > 0)
        assert np.isfinite(s.temperature_K)


def test_trios_temperature_from_block_entry(tmp_path):
    f = tmp_path / "t.txt"
    f.write_text(
        "[step]\nFlow sweep 1\nTemperature\t348.15 K\nVariables\tShear rate\tViscosity\n\t1/s\tmPa.s\n"
        "\t1\t30000\n\t10\t29000\n\n[step]\nFlow sweep 2\nTemperature\t100\n"
        "Variables\tShear rate\tViscosity\n\t1/s\tmPa.s\n\t1\t20000\n\t10\t19000\n"
    )
    d = load_rheometer(f)
    assert [s.name for s in d.steps] == ["Flow sweep 1", "Flow sweep 2"]
    assert [s.temperature_K for s in d.steps] == pytest.approx([348.15, 373.15])
    assert d.steps[0].values[0] == pytest.approx(30.0)


def test_cli_step_with_too_few_points(tmp_path):
    rows = "\n".join(f"{g:g},{78 * (1 + g / 80) ** -0.85:.4g},25" for g in RATES)
    text = "shear_rate_1ps,viscosity_Pas,temperature_C\n" + rows + "\n1,50,50\n10,49,50\n"
    res = _bad(tmp_path, text)
    assert res.exit_code == 2
    assert "step at 50.0 C: need at least four points" in res.stderr


def test_trios_with_header_sections_and_empty_values(tmp_path):
    f = tmp_path / "t.txt"
    f.write_text(
        "Filename\tpdms\nOperator\t\n[File Parameters]\nInstrument type\tDiscovery HR-2\n"
        "Temperature\t999\n[step]\nFlow sweep - 75 °C\nNumber of points\t4\n"
        "Variables\tShear rate\tViscosity\n\t1/s\tPa.s\n\t1\t30\n\t10\t29\n\t100\t20\n\t1000\t6\n"
    )
    d = load_rheometer(f)
    assert d.metadata["Operator"] == "" and d.metadata["Instrument type"] == "Discovery HR-2"
    assert d.steps[0].name == "Flow sweep - 75 °C"
    assert d.steps[0].temperature_K == pytest.approx(348.15)


def test_cli_fluid_file_used_by_a_case_at_once(tmp_path, monkeypatch):
    import awdcli.outputs as outputs
    from awdcli.config import load_case

    axes = []
    save = outputs.save_figure

    def keep(fig, path, *args, **kwargs):
        axes.extend(
            (ax.get_xscale(), ax.get_yscale(), ax.get_xlabel(), ax.get_ylabel(), ax.get_legend())
            for ax in fig.axes
        )
        return save(fig, path, *args, **kwargs)

    monkeypatch.setattr(outputs, "save_figure", keep)
    out = tmp_path / "fitted.yaml"
    res = run(["fit-rheology", str(EXAMPLES / "lsd2_rheometer.csv"), "--out", str(out), *EXAMPLE_FLAGS,
               "--format", "json"])
    assert res.exit_code == 0, res.output
    # the report: every parameter with its standard error, R^2 per step and across steps
    rep = json.loads(res.stdout)
    for step in rep["steps"]:
        for value, se in (("nominal_viscosity_m2_per_s", "nominal_viscosity_se_m2_per_s"),
                          ("critical_shear_rate_per_s", "critical_shear_rate_se_per_s")):
            assert 0.0 < step[se] < 0.2 * step[value]
        assert 0.0 < step["slope_m_se"] < 0.05 and step["r2"] > 0.99
    assert rep["temperature_fit"]["temperature_constant_A_se"] > 0.0
    assert rep["temperature_fit"]["r2"] > 0.99
    # the figure: data and fit on log axes (fig. 5.17/5.18), labelled with units
    (xs1, ys1, xl1, yl1, leg1), (_, ys2, xl2, yl2, leg2) = axes
    assert (xs1, ys1, ys2) == ("log", "log", "log")
    assert "[1/s]" in xl1 and "[cSt]" in yl1 and "[C]" in xl2 and "[cSt]" in yl2
    assert leg1 is not None and leg2 is not None
    # a case names the fitted file as its visco fluid and the rheology model takes it
    case = load_case({"vehicle": "defender110", "soil": "clay", "layout": "O-SC-O",
                      "fluid": str(out)})
    fluid = r.from_config(case.fluids["centre"])
    assert case.fluids["centre"].name == "fitted"
    for t_K in (298.15, 373.15, 423.15):
        assert r.nu_zero_shear(t_K, fluid) == pytest.approx(r.nu_zero_shear(t_K, LSD2), rel=0.05)
    assert r.kinematic_viscosity(200.0, 323.15, fluid) == pytest.approx(
        r.kinematic_viscosity(200.0, 323.15, LSD2), rel=0.1
    )
