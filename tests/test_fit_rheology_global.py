"""The global rheology fit (every point, both temperature laws), the density used for dynamic
data, duplicate sweeps and units warnings of ``awdcli fit-rheology``.

Synthetic fluid with its own Dow Corning slope: B = 763 K (the commonly published constant
slope, against the thesis's 722.5 + 3.2e-5 nu0 = 725.2 K at 85 kcSt), nu0 = 0.085 m^2/s,
gc = 60 1/s, m = -0.7, sampled at 20 shear rates and five temperatures with 3 % log-normal
noise.
"""

import json

import numpy as np
import pytest
import yaml
from typer.testing import CliRunner

from awdcli.cli.app import app
from awdcli.visco import fit
from awdcli.visco import rheology as r

runner = CliRunner()
B_K, NU0, GC, M = 763.0, 0.085, 60.0, -0.7
RHO = 970.0
DC = r.make_fluid(NU0, GC, M, density_kgpm3=RHO, temperature_law="dow_corning",
                  dow_corning_slope_K=B_K, shift_critical_rate=True)
TEMPS_C = (25.0, 50.0, 80.0, 110.0, 140.0)
RATES = np.logspace(-1, 3.5, 20)
SEED = 0


def sweeps(seed, fluid=DC, temps=TEMPS_C, noise=0.03):
    rng = np.random.default_rng(seed)
    out = []
    for t_c in temps:
        t = t_c + rng.uniform(-0.1, 0.1, RATES.size)
        nu = r.kinematic_viscosity_array(RATES, t + 273.15, fluid)
        out.append((t, RATES, nu * np.exp(noise * rng.standard_normal(RATES.size))))
    return out


def write_csv(path, data, dynamic=False, rho=RHO):
    col = "viscosity_Pas" if dynamic else "kinematic_viscosity_cSt"
    lines = [f"shear_rate_1ps,{col},temperature_C"]
    for t, g, nu in data:
        v = nu * r.density_array(t + 273.15, DC._replace(density_kgpm3=rho)) if dynamic else nu * 1e6
        lines += [f"{a:.6g},{b:.6g},{c:.3f}" for a, b, c in zip(g, v, t)]
    path.write_text("\n".join(lines) + "\n")
    return path


def write_trios(path, data):
    lines = ["Instrument name\tAR1000", ""]
    for t, g, nu in data:
        mu = nu * r.density_array(t + 273.15, DC)
        lines += ["[step]", f"Flow sweep - {np.mean(t):.0f} °C",
                  "Variables\tShear rate\tViscosity\tTemperature", "\t1/s\tPa.s\t°C"]
        lines += [f"\t{a:.6g}\t{b:.6g}\t{c:.3f}" for a, b, c in zip(g, mu, t)]
        lines.append("")
    path.write_text("\n".join(lines), encoding="cp1252")
    return path


def within_two_sigma(g, b=B_K, nu0=NU0, gc=GC, m=M):
    return {
        "B": abs(g["dow_corning_slope_K"] - b) < 2 * g["dow_corning_slope_K_se"],
        "nu0": abs(g["nominal_viscosity_m2_per_s"] - nu0) < 2 * g["nominal_viscosity_se_m2_per_s"],
        "gc": abs(g["critical_shear_rate_per_s"] - gc) < 2 * g["critical_shear_rate_se_per_s"],
        "m": abs(g["slope_m"] - m) < 2 * g["slope_m_se"],
    }


@pytest.mark.parametrize("kind", ["csv", "trios"])
def test_cli_recovers_b_nu25_gc_m_within_two_sigma(tmp_path, kind):
    # one seed end to end; the coverage of the 2-sigma band over many seeds is tested below
    data = sweeps(SEED)
    f = write_csv(tmp_path / "d.csv", data) if kind == "csv" else write_trios(tmp_path / "d.txt", data)
    out = tmp_path / "fitted.yaml"
    res = runner.invoke(app, ["fit-rheology", str(f), "--out", str(out), "--temperature-law",
                              "dow_corning", "--shift-critical-rate", "--density", str(RHO),
                              "--format", "json"])
    assert res.exit_code == 0, res.output
    rep = json.loads(res.stdout)
    g = rep["global_fit"]
    assert within_two_sigma(g) == {"B": True, "nu0": True, "gc": True, "m": True}, g
    # the standard errors are small: the fit pins each parameter
    assert g["dow_corning_slope_K_se"] < 10.0 and g["slope_m_se"] < 0.02
    # the fluid file carries the fitted slope and is used as fitted
    fl = yaml.safe_load(out.read_text())
    assert fl["temperature_law"] == "dow_corning"
    assert fl["dow_corning_slope_K"] == pytest.approx(g["dow_corning_slope_K"])
    assert fl["critical_shear_rate_per_s"] == pytest.approx(g["critical_shear_rate_per_s"])
    assert runner.invoke(app, ["validate", str(out)]).exit_code == 0
    # per-step values are reported too, each with its standard error
    assert len(rep["steps"]) == 5 and all(s["slope_m_se"] > 0 for s in rep["steps"])


