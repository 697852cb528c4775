"""Sampling designs, distributions and the evaluation of sampled results against closed forms:
Sobol' indices of the Ishigami function, percentiles and probabilities within sampling error,
copula correlation, unit conversion, paired rating robustness, kernel maps."""

import math

import numpy as np
import pandas as pd
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy import stats

from awdcli.config.schemas.sample import Distribution, SampleConfig
from awdcli.sample.analysis import (go_table, kernel_map, rank_correlations, robustness_table,
                                    sensitivity_table, sobol_indices, uncertainty_table)
from awdcli.sample.design import rows_per_cell, unit_points
from awdcli.sample.distributions import mean_std, quantile, to_field_unit
from test_sample_runners import ishigami, ishigami_indices

PI = math.pi


def _cfg(**kw) -> SampleConfig:
    return SampleConfig.model_validate(kw)


def _values(cfg: SampleConfig) -> np.ndarray:
    u = unit_points(cfg)
    return np.column_stack([quantile(d, u[:, j]) for j, d in enumerate(cfg.parameters.values())])


def test_ishigami_sobol_indices_match_the_closed_form():
    cfg = _cfg(design="saltelli", n=1024, seed=1,
               parameters={f"soil.x{i}": {"dist": "uniform", "low": -PI, "high": PI} for i in (1, 2, 3)})
    x = _values(cfg)
    assert x.shape == (1024 * 5, 3) == (rows_per_cell(cfg), 3)
    s = sobol_indices(ishigami(*x.T), list(cfg.parameters))
    s1, st_ = ishigami_indices()
    np.testing.assert_allclose(s["S1"], s1, atol=0.04)
    np.testing.assert_allclose(s["ST"], st_, atol=0.04)
    assert (s["S1_conf"] > 0).all() and (s["ST_conf"] < 0.15).all()


def test_ishigami_through_the_sensitivity_table_per_cell():
    cfg = _cfg(design="saltelli", n=1024, seed=2,
               parameters={f"soil.x{i}": {"dist": "uniform", "low": -PI, "high": PI} for i in (1, 2, 3)})
    x = _values(cfg)
    names = list(cfg.parameters)
    rows = len(x)
    data = pd.DataFrame(np.vstack([x, x]), columns=names)
    data["cell"] = ["a"] * rows + ["b"] * rows
    data["sample"] = np.tile(np.arange(rows), 2)
    data["status"] = "ok"
    y = ishigami(*x.T)
    data["y"] = np.concatenate([y, 2.0 * y + 5.0])  # an affine map keeps the indices
    data = data.sample(frac=1.0, random_state=0)  # row order is restored from the design row
    t = sensitivity_table(data, ["cell"], ["y"], names, saltelli=True)
    a = t[t.cell == "a"].set_index("parameter")
    b = t[t.cell == "b"].set_index("parameter")
    np.testing.assert_allclose(a["S1"], ishigami_indices()[0], atol=0.04)
    np.testing.assert_allclose(a["S1"], b["S1"], atol=1e-9)
    assert abs(a.loc["soil.x3", "rank_correlation"]) < 0.05  # x3 acts only through an even power


def _sum_cdf(y: float) -> float:
    """CDF of N(10, 2) + U(0, 6): E_B[Phi((y - B - 10) / 2)]."""
    b = np.linspace(0, 6, 4001)
    return float(np.trapezoid(stats.norm.cdf((y - b - 10) / 2), b) / 6)


def _sum_quantile(p: float) -> float:
    from scipy.optimize import brentq

    return brentq(lambda y: _sum_cdf(y) - p, -20, 50)


@pytest.mark.parametrize("design", ["lhs", "sobol"])
def test_percentiles_of_a_sum_within_sampling_error(design):
    n = 256
    cfg = _cfg(design=design, n=n, seed=4, parameters={
        "soil.a": {"dist": "normal", "mean": 10.0, "std": 2.0},
        "soil.b": {"dist": "uniform", "low": 0.0, "high": 6.0}})
    x = _values(cfg)
    data = pd.DataFrame({"sample": range(n), "status": "ok", "y": x[:, 0] + x[:, 1]})  # mean 13, var 4 + 3
    u = uncertainty_table(data, [], ["y"]).iloc[0]
    for p in (5, 50, 95):
        q = _sum_quantile(p / 100)
        density = (_sum_cdf(q + 1e-3) - _sum_cdf(q - 1e-3)) / 2e-3
        se = math.sqrt(p / 100 * (1 - p / 100) / n) / density  # of a sample quantile
        assert abs(u[f"p{p}"] - q) < 3 * se, (p, u[f"p{p}"], q, se)
    assert abs(u["mean"] - 13.0) < 3 * math.sqrt(7 / n)
    assert abs(u["std"] - math.sqrt(7)) < 0.15 * math.sqrt(7)
    assert u["n"] == n and u["n_failed"] == 0


