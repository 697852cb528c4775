"""Literature rigid-wheel cases written as files and run through ``awdcli tyre sweep``.

Each case is checked against an independent adaptive quadrature of the same equations
written here (scipy ``quad`` and ``brentq``), not against the compiled kernels.
"""

import json
import math

import numpy as np
import pytest
import yaml
from scipy.integrate import quad
from scipy.optimize import brentq
from typer.testing import CliRunner

from awdcli.cli.app import app
from awdcli.config import load_soil
from awdcli.errors import InputError

G = 9.80665

# Wong & Reece-type driven rigid wheel on a frictional sand without cohesive modulus (kc = 0)
SAND = dict(n=1.1, kphi_SI=1.52843e6, c_Pa=1040.0, phi_deg=28.0, K_m=0.01)
WHEEL = dict(R=0.5, b=0.2, W=4000.0)


def soil_yaml(path, **fields):
    doc = {"kind": "soil", "name": path.stem, "density_g_per_cm3": 1.6}
    doc.update(fields)
    path.write_text(yaml.safe_dump(doc, sort_keys=False))
    return path


def sand_file(tmp_path, **extra):
    n = SAND["n"]
    return soil_yaml(tmp_path / "sand_kc0.yaml", n=n, kc_N_per_cm_n1=0,
                     kphi_N_per_cm_n2=SAND["kphi_SI"] / 100.0 ** (n + 2.0),
                     cohesion_N_per_cm2=SAND["c_Pa"] / 1e4,
                     friction_angle_deg=SAND["phi_deg"], shear_modulus_cm=SAND["K_m"] * 100.0,
                     **extra)


def wheel_file(tmp_path):
    """The library vehicle with the literature wheel as its tyre (radius = rolling radius)."""
    from pathlib import Path

    doc = yaml.safe_load((Path(__file__).resolve().parents[1] / "vehicles" /
                          "defender110.yaml").read_text())
    cm = {"free_radius_cm": WHEEL["R"] * 100.0, "dynamic_radius_cm": WHEEL["R"] * 100.0,
          "width_cm": WHEEL["b"] * 100.0, "contact_width_cm": WHEEL["b"] * 100.0}
    doc["tyre"].update(cm)
    path = tmp_path / "wheel.yaml"
    path.write_text(yaml.safe_dump(doc, sort_keys=False))
    return path


def sweep(soil, *args, slip="0.2:0.2:1", wheel=None):
    geometry = (["--vehicle", str(wheel)] if wheel is not None else
                ["--radius", str(WHEEL["R"]), "--width", str(WHEEL["b"])])
    res = CliRunner().invoke(app, ["tyre", "sweep", "--soil", str(soil), *geometry, "--load",
                                   str(WHEEL["W"]), "--slip", slip, "--format", "json",
                                   "--out", str(soil.parent / "out"), *args])
    assert res.exit_code == 0, res.output
    return json.loads(res.stdout)


def wong_reece_quadrature(sigma_of_depth, R, b, W, i, c, phi, K, c1, c2):
    """Entry angle [rad], drawbar pull [N], torque [N m] of a driven rigid wheel (Wong and
    Reece 1967): sigma front of theta_m from the depth R (cos th - cos th1), rear mirrored
    onto the front branch; j = R [(th1 - th) - (1 - i)(sin th1 - sin th)]."""
    tanphi = math.tan(phi)

    def parts(th1):
        thm = (c1 + c2 * i) * th1

        def sigma(th):
            if th >= thm:
                return sigma_of_depth(R * (math.cos(th) - math.cos(th1)))
            return sigma_of_depth(R * (math.cos(th1 - th / thm * (th1 - thm)) - math.cos(th1)))

        def tau(th):
            j = R * ((th1 - th) - (1.0 - i) * (math.sin(th1) - math.sin(th)))
            return (c + sigma(th) * tanphi) * (1.0 - math.exp(-j / K))

        opts = dict(points=[thm], limit=200, epsabs=1e-9, epsrel=1e-9)
        w = quad(lambda t: sigma(t) * math.cos(t) + tau(t) * math.sin(t), 0.0, th1, **opts)[0]
        dp = quad(lambda t: tau(t) * math.cos(t) - sigma(t) * math.sin(t), 0.0, th1, **opts)[0]
        tq = quad(tau, 0.0, th1, **opts)[0]
        return b * R * w, b * R * dp, b * R * R * tq

    th1 = brentq(lambda t: parts(t)[0] - W, 1e-4, 1.3, xtol=1e-13)
    _, dp, tq = parts(th1)
    return th1, dp, tq


