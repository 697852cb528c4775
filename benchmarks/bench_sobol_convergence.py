"""Accuracy of the Saltelli estimators against closed forms, by base count (issue 16).

For the Ishigami function (three uniform parameters on [-pi, pi]) and the linear response
``Y = 2 c + phi`` of the sampled-study tests (c ~ N(2.3, 0.5) truncated at 0, phi ~ N(25, 1.5)),
prints the largest absolute error of S1 and ST over several seeds for each base count.

Measured (numpy/SALib 1.6): Ishigami, 5 seeds: 0.106 (N = 256), 0.105 (512), 0.022 (1024),
0.007 (2048); linear, 8 seeds: 1.005 (N = 8), 0.316 (16), 0.218 (32), 0.055 (64).

Usage::

    python benchmarks/bench_sobol_convergence.py
"""

from __future__ import annotations

import math

import numpy as np

from awdcli.config.schemas.sample import SampleConfig
from awdcli.sample.analysis import sobol_indices
from awdcli.sample.design import unit_points
from awdcli.sample.distributions import quantile


def _values(cfg: SampleConfig) -> np.ndarray:
    u = unit_points(cfg)
    return np.column_stack([quantile(d, u[:, j]) for j, d in enumerate(cfg.parameters.values())])


def ishigami_errors(n: int, seeds: int = 5) -> list[float]:
    a, b, pi = 7.0, 0.1, math.pi
    v1, v2, v13 = 0.5 * (1 + b * pi**4 / 5) ** 2, a**2 / 8, 8 * b**2 * pi**8 / 225
    v = v1 + v2 + v13
    s1, st = np.array([v1, v2, 0.0]) / v, np.array([v1 + v13, v2, v13]) / v
    out = []
    for seed in range(seeds):
        cfg = SampleConfig.model_validate({"design": "saltelli", "n": n, "seed": seed, "parameters": {
            f"p.x{i}": {"dist": "uniform", "low": -pi, "high": pi} for i in (1, 2, 3)}})
        x = _values(cfg)
        y = np.sin(x[:, 0]) + a * np.sin(x[:, 1]) ** 2 + b * x[:, 2] ** 4 * np.sin(x[:, 0])
        s = sobol_indices(y, list(cfg.parameters))
        out.append(float(max(np.abs(s["S1"] - s1).max(), np.abs(s["ST"] - st).max())))
    return out


def linear_errors(n: int, seeds: int = 8) -> list[float]:
    exact = np.array([1.0, 2.25]) / 3.25
    out = []
    for seed in range(seeds):
        cfg = SampleConfig.model_validate({"design": "saltelli", "n": n, "seed": seed, "parameters": {
            "soil.c": {"dist": "truncnormal", "mean": 2.3, "std": 0.5, "low": 0.0},
            "soil.phi": {"dist": "normal", "mean": 25.0, "std": 1.5}}})
        x = _values(cfg)
        s = sobol_indices(2 * x[:, 0] + x[:, 1], list(cfg.parameters))
        out.append(float(max(np.abs(s["S1"] - exact).max(), np.abs(s["ST"] - exact).max())))
    return out


if __name__ == "__main__":
    for n in (256, 512, 1024, 2048):
        print(f"ishigami N={n:5d}: largest error {max(ishigami_errors(n)):.3f}")
    for n in (8, 16, 32, 64):
        print(f"linear   N={n:5d}: largest error {max(linear_errors(n)):.3f}")