def test_lognormal_cv_and_truncated_normal_bounds():
    d = Distribution.model_validate({"dist": "lognormal", "median": 18.0, "cv": 0.25})
    u = (np.arange(20000) + 0.5) / 20000
    v = quantile(d, u)
    assert abs(np.median(v) - 18.0) < 0.01
    assert abs(v.std() / v.mean() - 0.25) < 0.005
    m, s = mean_std(d)
    assert abs(v.mean() - m) < 0.01 and abs(s / m - 0.25) < 1e-12
    t = Distribution.model_validate({"dist": "truncnormal", "mean": 1.0, "std": 1.0, "low": 0.5})
    w = quantile(t, u)
    assert w.min() >= 0.5 and abs(w.mean() - mean_std(t)[0]) < 0.01


@settings(max_examples=30, deadline=None)
@given(st.floats(0.01, 0.99), st.floats(0.01, 0.99))
def test_quantiles_increase_with_probability(u1, u2):
    for spec in ({"dist": "normal", "mean": 2.0, "std": 0.3}, {"dist": "lognormal", "median": 6.0, "sigma_ln": 0.1},
                 {"dist": "uniform", "low": 20.0, "high": 30.0},
                 {"dist": "truncnormal", "mean": 2.3, "std": 0.5, "low": 0.0}):
        d = Distribution.model_validate(spec)
        a, b = quantile(d, np.array([min(u1, u2), max(u1, u2)]))
        assert a <= b


def test_copula_correlation_gives_the_rank_correlation_of_the_normal_scores():
    cfg = _cfg(design="lhs", n=2000, seed=5, parameters={
        "soil.a": {"dist": "lognormal", "median": 1.0, "cv": 0.5},
        "soil.b": {"dist": "uniform", "low": 0.0, "high": 1.0},
        "soil.c": {"dist": "normal", "mean": 0.0, "std": 1.0}},
        correlation=[{"between": ["soil.a", "soil.b"], "rho": 0.7}])
    x = _values(cfg)
    rho_ab = stats.spearmanr(x[:, 0], x[:, 1]).statistic
    assert abs(rho_ab - 6 / PI * math.asin(0.7 / 2)) < 0.04
    assert abs(stats.spearmanr(x[:, 0], x[:, 2]).statistic) < 0.06
    assert abs(np.median(x[:, 0]) - 1.0) < 0.05  # marginals unchanged


def test_field_units_from_names():
    from awdcli.config.units import field_unit

    assert field_unit("soil.cohesion_N_per_cm2") == "N/cm^2" and field_unit("vehicle.mass.gross_mass_kg") == "kg"
    assert field_unit("vehicle.tyre.inflation_pressure_front_bar") == "bar"
    assert field_unit("soil.damping_Ns_per_m") is None and field_unit("soil.kc_N_per_cm_n1") is None


def test_units_convert_to_the_unit_of_the_field_name():
    d = Distribution.model_validate({"dist": "normal", "mean": 23.0, "std": 3.5, "unit": "kPa"})
    np.testing.assert_allclose(to_field_unit(np.array([23.0]), d, "soil.cohesion_N_per_cm2"), [2.3])
    d = Distribution.model_validate({"dist": "uniform", "low": 0.4, "high": 0.5, "unit": "rad"})
    np.testing.assert_allclose(to_field_unit(np.array([PI / 8]), d, "soil.friction_angle_deg"), [22.5])
    with pytest.raises(ValueError, match="cannot convert kPa"):
        to_field_unit(np.array([1.0]), Distribution.model_validate(
            {"dist": "normal", "mean": 1.0, "std": 0.1, "unit": "kPa"}), "soil.friction_angle_deg")
    with pytest.raises(ValueError, match="not one awdcli converts"):
        to_field_unit(np.array([1.0]), Distribution.model_validate(
            {"dist": "normal", "mean": 1.0, "std": 0.1, "unit": "kPa"}), "soil.kc_N_per_cm_n1")


def test_go_probability_and_weight_scaled_criteria_by_hand():
    data = pd.DataFrame({"sample": range(6), "status": ["ok"] * 5 + ["failed: x"],
                         "weight_N": [1000.0] * 6, "pull_N": [250, 310, 400, 299, 301, 900],
                         "eff": [0.5, 0.2, 0.6, 0.7, 0.1, 0.9]})
    g = go_table(data, [], ["pull_N > 0.3 W", "eff >= 0.5"]).set_index("criterion")
    assert g.loc["pull_N > 0.3 W", "probability"] == pytest.approx(3 / 5)  # 310, 400, 301
    assert g.loc["eff >= 0.5", "probability"] == pytest.approx(3 / 5)
    assert g.loc["go", "probability"] == pytest.approx(1 / 5)  # only 400 / 0.6
    assert g.loc["go", "n_failed"] == 1 and g.loc["go", "n"] == 5
    assert g.loc["go", "stderr"] == pytest.approx(math.sqrt(0.2 * 0.8 / 5))
    # Wilson interval of 1 success in 5 (z = 1.96): 0.0362 .. 0.6245
    assert g.loc["go", "ci95_low"] == pytest.approx(0.0362, abs=1e-4)
    assert g.loc["go", "ci95_high"] == pytest.approx(0.6245, abs=1e-4)