def test_two_sigma_coverage_over_seeds():
    # the reported standard errors are honest: about 95 % of the errors lie within 2 sigma
    hits = []
    for seed in range(30):
        data = sweeps(100 + seed)
        res = fit.fit_rheometer([np.mean(t) + 273.15 for t, _, _ in data],
                                [(g, nu, t + 273.15) for t, g, nu in data],
                                law="dow_corning", shift_critical_rate=True)
        hits += list(within_two_sigma(fit.report(res)["global_fit"]).values())
    assert 0.85 <= np.mean(hits) <= 1.0


def test_fixed_thesis_slope_cannot_recover_another_slope():
    # the thesis's slope (eq. 5.2, 725 K at 85 kcSt) held: nu0 and the fit quality suffer
    data = sweeps(5)
    args = ([np.mean(t) + 273.15 for t, _, _ in data], [(g, nu, t + 273.15) for t, g, nu in data])
    free = fit.fit_rheometer(*args, law="dow_corning", shift_critical_rate=True)
    held = fit.fit_rheometer(*args, law="dow_corning", shift_critical_rate=True,
                             dow_corning_slope="thesis")
    gf = free.global_fit
    assert abs(gf.dow_corning_slope_K - B_K) < 3 * gf.dow_corning_slope_K_se
    assert held.global_fit.dow_corning_slope_K == pytest.approx(722.5 + 3.2e-5 * 85000.0, rel=1e-3)
    assert held.global_fit.dow_corning_slope_K_se is None
    assert held.global_fit.rmse_log10 > 1.1 * free.global_fit.rmse_log10
    assert abs(held.nu0_m2ps / NU0 - 1.0) > 3 * abs(free.nu0_m2ps / NU0 - 1.0)


def test_global_fit_needs_no_25C_step():
    # gc and m from all steps: without a 25 C step the global fit still gives the 25 C gc
    data = sweeps(3, temps=(60.0, 90.0, 120.0, 150.0))
    res = fit.fit_rheometer([np.mean(t) + 273.15 for t, _, _ in data],
                            [(g, nu, t + 273.15) for t, g, nu in data],
                            law="dow_corning", shift_critical_rate=True)
    g = res.global_fit
    assert g.shear_rate_crit_1ps == pytest.approx(GC, rel=0.1)
    assert g.slope_m == pytest.approx(M, abs=0.03)
    # the nearest step's own critical rate is the shifted one, gc nu0 / nu_T = 1.86 gc at 60 C
    shift = 10.0 ** (B_K * (1.0 / 298.15 - 1.0 / res.steps[0].temperature_K))
    assert shift == pytest.approx(1.86, abs=0.01)
    assert res.steps[0].shear_rate_crit_1ps == pytest.approx(GC * shift, rel=0.1)


def test_log_log_global_fit_exact():
    fl = r.make_fluid(0.08, 80.0, -0.85, loglog_constant_A=1.37)
    data = sweeps(0, fluid=fl, noise=0.0)
    res = fit.fit_rheometer([np.mean(t) + 273.15 for t, _, _ in data],
                            [(g, nu, t + 273.15) for t, g, nu in data])
    g = res.global_fit
    assert (g.nu0_m2ps, g.loglog_constant_A, g.shear_rate_crit_1ps, g.slope_m) == pytest.approx(
        (0.08, 1.37, 80.0, -0.85), rel=1e-6)