def bekker_sigma(kc, kphi, n, b):
    return lambda z: (kc / b + kphi) * z ** n if z > 0.0 else 0.0


def reece_sigma(k1, k2, n, b):
    return lambda z: (k1 + k2 * b) * (z / b) ** n if z > 0.0 else 0.0


def check_row(row, th1, dp, tq, R):
    # within 0.1 % (the residual 0.02 % is the standstill fade v^2 / (v^2 + v_eps^2) at 3 m/s)
    assert row["theta_entry_rad"] == pytest.approx(th1, rel=1e-3)
    assert row["sinkage_m"] == pytest.approx(R * (1.0 - math.cos(th1)), rel=1e-3)
    assert row["Fx_N"] == pytest.approx(dp, rel=1e-3, abs=1e-4 * WHEEL["W"])
    assert row["drive_torque_Nm"] == pytest.approx(tq, rel=1e-3)


def test_wong_reece_sand_with_kc_zero_from_files_matches_quadrature(tmp_path):
    """The wheel (vehicle file) and the soil (kc = 0, c1/c2) as files, checked against the
    quadrature; the CLI flags --c1/--c2 override the file."""
    soil = sand_file(tmp_path, wong_reece_c1=0.3, wong_reece_c2=0.25)
    R, b, W = WHEEL["R"], WHEEL["b"], WHEEL["W"]
    sig = bekker_sigma(0.0, SAND["kphi_SI"], SAND["n"], b)
    args = (R, b, W, 0.2, SAND["c_Pa"], math.radians(SAND["phi_deg"]), SAND["K_m"])
    row = sweep(soil, "--wong-reece", wheel=wheel_file(tmp_path))[0]
    check_row(row, *wong_reece_quadrature(sig, *args, 0.3, 0.25), R)
    flagged = sweep(soil, "--wong-reece", "--c1", "0.43", "--c2", "0.32")[0]
    check_row(flagged, *wong_reece_quadrature(sig, *args, 0.43, 0.32), R)
    assert abs(flagged["Fx_N"] - row["Fx_N"]) > 0.02 * W  # c1, c2 matter


def test_reece_law_from_files_matches_quadrature(tmp_path):
    """Reece's p = (k1 + k2 b)(z/b)^n declared in the file (k1 [kN/m^2], k2 [kN/m^3]), and
    the same soil in the dimensionless form (k1 = c kc', k2 = gamma_s kphi')."""
    n, c, phi, K = 0.8, 1000.0, 30.0, 0.015
    kc_p, kphi_p, rho = 20.0, 800.0, 1.6
    k1, k2 = c * kc_p, rho * 1000.0 * G * kphi_p
    common = dict(n=n, cohesion_N_per_cm2=c / 1e4, friction_angle_deg=phi,
                  shear_modulus_cm=K * 100.0, pressure_sinkage_law="reece")
    dim = soil_yaml(tmp_path / "reece_k1k2.yaml", reece_k1_kPa=k1 / 1e3,
                    reece_k2_kN_per_m3=k2 / 1e3, **common)
    prime = soil_yaml(tmp_path / "reece_prime.yaml", reece_kc_prime=kc_p,
                      reece_kphi_prime=kphi_p, **common)
    R, b, W = WHEEL["R"], WHEEL["b"], WHEEL["W"]
    th1, dp, tq = wong_reece_quadrature(reece_sigma(k1, k2, n, b), R, b, W, 0.3, c,
                                        math.radians(phi), K, 0.18, 0.32)
    flags = ("--wong-reece", "--c1", "0.18", "--c2", "0.32")
    a = sweep(dim, *flags, slip="0.3:0.3:1")[0]
    check_row(a, th1, dp, tq, R)
    p = sweep(prime, *flags, slip="0.3:0.3:1")[0]
    assert p["Fx_N"] == pytest.approx(a["Fx_N"], rel=1e-9)
    assert p["sinkage_m"] == pytest.approx(a["sinkage_m"], rel=1e-9)


