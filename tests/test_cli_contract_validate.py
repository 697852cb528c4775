"""Error contract of validate/list/show: hand-written and generated bad files (CliRunner and a real process)."""

import copy
import json
import subprocess
import sys
from pathlib import Path

import pytest
import yaml
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from typer.testing import CliRunner

from awdcli.cli.app import app


@pytest.fixture(autouse=True)
def _repository_library(monkeypatch):
    """These tests use the library shipped in the repository."""
    monkeypatch.delenv("AWDCLI_LIBRARY", raising=False)

ROOT = Path(__file__).resolve().parent.parent
runner = CliRunner()
LIBRARY = sorted(str(p) for d in ("vehicles", "soils", "fluids", "devices") for p in (ROOT / d).glob("*.yaml"))


def run(*args):
    return runner.invoke(app, list(args))


def assert_contract(result, file_name=None):
    """exit 2, exactly one `error: FILE: ...` line on stderr, no traceback."""
    assert result.exit_code == 2, (result.stdout, result.stderr)
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1, result.stderr
    assert lines[0].startswith("error: ")
    if file_name:
        assert file_name in lines[0]
    assert "Traceback" not in result.stderr + result.stdout


def test_validate_every_shipped_file():
    r = run("validate", *LIBRARY)
    assert r.exit_code == 0, r.stderr
    assert r.stdout.splitlines() == [f"ok {p}" for p in LIBRARY]
    assert len(LIBRARY) == 1 + 3 + 7 + 3


def write(tmp_path, name, text):
    p = tmp_path / name
    p.write_text(text)
    return p


CASES = {
    "missing.yaml": None,
    "syntax.yaml": "kind: soil\nname: x\n  bad: [1\n",
    "syntax.toml": 'kind = "soil"\nname = \n',
    "unknown_key.yaml": "kind: soil\nbase: clay\ncolour: brown\n",
    "wrong_type.yaml": "kind: soil\nbase: clay\nn: soft\n",
    "missing_field.yaml": "kind: fluid\nname: f\nslope_m: -0.3\n",
    "nonfinite.yaml": "kind: soil\nbase: clay\nkc_N_per_cm_n1: .inf\n",
    "negative_mass.yaml": "kind: vehicle\nbase: defender110\noverrides: {mass.rear_axle_load_kg: -5}\n",
    "zero_pressure.yaml": "kind: vehicle\nbase: defender110\ntyre: {inflation_pressure_rear_bar: 0}\n",
    "bad_layout.yaml": "kind: case\nvehicle: defender110\nsoil: clay\nlayout: O-Z-O\n",
    "unknown_name.yaml": "kind: case\nvehicle: defender110\nsoil: swamp\n",
    "circular.yaml": "kind: soil\nbase: circular.yaml\n",
    "bad_override.yaml": "kind: case\nvehicle: defender110\nsoil: clay\noverrides: {vehicle.tyre.nope: 1}\n",
    "steer.yaml": "kind: case\nvehicle: defender110\nsoil: clay\nmanoeuvre: {type: step_steer, steer_deg: 45}\n",
    "no_kind.yaml": "name: x\n",
    "list.yaml": "- 1\n- 2\n",
    "empty.yaml": "",
    "dup.yaml": "kind: soil\nbase: clay\nn: 0.2\nn: 0.3\n",
    "bad.ext": "kind: soil\n",
}


@pytest.mark.parametrize("name", sorted(CASES))
def test_bad_files_follow_the_contract(tmp_path, name):
    path = tmp_path / name if CASES[name] is None else write(tmp_path, name, CASES[name])
    r = run("validate", str(path))
    assert_contract(r, name)


def test_field_paths_in_messages(tmp_path):
    r = run("validate", str(write(tmp_path, "z.yaml", CASES["zero_pressure.yaml"])))
    assert "tyre.inflation_pressure_rear_bar: Input should be greater than 0, got 0" in r.stderr
    r = run("validate", str(write(tmp_path, "s.yaml", CASES["syntax.yaml"])))
    assert "line 3" in r.stderr
    r = run("validate", str(write(tmp_path, "o.yaml", CASES["bad_override.yaml"])))
    assert "vehicle.tyre.nope: unknown field" in r.stderr