def test_wrong_shift_choice_is_warned(tmp_path):
    f = write_csv(tmp_path / "d.csv", sweeps(2))
    res = runner.invoke(app, ["fit-rheology", str(f), "--out", str(tmp_path / "f.yaml"),
                              "--temperature-law", "dow_corning"])
    assert res.exit_code == 0, res.output
    assert "fit clearly better with --shift-critical-rate" in res.stderr


# ------------------------------------------------------------------ density


def test_dynamic_data_without_density_is_refused(tmp_path):
    f = write_csv(tmp_path / "d.csv", sweeps(1), dynamic=True)
    out = tmp_path / "f.yaml"
    res = runner.invoke(app, ["fit-rheology", str(f), "--out", str(out)])
    assert res.exit_code == 2
    assert res.stderr.startswith(f"error: {f}: density: ")
    assert "--density [kg/m^3]" in res.stderr and not out.exists()


def test_density_flag_sets_the_conversion_and_is_printed(tmp_path):
    f = write_csv(tmp_path / "d.csv", sweeps(1), dynamic=True, rho=RHO)
    nu0 = {}
    for rho in (RHO, 1.1 * RHO):
        out = tmp_path / f"f{rho:.0f}.yaml"
        res = runner.invoke(app, ["fit-rheology", str(f), "--out", str(out), "--density", str(rho),
                                  "--temperature-law", "dow_corning", "--shift-critical-rate"])
        assert res.exit_code == 0, res.output
        assert f"kinematic viscosity from density {rho:g} kg/m^3 at 25 C (--density)" in res.stderr
        fl = yaml.safe_load(out.read_text())
        assert fl["density_kg_per_m3"] == pytest.approx(rho)
        assert any("--density" in n for n in fl["notes"])
        nu0[rho] = fl["nominal_viscosity_m2_per_s"]
    # nu = mu / rho: 10 % more density, 10 % less kinematic viscosity
    assert nu0[1.1 * RHO] == pytest.approx(nu0[RHO] / 1.1, rel=1e-6)
    assert nu0[RHO] == pytest.approx(NU0, rel=0.03)


def test_base_fluid_density_is_named_when_used(tmp_path):
    f = write_csv(tmp_path / "d.csv", sweeps(1), dynamic=True)
    res = runner.invoke(app, ["fit-rheology", str(f), "--out", str(tmp_path / "f.yaml"),
                              "--base", "lsd2", "--temperature-law", "dow_corning"])
    assert res.exit_code == 0, res.output
    assert "density 976 kg/m^3 at 25 C (--base lsd2)" in res.stderr


def test_kinematic_data_need_no_density(tmp_path):
    f = write_csv(tmp_path / "d.csv", sweeps(1))
    res = runner.invoke(app, ["fit-rheology", str(f), "--out", str(tmp_path / "f.yaml"),
                              "--temperature-law", "dow_corning", "--shift-critical-rate"])
    assert res.exit_code == 0, res.output
    assert "kinematic viscosity from" not in res.stderr


# ------------------------------------------------------------------ duplicates and units


def _two_sweeps_at_50C(tmp_path, step_column):
    data = sweeps(4, temps=(25.0, 50.0, 50.0, 100.0))
    head = "shear_rate_1ps,kinematic_viscosity_cSt,temperature_C" + (",step" if step_column else "")
    lines = [head]
    for k, (t, g, nu) in enumerate(data):
        lines += [f"{a:.6g},{b * 1e6:.6g},{c:.3f}" + (f",s{k}" if step_column else "")
                  for a, b, c in zip(g, nu, t)]
    f = tmp_path / f"dup{int(step_column)}.csv"
    f.write_text("\n".join(lines) + "\n")
    return f


@pytest.mark.parametrize("step_column", [False, True])
def test_two_sweeps_at_one_temperature_are_refused_or_merged(tmp_path, step_column):
    f = _two_sweeps_at_50C(tmp_path, step_column)
    out = tmp_path / "f.yaml"
    args = ["fit-rheology", str(f), "--out", str(out), "--temperature-law", "dow_corning"]
    res = runner.invoke(app, args)
    assert res.exit_code == 2
    line = res.stderr.strip()
    assert line.startswith(f"error: {f}: step: steps ") and "same temperature" in line
    assert "--merge-duplicates" in line and "\n" not in line and not out.exists()
    res = runner.invoke(app, args + ["--merge-duplicates", "--format", "json"])
    assert res.exit_code == 0, res.output
    rep = json.loads(res.stdout)
    assert len(rep["steps"]) == 3 and rep["steps"][1]["n_points"] == 2 * RATES.size