def test_rigid_wheel_without_rebound_matches_eq_3_11(tmp_path):
    """--rigid --no-rebound is eq. 3.11: W = b R int_0^th1 p(z) cos th dth with the contact
    ending at bottom dead centre; --rigid alone keeps the elastic rebound behind it and sinks
    less.  The JSON carries eq. 3.12 and eq. 3.14 for reference."""
    loam = load_soil("loam")
    kc, kphi, n = loam.kc_SI, loam.kphi_SI, loam.n
    R, b, W = 0.38, 0.25, 6000.0
    sig = bekker_sigma(kc, kphi, n, b)

    def load(th1):
        return b * R * quad(lambda t: sig(R * (math.cos(t) - math.cos(th1))) * math.cos(t),
                            0.0, th1, epsrel=1e-11)[0]

    th1 = brentq(lambda t: load(t) - W, 1e-3, 1.0, xtol=1e-13)
    z_exact = R * (1.0 - math.cos(th1))
    base = ["tyre", "sweep", "--soil", "loam", "--radius", str(R), "--width", str(b), "--load",
            str(W), "--slip", "0:0:1", "--format", "json"]
    rows = {}
    for name, extra in (("thesis", ["--no-rebound"]), ("rebound", [])):
        res = CliRunner().invoke(app, base + ["--rigid", *extra, "--out", str(tmp_path / name)])
        assert res.exit_code == 0, res.output
        rows[name] = json.loads(res.stdout)[0]
    assert rows["thesis"]["sinkage_m"] == pytest.approx(z_exact, rel=2e-3)
    assert rows["rebound"]["sinkage_m"] < 0.9 * z_exact
    k = kc / b + kphi
    z312 = (3.0 * W / (b * (3.0 - n) * k * math.sqrt(2.0 * R))) ** (2.0 / (2.0 * n + 1.0))
    assert rows["thesis"]["sinkage_eq312_m"] == pytest.approx(z312, rel=1e-9)
    assert rows["thesis"]["compaction_resistance_eq314_N"] == pytest.approx(
        b * k * z312 ** (n + 1.0) / (n + 1.0), rel=1e-9)
    # eq. 3.13 of the no-rebound wheel equals eq. 3.14 at its own sinkage (exact for a circle)
    assert rows["thesis"]["rolling_resistance_external_N"] == pytest.approx(
        b * k * z_exact ** (n + 1.0) / (n + 1.0), rel=3e-3)


def test_literature_soil_needs_no_as2tm_coefficients(tmp_path):
    cfg = load_soil(sand_file(tmp_path))
    assert (cfg.slippery_coefficient, cfg.compaction_capability,
            cfg.rolling_resistance_correction, cfg.shearing_offset_cm,
            cfg.damping_Ns_per_m) == (0.0, 1.0, 0.0, 0.0, 0.0)
    assert cfg.stiffness_N_per_cm3 is None and cfg.stiffness_N_per_m3 >= 1e15
    assert (cfg.wong_reece_c1, cfg.wong_reece_c2) == (0.43, 0.32)
    shown = CliRunner().invoke(app, ["show", "soil", str(tmp_path / "sand_kc0.yaml")])
    assert shown.exit_code == 0, shown.output
    assert "wong_reece_c1: 0.43" in shown.stdout and "wong_reece_c2: 0.32" in shown.stdout