def test_validate_mixed_reports_each_bad_file(tmp_path):
    bad1 = write(tmp_path, "b1.yaml", CASES["unknown_key.yaml"])
    bad2 = write(tmp_path, "b2.yaml", CASES["nonfinite.yaml"])
    r = run("validate", LIBRARY[0], str(bad1), str(bad2))
    assert r.exit_code == 2
    assert r.stdout.strip() == f"ok {LIBRARY[0]}"
    errs = r.stderr.strip().splitlines()
    assert len(errs) == 2 and "b1.yaml" in errs[0] and "b2.yaml" in errs[1]


def test_list_and_show():
    r = run("list", "soils")
    assert r.exit_code == 0 and r.stdout.split() == ["clay", "loam", "sand"]
    r = run("list", "fluids", "--format", "json")
    names = [e["name"] for e in json.loads(r.stdout)]
    assert set(names) == {"A", "B", "C", "D", "lsd1", "lsd2", "vc"}
    r = run("list", "layouts")
    assert "O-O-O@30:70" in r.stdout.split() and "L-L-L" in r.stdout.split()
    r = run("list", "manoeuvres", "--format", "json")
    assert {e["name"] for e in json.loads(r.stdout)} >= {"acceleration", "drawbar_pull", "custom"}
    r = run("list", "planets")
    assert r.exit_code == 2


def test_show_vehicle_si_values():
    r = run("show", "vehicle", "defender110", "--format", "json")
    assert r.exit_code == 0, r.stderr
    v = json.loads(r.stdout)
    assert v["mass"]["sprung_mass_kg"] == pytest.approx(2519.93)
    assert v["dimensions"]["wheelbase_m"] == 2.794
    assert v["dimensions"]["track_front_m"] == v["dimensions"]["track_rear_m"] == 1.486
    assert v["tyre"]["free_radius_m"] == pytest.approx(0.38)
    assert v["suspension"]["front"]["spring_rate_N_per_m"] == 39431
    assert v["suspension"]["rear"]["spring_rate_N_per_m"] == 57816
    assert v["gearbox"]["ratios"] == [3.321, 2.132, 1.397, 1.0, 0.77]
    assert v["shafts"]["axle_RR"]["stiffness_Nm_per_rad"] == 7200
    assert any("sprung mass derived" in n for n in v["notes"])
    y = run("show", "vehicle", "defender110")
    assert y.exit_code == 0
    data = yaml.safe_load(y.stdout)
    assert data["tyre"]["inflation_pressure_front_Pa"] == pytest.approx(1.9e5)
    assert data["suspension"]["front"]["roll_centre_height_m"] == 0.39442  # conversion noise tidied
    assert "gearbox:\n  model: R380\n  ratios: [3.321, 2.132, 1.397, 1.0, 0.77]" in y.stdout


def test_show_other_kinds():
    s = json.loads(run("show", "soil", "loam", "--format", "json").stdout)
    assert s["kc_SI"] == pytest.approx(18000.0)
    lay = json.loads(run("show", "layout", "O-O-O@30:70", "--format", "json").stdout)
    assert lay["centre"] == {"type": "planetary", "split_front": 0.3, "device": None, "fluid": None}
    m = json.loads(run("show", "manoeuvre", "drawbar_pull", "--format", "json").stdout)
    assert m["speed_kmh"] == 15.0 and m["speed_mps"] == pytest.approx(15 / 3.6)
    d = json.loads(run("show", "device", "vc", "--format", "json").stdout)
    assert d["gap_per_surface_m"] == pytest.approx(0.0001905)
    assert_contract(run("show", "soil", "swamp"))
    assert_contract(run("show", "layout", "Q-Q-Q"))
    assert_contract(run("show", "manoeuvre", "moonwalk"))