def test_trios_blocks_at_one_temperature_are_refused(tmp_path):
    f = write_trios(tmp_path / "d.txt", sweeps(4, temps=(25.0, 75.0, 75.0)))
    res = runner.invoke(app, ["fit-rheology", str(f), "--out", str(tmp_path / "f.yaml"),
                              "--density", "970"])
    assert res.exit_code == 2 and "same temperature" in res.stderr


def test_implausible_rows_are_warned(tmp_path):
    data = sweeps(6, temps=(25.0, 50.0, 80.0))
    f = tmp_path / "d.csv"
    lines = ["shear_rate_1ps,kinematic_viscosity_cSt,temperature_C"]
    for t, g, nu in data:
        lines += [f"{a:.6g},{b * 1e6:.6g},{c:.3f}" for a, b, c in zip(g, nu, t)]
    lines += [f"{a:.6g},{0.5:.6g},{353.15:.2f}" for a in RATES[:5]]  # K typed as C, 0.5 cSt
    f.write_text("\n".join(lines) + "\n")
    res = runner.invoke(app, ["fit-rheology", str(f), "--out", str(tmp_path / "f.yaml"),
                              "--temperature-law", "dow_corning"])
    assert res.exit_code == 0, res.output
    warn = [ln for ln in res.stderr.splitlines() if ln.startswith("warning:")]
    first = 2 + 3 * RATES.size  # the file row of the first added point
    assert any(f"row {first}, {first + 1}" in w and "temperature 353" in w and "-60..300 C" in w
               for w in warn), warn
    assert any(f"row {first}" in w and "below 1 cSt" in w for w in warn), warn


def test_thesis_slope_with_a_sloped_base_fluid_writes_what_it_fitted(tmp_path):
    # the fluid file must carry the slope the fit used: the thesis's, not the base's 763 K
    base = tmp_path / "sloped.yaml"
    import yaml as _y
    from awdcli.config import load_fluid
    cfg = load_fluid("lsd2").model_dump(exclude_computed_fields=True)
    cfg.update(name="sloped", temperature_law="dow_corning", dow_corning_slope_K=763.0,
               temperature_constant_A=None)
    base.write_text(_y.safe_dump(cfg))
    f = write_csv(tmp_path / "d.csv", sweeps(1))
    out = tmp_path / "f.yaml"
    res = runner.invoke(app, ["fit-rheology", str(f), "--out", str(out), "--base", str(base),
                              "--temperature-law", "dow_corning", "--dow-corning-slope", "thesis",
                              "--shift-critical-rate", "--format", "json"])
    assert res.exit_code == 0, res.output
    g = json.loads(res.stdout)["global_fit"]
    assert g["dow_corning_slope_source"] == "thesis"
    fl = _y.safe_load(out.read_text())
    assert fl.get("dow_corning_slope_K") is None  # the law's default: the thesis's slope
    p = r.from_config(load_fluid(str(out)))
    assert r.nu_zero_shear(423.15, p) == pytest.approx(
        r.nu_dow_corning_array(423.15, g["nominal_viscosity_m2_per_s"]), rel=1e-9)
    assert any("the thesis's 722.5" in n for n in fl["notes"])


def test_step_level_standard_errors_are_reported():
    # a systematic offset per step (about 1 K of temperature error) correlates the points of a
    # step: the pointwise errors of nu0 and B are then too small, the steps' law gives honest ones
    rng = np.random.default_rng(3)
    hits_point, hits_step = [], []
    for seed in range(20):
        data = sweeps(200 + seed)
        data = [(t, g, nu * 10.0 ** (0.008 * rng.standard_normal())) for t, g, nu in data]
        res = fit.fit_rheometer([np.mean(t) + 273.15 for t, _, _ in data],
                                [(g, nu, t + 273.15) for t, g, nu in data],
                                law="dow_corning", shift_critical_rate=True)
        rep = fit.report(res)["global_fit"]
        err = abs(rep["dow_corning_slope_K"] - B_K)
        hits_point.append(err < 2 * rep["dow_corning_slope_K_se"])
        hits_step.append(err < 2 * rep["step_level_se"]["dow_corning_slope_K_se"])
    assert np.mean(hits_step) >= 0.8 > np.mean(hits_point)