@pytest.mark.parametrize("fields,needle", [
    (dict(kc_N_per_cm_n1=0, kphi_N_per_cm_n2=0), "kc/b + kphi"),
    (dict(kc_N_per_cm_n1=1.0), "kphi_N_per_cm_n2"),
    (dict(pressure_sinkage_law="reece", reece_k1_kPa=10.0), "reece_k2_kN_per_m3"),
    (dict(pressure_sinkage_law="reece", reece_k1_kPa=1.0, reece_k2_kN_per_m3=1.0,
          kc_N_per_cm_n1=1.0, kphi_N_per_cm_n2=1.0), "not kc_N_per_cm_n1"),
    (dict(kc_N_per_cm_n1=1.0, kphi_N_per_cm_n2=1.0, reece_kc_prime=3.0), "reece"),
    (dict(kc_N_per_cm_n1=1.0, kphi_N_per_cm_n2=1.0, density_g_per_cm3=1600.0), "g/cm^3"),
    (dict(kc_N_per_cm_n1=0.0, kphi_N_per_cm_n2=1.52843e+6), "N/cm^(n+2)"),  # SI typed
    (dict(kc_N_per_cm_n1=2.0e+4, kphi_N_per_cm_n2=1.0), "N/cm^(n+1)"),
    (dict(kc_N_per_cm_n1=1.0, kphi_N_per_cm_n2=1.0, cohesion_N_per_cm2=23000.0), "N/cm^2"),
])
def test_bad_pressure_sinkage_declarations_are_rejected(tmp_path, fields, needle):
    base = dict(n=1.0, cohesion_N_per_cm2=0.1, friction_angle_deg=30.0, shear_modulus_cm=1.0)
    path = soil_yaml(tmp_path / "bad.yaml", **{**base, **fields})
    with pytest.raises(InputError) as exc:
        load_soil(path)
    assert needle in str(exc.value)
    res = CliRunner().invoke(app, ["tyre", "sweep", "--soil", str(path), "--out",
                                   str(tmp_path / "o")])
    assert res.exit_code == 2
    assert res.stderr.startswith("error: ") and needle in res.stderr


@pytest.mark.parametrize("args,needle", [(["--c1", "0.3"], "--wong-reece"),
                                         (["--wong-reece", "--c2", "1.5"], "[0, 1]")])
def test_wong_reece_flags_are_checked(tmp_path, args, needle):
    res = CliRunner().invoke(app, ["tyre", "sweep", "--soil", "sand", *args, "--out",
                                   str(tmp_path)])
    assert res.exit_code == 2 and needle in res.stderr


@pytest.mark.parametrize("flag,value,unit", [("--pressure", "190000", "bar"),
                                             ("--pressure", "0.05", "bar"),
                                             ("--radius", "38", "m"),
                                             ("--width", "24.8", "m")])
def test_implausible_thesis_unit_flags_are_rejected(tmp_path, flag, value, unit):
    res = CliRunner().invoke(app, ["tyre", "sweep", "--soil", "loam", flag, value, "--out",
                                   str(tmp_path)])
    assert res.exit_code == 2
    line = res.stderr.strip()
    assert line.count("\n") == 0 and flag.lstrip("-") in line and f" {unit}" in line
    assert not (tmp_path / "tyre_sweep.csv").exists()


@pytest.mark.parametrize("field,value", [("inflation_pressure_front_bar", 190000.0),
                                         ("max_pressure_bar", 400000.0),
                                         ("free_radius_cm", 0.38)])
def test_implausible_thesis_unit_fields_are_rejected(field, value):
    from awdcli.config import load_vehicle

    from awdcli.config.schemas.vehicle import VehicleConfig
    from awdcli.config.validation import validate

    data = load_vehicle("defender110").model_dump(mode="python", exclude_computed_fields=True)
    validate(VehicleConfig, data, file="v.yaml")  # the library vehicle itself is plausible
    data["tyre"][field] = value
    with pytest.raises(InputError) as exc:
        validate(VehicleConfig, data, file="v.yaml")
    msg = str(exc.value)
    assert field in msg and ("bar" in msg if "bar" in field else "cm" in msg)