# --- generated bad files -------------------------------------------------------------------

LIB_FILES = {name: yaml.safe_load((ROOT / name).read_text())
             for name in ("soils/clay.yaml", "soils/sand.yaml", "fluids/lsd2.yaml", "fluids/A.yaml")}
def _optional_fields():
    from awdcli.config.schemas.fluid import FluidConfig
    from awdcli.config.schemas.soil import SoilConfig

    # fields with a default (a literature soil needs no AS2TM-only coefficients, a Reece soil
    # no kc/kphi): deleting one leaves a valid file
    return tuple(k for m in (SoilConfig, FluidConfig) for k, f in m.model_fields.items()
                 if not f.is_required())


OPTIONAL = _optional_fields()


def _numeric(data):
    return [k for k, v in data.items() if isinstance(v, (int, float)) and not isinstance(v, bool)]


@st.composite
def bad_library_file(draw):
    """A valid soil or fluid file with one change that must make it invalid."""
    data = copy.deepcopy(LIB_FILES[draw(st.sampled_from(sorted(LIB_FILES)))])
    numeric = _numeric(data)
    how = draw(st.sampled_from(["negative", "nonfinite", "container", "unknown", "delete", "text"]))
    if how == "negative":
        # every numeric field of a soil or fluid is > 0 or >= 0, except the slope m (in (-1, 0])
        # and the reference temperature (above absolute zero, -273.15 C)
        key = draw(st.sampled_from(numeric))
        size = draw(st.floats(min_value=1e-6, max_value=1e6))
        data[key] = {"slope_m": 1.0 + size, "reference_temperature_C": -273.15 - size}.get(key, -size)
    elif how == "nonfinite":
        data[draw(st.sampled_from(numeric))] = draw(st.sampled_from([float("nan"), float("inf"), float("-inf")]))
    elif how == "container":
        data[draw(st.sampled_from([k for k in data if k != "notes"]))] = draw(st.sampled_from([[1, 2], {"a": 1}]))
    elif how == "unknown":
        key = draw(st.text(alphabet="abcdefghijklmnopqrstuvwxyz_", min_size=3, max_size=12))
        if key in data:
            key += "_x"
        data[key] = draw(st.integers())
    elif how == "delete":
        del data[draw(st.sampled_from([k for k in data if k not in OPTIONAL]))]
    else:
        data[draw(st.sampled_from(numeric))] = draw(st.sampled_from(["soft", "", "1,5", "ten"]))
    return data