def test_robustness_pairs_the_design_rows_of_each_group():
    rows = []
    ref = {0: 10.0, 1: 20.0, 2: 30.0, 3: 40.0}
    for soil, k in (("loam", 1.0), ("sand", 0.5)):
        for s, v in ref.items():
            rows.append({"soil": soil, "layout": "O-L-O", "sample": s, "status": "ok", "m": k * v})
            rows.append({"soil": soil, "layout": "FWD", "sample": s, "status": "ok",
                         "m": k * v * (1.1 if s in (0, 2) else 0.95)})
    data = pd.DataFrame(rows).sample(frac=1, random_state=1)
    t = robustness_table(data, ["soil", "layout"], [{"metric": "m", "reference": {"layout": "O-L-O"}}])
    fwd = t[t.layout == "FWD"].set_index("soil")
    assert list(fwd["p_beats"]) == [0.5, 0.5] and list(fwd["n"]) == [4, 4]
    assert fwd.loc["loam", "rating_p50_pct"] == pytest.approx(102.5)
    assert t[t.layout == "O-L-O"]["p_beats"].isna().all()
    lower = robustness_table(data, ["soil", "layout"],
                             [{"metric": "m", "reference": {"layout": "O-L-O"}, "better": "lower"}])
    assert list(lower[lower.layout == "FWD"]["p_beats"]) == [0.5, 0.5]


def test_rank_correlation_sign_and_kernel_map_of_a_step():
    rng = np.random.default_rng(0)
    x = rng.uniform(0, 1, (400, 2))
    z = (x[:, 0] > 0.5).astype(float)
    rho = rank_correlations(x, z)
    assert rho[0] > 0.8 and abs(rho[1]) < 0.15
    X, Y, Z = kernel_map(x[:, 0], x[:, 1], z)
    assert Z[:, X[0] < 0.3].max() < 0.2 and Z[:, X[0] > 0.7].min() > 0.8


@settings(max_examples=25, deadline=None)
@given(st.floats(-1e6, 0.0, allow_nan=False))
def test_any_non_positive_spread_or_median_is_rejected_with_its_field(v):
    from awdcli.config.validation import validate
    from awdcli.errors import InputError

    for spec, field in (({"dist": "normal", "mean": 1.0, "std": v}, "std"),
                        ({"dist": "truncnormal", "mean": 1.0, "std": v, "low": 0.0}, "std"),
                        ({"dist": "lognormal", "median": v, "cv": 0.1}, "median"),
                        ({"dist": "lognormal", "median": 1.0, "cv": v}, "cv")):
        with pytest.raises(InputError) as e:
            validate(SampleConfig, {"n": 4, "parameters": {"soil.n": spec}}, file="s.yaml", prefix="sample")
        assert e.value.field == f"sample.parameters.soil.n.{field}"


@pytest.mark.parametrize("doc, field, problem", [
    ({"design": "sobol", "n": 10}, "sample.n", "the sobol design needs a power-of-two sample count (e.g. 8 or 16), got 10"),
    ({"design": "saltelli", "n": 8, "correlation": [{"between": ["soil.n", "soil.c"], "rho": 0.5}]},
     "sample.correlation", "Sobol' indices (design saltelli) need independent parameters"),
    ({"n": 8, "correlation": [{"between": ["soil.n", "soil.x"], "rho": 0.5}]}, "sample.correlation",
     "entry 0: 'soil.x' is not a sampled parameter"),
    ({"n": 8, "go": ["max_drawbar_pull_N = 3"]}, "sample.go.0", "is not 'metric OP number'"),
    ({"n": 8, "parameters": {"soil.n": {"dist": "uniform", "low": 1.0, "high": 1.0}}}, "sample.parameters.soil.n",
     "high (1) must be > low (1)"),
    ({"n": 8, "parameters": {"soil.n": {"dist": "normal", "mean": 1.0, "std": 0.1, "low": 0.0}}},
     "sample.parameters.soil.n", "'low' is not a parameter of a normal distribution"),
])
def test_bad_designs_name_their_field(doc, field, problem):
    from awdcli.config.validation import validate
    from awdcli.errors import InputError

    full = {"parameters": {"soil.n": {"dist": "normal", "mean": 0.5, "std": 0.05},
                           "soil.c": {"dist": "uniform", "low": 1.0, "high": 2.0}}, **doc}
    with pytest.raises(InputError) as e:
        validate(SampleConfig, full, file="s.yaml", prefix="sample")
    assert e.value.field == field and problem in e.value.problem, e.value.one_line()