def test_slip_sinkage_delta_is_a_parameter(tmp_path):
    """eq. 3.48 at slip 1: z_s = (1 - eps_p) h_L / delta."""
    rows = {}
    for delta in ("0.25", "0.05"):
        res = CliRunner().invoke(app, ["tyre", "sweep", "--soil", "loam", "--slip", "1:1:1",
                                       "--slip-sinkage-delta", delta, "--format", "json",
                                       "--out", str(tmp_path / delta)])
        assert res.exit_code == 0, res.output
        rows[delta] = json.loads(res.stdout)[0]
    from awdcli.config import load_vehicle

    t = load_vehicle("defender110").tyre
    for delta, row in rows.items():
        expect = (1.0 - t.profile_factor) * t.profile_depth_m / float(delta)
        assert row["sinkage_slip_m"] == pytest.approx(expect, rel=1e-9)
    assert rows["0.05"]["rolling_resistance_external_N"] > rows["0.25"]["rolling_resistance_external_N"]
    bad = CliRunner().invoke(app, ["tyre", "sweep", "--soil", "loam", "--slip-sinkage-delta",
                                   "0", "--out", str(tmp_path / "x")])
    assert bad.exit_code == 2


def test_pascal_typed_for_bar_fails_in_a_real_process(tmp_path):
    import subprocess
    import sys

    proc = subprocess.run([sys.executable, "-m", "awdcli", "tyre", "sweep", "--soil", "loam",
                           "--pressure", "190000", "--out", str(tmp_path)],
                          capture_output=True, text=True, timeout=300)
    assert proc.returncode == 2
    assert proc.stderr.strip() == ("error: <command line>: pressure: 190000 is not a plausible "
                                   "value in bar: expected 0.2-10 bar (is it given in another "
                                   "unit?)")
    assert proc.stdout == "" and not any(tmp_path.iterdir())


@pytest.mark.parametrize("fields,needles", [
    # Wong's tables give kphi in kN/m^(n+2): 1528.43 for LLL dry sand (n = 1.1) is
    # 0.9643 N/cm^(n+2); typed as N/cm^(n+2) it is 10^(2n+1) = 1585 times too stiff
    (dict(n=1.1, kc_N_per_cm_n1=0.0, kphi_N_per_cm_n2=1528.43), ("N/cm^(n+2)", "kN/m^(n+2)", "0.9644")),
    # a clay (n = 0.13): 1555.95 kN/m^(n+2) typed as N/cm^(n+2) (18 times too stiff)
    (dict(n=0.13, kc_N_per_cm_n1=1.0, kphi_N_per_cm_n2=1555.95), ("N/cm^(n+2)", "kN/m^(n+2)")),
    # snow (n = 1.6): 196.72 kN/m^(n+2), below any fixed bound on the number itself
    (dict(n=1.6, kc_N_per_cm_n1=0.0, kphi_N_per_cm_n2=196.72), ("N/cm^(n+2)", "kN/m^(n+2)")),
    (dict(pressure_sinkage_law="reece", reece_k1_kPa=0.0, reece_k2_kN_per_m3=1.0e10), ("reece_k2_kN_per_m3", "kN/m^3")),
    (dict(pressure_sinkage_law="reece", reece_k1_kPa=2.0e6, reece_k2_kN_per_m3=1.0e4), ("reece_k1_kPa", "kPa")),
    (dict(pressure_sinkage_law="reece", reece_kc_prime=0.0, reece_kphi_prime=1.0e9), ("reece_kphi_prime", "kN/m^3")),
])
def test_literature_units_typed_in_the_wrong_field_are_rejected(tmp_path, fields, needles):
    base = dict(n=1.0, cohesion_N_per_cm2=0.1, friction_angle_deg=30.0, shear_modulus_cm=1.0)
    path = soil_yaml(tmp_path / "bad.yaml", **{**base, **fields})
    res = CliRunner().invoke(app, ["tyre", "sweep", "--soil", str(path), "--out",
                                   str(tmp_path / "o")])
    assert res.exit_code == 2
    line = res.stderr.strip()
    assert line.startswith("error: ") and line.count("\n") == 0
    for needle in needles:
        assert needle in line
    assert not (tmp_path / "o").exists()