@settings(max_examples=50, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(data=bad_library_file(), fmt=st.sampled_from([".yaml", ".toml"]))
def test_generated_bad_library_files(tmp_path, data, fmt):
    import tomli_w

    path = tmp_path / f"gen{fmt}"
    if fmt == ".toml":
        path.write_text(tomli_w.dumps(data))
    else:
        path.write_text(yaml.safe_dump(data))
    r = run("validate", str(path))
    assert_contract(r, path.name)


@settings(max_examples=25, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(cut=st.integers(min_value=1, max_value=200), junk=st.sampled_from([": [", "\t- {", "'", "]: :", "x: *anchor"]))
def test_generated_syntax_errors(tmp_path, cut, junk):
    text = (ROOT / "soils" / "clay.yaml").read_text()
    lines = text.splitlines()
    i = cut % len(lines)
    path = tmp_path / "broken.yaml"
    path.write_text("\n".join(lines[:i] + [lines[i] + junk] + lines[i + 1:]) + "\n")
    r = run("validate", str(path))
    if r.exit_code == 0:  # junk inside a comment or a string leaves a valid file
        assert r.stdout.strip() == f"ok {path}"
    else:
        assert_contract(r, "broken.yaml")


def test_real_subprocess(tmp_path):
    bad = write(tmp_path, "neg.yaml", CASES["negative_mass.yaml"])
    p = subprocess.run([sys.executable, "-m", "awdcli", "validate", str(bad)], capture_output=True, text=True, timeout=120)
    assert p.returncode == 2
    assert p.stderr.strip() == f"error: {bad}: mass.rear_axle_load_kg: Input should be greater than 0, got -5"
    assert p.stdout == ""
    p = subprocess.run([sys.executable, "-m", "awdcli", "show", "soil", "sand", "--format", "json"],
                       capture_output=True, text=True, timeout=120)
    assert p.returncode == 0 and json.loads(p.stdout)["kphi_N_per_cm_n2"] == 23.0
    p = subprocess.run([sys.executable, "-m", "awdcli", "--version"], capture_output=True, text=True, timeout=120)
    assert p.returncode == 0 and p.stdout.startswith("awdcli ")


def _leaves(d, pre=""):
    for k, v in d.items():
        if isinstance(v, dict):
            yield from _leaves(v, f"{pre}{k}.")
        else:
            yield f"{pre}{k}"


VEHICLE_PATHS = sorted(_leaves(yaml.safe_load((ROOT / "vehicles" / "defender110.yaml").read_text())))
ANY_VALUE = (st.none() | st.booleans() | st.integers(-10**6, 10**6) | st.floats() | st.text(max_size=5)
             | st.lists(st.floats(allow_nan=False, allow_infinity=False), max_size=4))


@settings(max_examples=30, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(overrides=st.dictionaries(st.sampled_from(VEHICLE_PATHS).map(lambda p: "vehicle." + p), ANY_VALUE,
                                 min_size=1, max_size=3))
def test_generated_overrides_never_crash(tmp_path, overrides):
    """Any override value either validates (exit 0) or follows the error contract (exit 2)."""
    path = tmp_path / "case.toml" if len(overrides) % 2 else tmp_path / "case.yaml"
    data = {"kind": "case", "vehicle": "defender110", "soil": "clay", "layout": "O-SC-O", "overrides": overrides}
    if path.suffix == ".toml":
        import tomli_w

        if any(v is None for v in overrides.values()):
            return  # TOML has no null
        path.write_text(tomli_w.dumps(data))
    else:
        path.write_text(yaml.safe_dump(data))
    r = run("validate", str(path))
    if r.exit_code == 0:
        assert r.stdout.strip() == f"ok {path}"
    else:
        assert_contract(r, path.name)


def test_show_case_file(tmp_path):
    path = write(tmp_path, "c.yaml", "kind: case\nvehicle: defender110\nsoil: sand\nlayout: O-VC-O\nfluid: C\n")
    r = run("show", "case", str(path), "--format", "json")
    assert r.exit_code == 0, r.stderr
    c = json.loads(r.stdout)
    assert c["layout"]["code"] == "O-VC-O"
    assert c["devices"]["centre"]["n_shear_surfaces"] == 54
    assert c["fluids"]["centre"]["nominal_viscosity_m2_per_s"] == 0.01
    assert c["soil"]["kphi_N_per_cm_n2"] == 23.0


def _command_paths():
    """Every leaf command of the root app as its word list (``["tyre", "sweep"]``)."""
    import typer.main

    def walk(cmd, words):
        if hasattr(cmd, "commands"):  # a group (typer may run on its own copy of click)
            for name, sub in cmd.commands.items():
                yield from walk(sub, words + [name])
        else:
            yield words

    return list(walk(typer.main.get_command(app), []))


def test_every_command_has_help_with_an_example():
    paths = _command_paths()
    assert {"validate", "list", "show", "fit-rheology", "fit-soil"} <= {p[0] for p in paths}
    root = run("--help")
    assert root.exit_code == 0 and "Example: awdcli " in root.stdout
    for words in paths:
        r = run(*words, "--help")
        assert r.exit_code == 0, (words, r.stderr)
        assert "Example: awdcli " + " ".join(words) in " ".join(r.stdout.split()), words
