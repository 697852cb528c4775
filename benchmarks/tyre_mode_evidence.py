"""Evidence for the soft-soil tyre mode (docs/soils.md): the vehicle with each option of
``vehicle.tyre.soft_soil_mode`` / ``curved_contact_correction``.

Reduced runs of the shipped studies: studies/thesis/soils.yaml and inflation_pressure.yaml
(O-O-O full throttle, 15 s), studies/thesis/layouts_traction.yaml (the seven layouts on
clay, loam and sand, drawbar pull test with the towing force growing at 2000 N/s) and
studies/validation/weight_distribution_soils.yaml (fig. 4.16) reduced to its loam row at the
baseline weight distribution, steady-state cornering at 40, 60 and 80 km/h (gear chosen per
speed, 5th at 60 and 80 km/h) and at 60 km/h in 3rd gear, and
studies/validation/lane_change_soils.yaml (fig. 4.19, 60 km/h in 4th gear) on loam.  Run::

    python benchmarks/tyre_mode_evidence.py OUT [--variants elastic,switch,switch_curved]
        [--studies soils,layouts_traction,inflation_pressure,steady_state_loam,
                   steady_state_loam_3rd,lane_change_loam]

and it prints one table per study and writes OUT/<variant>/<study>/summary.csv.  With the
variant ``elastic`` (no overrides) it also runs on a checkout without these options.
"""

from __future__ import annotations

import argparse
import copy
import subprocess
import sys
from pathlib import Path

import pandas as pd
import yaml

ROOT = Path(__file__).resolve().parents[1]

VARIANTS = {
    "elastic": {},
    "switch": {"vehicle.tyre.soft_soil_mode": "switch"},
    "switch_curved": {"vehicle.tyre.soft_soil_mode": "switch",
                      "vehicle.tyre.curved_contact_correction": True},
    "curved": {"vehicle.tyre.curved_contact_correction": True},
}

#: study -> (file, manoeuvre changes, matrix changes)
STUDIES = {
    "soils": ("studies/thesis/soils.yaml", {"duration_s": 15.0}, {}),
    "layouts_traction": ("studies/thesis/layouts_traction.yaml",
                         {"towing_force_rate_N_per_s": 2000.0, "duration_s": 15.0}, {}),
    "inflation_pressure": ("studies/thesis/inflation_pressure.yaml", {"duration_s": 15.0}, {}),
    "steady_state_loam": ("studies/validation/weight_distribution_soils.yaml",
                          {"speeds_kmh": [40.0, 60.0, 80.0]},
                          {"soil": ["loam"], "vehicle.mass.front_axle_load_kg": [1200],
                           "vehicle.mass.rear_axle_load_kg": [1750]}),
    "steady_state_loam_3rd": ("studies/validation/weight_distribution_soils.yaml",
                              {"speeds_kmh": [60.0], "gear": 3},
                              {"soil": ["loam"], "vehicle.mass.front_axle_load_kg": [1200],
                               "vehicle.mass.rear_axle_load_kg": [1750]}),
    "lane_change_loam": ("studies/validation/lane_change_soils.yaml", {}, {"soil": ["loam"]}),
}


def reduced(path: str, manoeuvre: dict, matrix: dict, overrides: dict, name: str) -> dict:
    doc = copy.deepcopy(yaml.safe_load((ROOT / path).read_text()))
    doc["name"] = name
    base = doc["base"]
    base["manoeuvre"] = {**base["manoeuvre"], **manoeuvre}
    base["overrides"] = {**base.get("overrides", {}), **overrides}
    doc["matrix"] = {**doc["matrix"], **matrix}
    doc.pop("figures", None)
    if matrix:  # the ratings may refer to cases left out
        doc.pop("ratings", None)
    return doc


def run(out: Path, variant: str, overrides: dict, jobs: int, studies: list[str]
        ) -> dict[str, pd.DataFrame]:
    tables = {}
    for study in studies:
        path, man, matrix = STUDIES[study]
        where = out / variant / study
        where.mkdir(parents=True, exist_ok=True)
        spec = where / "study.yaml"
        spec.write_text(yaml.safe_dump(reduced(path, man, matrix, overrides, f"{study}-{variant}")))
        subprocess.run([sys.executable, "-m", "awdcli", "run", str(spec), "--out", str(where),
                        "--jobs", str(jobs)], check=True)
        tables[study] = pd.read_csv(where / "summary.csv")
    return tables


def held_speeds(where: Path) -> str:
    """Target, final speed [km/h], gear and throttle at the end of each stage of each case:
    whether a speed-held manoeuvre holds its speed."""
    lines = []
    for ts in sorted(where.glob("cases/*/timeseries.parquet")):
        d = pd.read_parquet(ts)
        stages = d.groupby("stage") if "stage" in d.columns else [(0, d)]  # one stage only
        for _, g in stages:
            lines.append(f"{ts.parent.name}: target {g['target_speed_kmh'].iloc[0]:.0f} km/h, "
                         f"end {g['speed_kmh'].iloc[-1]:.1f} km/h (min {g['speed_kmh'].min():.1f}), "
                         f"gear {int(g['gear'].iloc[-1])}, throttle {g['throttle'].iloc[-1]:.2f}")
    return "\n".join(lines)


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("out", type=Path)
    ap.add_argument("--variants", default="elastic,switch,switch_curved")
    ap.add_argument("--studies", default=",".join(STUDIES))
    ap.add_argument("--jobs", type=int, default=1)
    args = ap.parse_args()
    show = ("soil", "layout", "vehicle.tyre.inflation_pressure_front_bar", "time_to_50kmh_s",
            "max_speed_kmh", "max_drawbar_pull_N", "max_tractive_efficiency", "motion_efficiency",
            "yaw_rate_gain_40kmh_1ps", "yaw_rate_gain_60kmh_1ps", "yaw_rate_gain_80kmh_1ps",
            "peak_lateral_acceleration_mps2")
    for v in args.variants.split(","):
        tables = run(args.out, v, VARIANTS[v], args.jobs, args.studies.split(","))
        print(f"## {v}")
        for name, t in tables.items():
            print(f"### {name}")
            print(t[[c for c in show if c in t.columns]].to_string(index=False))
            if name.startswith(("steady_state", "lane_change")):
                print(held_speeds(args.out / v / name))


if __name__ == "__main__":
    main()