@pytest.mark.parametrize("fields", [
    dict(n=1.1, kc_N_per_cm_n1=0.0, kphi_N_per_cm_n2=0.9643),       # LLL dry sand
    dict(n=0.13, kc_N_per_cm_n1=0.0, kphi_N_per_cm_n2=85.5),        # the same clay
    dict(n=1.6, kc_N_per_cm_n1=0.0, kphi_N_per_cm_n2=0.0124),       # snow (Wong)
    dict(pressure_sinkage_law="reece", reece_k1_kPa=2300.0, reece_k2_kN_per_m3=4.4e4),
])
def test_literature_soils_in_the_expected_units_are_accepted(tmp_path, fields):
    base = dict(n=1.0, cohesion_N_per_cm2=0.1, friction_angle_deg=30.0, shear_modulus_cm=1.0)
    load_soil(soil_yaml(tmp_path / "ok.yaml", **{**base, **fields}))


def test_small_lab_wheel_radius_is_accepted(tmp_path):
    """A lab / rover wheel of 8 cm radius runs; 1 cm (a value in dm or a typo) does not."""
    res = CliRunner().invoke(app, ["tyre", "sweep", "--soil", str(sand_file(tmp_path)),
                                   "--radius", "0.08", "--width", "0.05", "--load", "50",
                                   "--wong-reece", "--slip", "0.2:0.2:1", "--format", "json",
                                   "--out", str(tmp_path / "o")])
    assert res.exit_code == 0, res.output
    row = json.loads(res.stdout)[0]
    assert 0.0 < row["sinkage_m"] < 0.08
    bad = CliRunner().invoke(app, ["tyre", "sweep", "--soil", "loam", "--radius", "0.01",
                                   "--out", str(tmp_path / "x")])
    assert bad.exit_code == 2 and " m" in bad.stderr and "radius" in bad.stderr


def test_scientific_notation_in_a_soil_file_is_a_number(tmp_path):
    """YAML 1.1 reads 1.0e4 (no sign in the exponent) and 1e-1 as strings; the loader reads
    them as numbers, so the file gives the same wheel as one with plain decimals."""
    text = ("kind: soil\nname: {name}\ndensity_g_per_cm3: 1.6\nn: 1.1\n"
            "pressure_sinkage_law: reece\nreece_k1_kPa: 0\nreece_k2_kN_per_m3: {k2}\n"
            "cohesion_N_per_cm2: {c}\nfriction_angle_deg: 28\nshear_modulus_cm: 1.0\n")
    sci = tmp_path / "sci.yaml"
    sci.write_text(text.format(name="sci", k2="1.0e4", c="1e-1"))
    plain = tmp_path / "plain.yaml"
    plain.write_text(text.format(name="plain", k2="10000.0", c="0.1"))
    assert load_soil(sci).reece_k2_N_per_m3 == 1.0e7
    a = sweep(sci, "--wong-reece")[0]
    b = sweep(plain, "--wong-reece")[0]
    assert a["Fx_N"] == b["Fx_N"] and a["sinkage_m"] == b["sinkage_m"]
    # Reece sigma = k2 (z/b)^n b at kc' = 0: the sweep's sinkage carries the file's k2
    R, bw, W = WHEEL["R"], WHEEL["b"], WHEEL["W"]
    th1, _, _ = wong_reece_quadrature(reece_sigma(0.0, 1.0e7, 1.1, bw), R, bw, W, 0.2, 1000.0,
                                      math.radians(28.0), 0.01, 0.43, 0.32)
    assert a["sinkage_m"] == pytest.approx(R * (1.0 - math.cos(th1)), rel=1e-3)
