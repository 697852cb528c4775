"""Case runners with known analytic responses for the sampled-study tests (a harness standing
in for the simulator), and checks of the harness itself.

``linear_run_case`` returns a constant "speed" equal to
``Y = 2 c + phi (+ 0.5 + (phi - 25) / 1.5 for the layout O-O-O)`` with ``c`` the soil
cohesion [N/cm^2] and ``phi`` the friction angle [deg] of the case, so that the metric
``max_speed_kmh`` is ``Y`` exactly.  It appends the case id to the file named by
``AWDCLI_TEST_CALLS`` and sleeps ``AWDCLI_TEST_SLEEP`` seconds for the case whose id ends with
``AWDCLI_TEST_SLEEP_CASE`` (to be killed mid-run).
"""

from __future__ import annotations

import math
import os
import time

import numpy as np
import pandas as pd

ISHIGAMI_A, ISHIGAMI_B = 7.0, 0.1


def ishigami(x1, x2, x3, a: float = ISHIGAMI_A, b: float = ISHIGAMI_B):
    """The Ishigami function ``sin x1 + a sin^2 x2 + b x3^4 sin x1`` (x in [-pi, pi])."""
    return np.sin(x1) + a * np.sin(x2) ** 2 + b * x3**4 * np.sin(x1)


def ishigami_indices(a: float = ISHIGAMI_A, b: float = ISHIGAMI_B) -> tuple[list[float], list[float]]:
    """Analytic first-order and total Sobol' indices of the Ishigami function."""
    pi = math.pi
    v1 = 0.5 * (1 + b * pi**4 / 5) ** 2
    v2 = a**2 / 8
    v13 = 8 * b**2 * pi**8 / 225
    v = v1 + v2 + v13
    return [v1 / v, v2 / v, 0.0], [(v1 + v13) / v, v2 / v, v13 / v]


def linear_response(c: float, phi: float, layout: str) -> float:
    y = 2.0 * c + phi
    if layout == "O-O-O":
        y += 0.5 + (phi - 25.0) / 1.5
    return y


def _series(y: float) -> pd.DataFrame:
    return pd.DataFrame({"time_s": [0.0, 1.0], "speed_kmh": [y, y], "ax_mps2": [0.0, 0.0]})


def linear_run_case(case):
    from awdcli.config.schemas.layout import layout_code

    calls = os.environ.get("AWDCLI_TEST_CALLS")
    if calls:
        with open(calls, "a", encoding="utf-8") as fh:
            fh.write(f"{case.name}\n")
    sleepy = os.environ.get("AWDCLI_TEST_SLEEP_CASE")
    if sleepy and case.name.endswith(sleepy):
        time.sleep(float(os.environ.get("AWDCLI_TEST_SLEEP", "60")))
    y = linear_response(case.soil.cohesion_N_per_cm2, case.soil.friction_angle_deg, layout_code(case.layout))
    return _series(y)


def test_ishigami_indices_add_up():
    s1, st = ishigami_indices()
    # the only interaction (x1, x3) is all of x3's total index and x1's total minus first order
    assert abs(sum(s1) + st[2] - 1.0) < 1e-12
    assert abs((st[0] - s1[0]) - st[2]) < 1e-12 and st[1] == s1[1] and s1[2] == 0.0


def test_linear_runner_returns_the_response():
    class Soil:
        cohesion_N_per_cm2 = 2.0
        friction_angle_deg = 27.0

    from awdcli.config import parse_layout_code
    from awdcli.config.schemas.layout import LayoutConfig

    class Case:
        name = "x"
        soil = Soil()
        layout = LayoutConfig.model_validate(parse_layout_code("O-O-O"))

    ch = linear_run_case(Case())
    assert ch["speed_kmh"].tolist() == [2 * 2.0 + 27.0 + 0.5 + 2.0 / 1.5] * 2
