"""Figures fit for a report: rating charts at 200 dpi with readable labels and a vector option,
integer gear ticks, one legend entry per case in force-slip charts, the rig figure's axes, the
tyre sweep title naming the contact mode used, the rig summary's peak wording."""

import re

import numpy as np
import pandas as pd
import pytest
from PIL import Image
from typer.testing import CliRunner

from awdcli.cli.app import app
from awdcli.cli.rig import peak_reached, pressure_axis_is_log, rig_figure
from awdcli.cli.tyre import contact_modes
from awdcli.errors import InputError
from awdcli.metrics import MetricContext
from awdcli.outputs import save_figure
from awdcli.sim.rig import RIG_COLUMNS
from awdcli.study.engine import run_study
from awdcli.study.executors import SerialExecutor
from awdcli.study.figures import _curve_figure, _time_history_figure, rating_chart
from awdcli.study.load import prepare_study_file

from test_study_engine import RUNNER
from test_study_runners import synthetic_drawbar, synthetic_ramp_steer

LAYOUTS = ["O-O-O", "O-L-O", "O-VC-O", "O-SS-O", "O-SC-O", "FWD", "RWD"]


def _ratings(groups=("clay", "sand")):
    rows, summary = [], []
    for soil in groups:
        for i, lay in enumerate(LAYOUTS):
            cid = f"{soil}_{lay}"
            rows.append({"soil": soil, "case_id": cid, "metric": "max_drawbar_pull_N", "value": 5000.0 + 300 * i,
                         "reference_case_id": f"{soil}_O-L-O", "reference_value": 5300.0,
                         "rating_pct": 100 * (5000.0 + 300 * i) / 5300.0})
            summary.append({"case_id": cid, "soil": soil, "layout": lay})
    return pd.DataFrame(rows), pd.DataFrame(summary)


def test_rating_chart_png_at_200_dpi_with_readable_labels(tmp_path):
    ratings, summary = _ratings()
    fig = rating_chart(ratings, "max_drawbar_pull_N", ["soil"], ["layout"], summary)
    ax = fig.axes[0]
    assert len(ax.texts) == 14 and min(t.get_fontsize() for t in ax.texts) >= 10
    assert min(t.get_fontsize() for t in ax.get_legend().get_texts()) >= 10
    png = save_figure(fig, tmp_path / "r.png")
    img = Image.open(png)
    assert img.info["dpi"][0] == pytest.approx(200, abs=1)
    assert img.size[0] >= 1600  # 8 in wide or more: the % labels stay legible when printed


def test_rating_chart_of_one_group_names_the_bars_on_the_axis():
    ratings, summary = _ratings(groups=("clay",))
    fig = rating_chart(ratings, "max_drawbar_pull_N", [], ["layout"], summary)
    ax = fig.axes[0]
    assert [t.get_text() for t in ax.get_xticklabels()] == LAYOUTS
    assert ax.get_legend() is None


STUDY = """\
kind: study
name: toy
base: {{vehicle: defender110, soil: clay, layout: O-L-O, manoeuvre: {{type: drawbar_pull}}}}
matrix:
  layout: [O-O-O, O-L-O]
figures: [ratings]
output: {{figure_format: {fmt}}}
"""


@pytest.mark.parametrize("fmt, magic", [("svg", b"<?xml"), ("pdf", b"%PDF")])
def test_study_figure_format_svg_or_pdf(tmp_path, monkeypatch, fmt, magic):
    monkeypatch.setenv("AWDCLI_TEST_SLEEP", "0")
    p = tmp_path / "study.yaml"
    p.write_text(STUDY.format(fmt=fmt))
    res = run_study(prepare_study_file(p, runner=RUNNER), tmp_path / "out", SerialExecutor(), progress=False)
    assert res.figures and all(f.suffix == f".{fmt}" for f in res.figures)
    assert not list((tmp_path / "out" / "figures").glob("*.png"))
    assert all(f.read_bytes().startswith(magic) for f in res.figures)


def test_unknown_figure_format_is_an_input_error(tmp_path):
    p = tmp_path / "study.yaml"
    p.write_text(STUDY.format(fmt="jpeg"))
    with pytest.raises(InputError, match="output.figure_format"):
        prepare_study_file(p, runner=RUNNER)


def test_time_history_gear_axis_has_integer_ticks():
    t = np.linspace(0, 30, 301)
    ch = pd.DataFrame({"time_s": t, "speed_kmh": 2 * t, "gear": np.digitize(t, [8, 17, 25]) + 1.0})
    cases = pd.DataFrame({"case_id": ["a", "b"], "soil": ["clay", "loam"]})
    fig, n = _time_history_figure(["speed_kmh", "gear"], cases, lambda cid, cols=None: ch, ["soil"], {})
    assert n == 2
    gear_ax = fig.axes[1]
    lo, hi = gear_ax.get_ylim()
    ticks = [v for v in gear_ax.get_yticks() if lo <= v <= hi]
    assert ticks == [1.0, 2.0, 3.0, 4.0]
    assert all(line.get_drawstyle() == "steps-post" for line in gear_ax.lines)
    assert all(line.get_drawstyle() == "default" for line in fig.axes[0].lines)  # speed: continuous


def test_force_slip_legend_has_one_entry_per_case_and_the_line_styles():
    cases = pd.DataFrame({"case_id": LAYOUTS, "layout": LAYOUTS})
    fig, n = _curve_figure("force_slip", cases, lambda cid: synthetic_drawbar(4000.0 + 100 * LAYOUTS.index(cid), 15.0),
                           {c: MetricContext() for c in LAYOUTS}, ["layout"], {})
    assert n == 7
    labels = [t.get_text() for t in fig.axes[0].get_legend().get_texts()]
    assert labels == [*LAYOUTS, "front axle (solid)", "rear axle (dashed)"]


def _with_settle_phase(ch: pd.DataFrame, n_settle: int = 100) -> pd.DataFrame:
    """A drawbar history whose first samples are the settle phase: no towing force, the
    vehicle held back (negative drawbar pull, so a negative efficiency)."""
    ch = ch.copy()
    tow = np.r_[np.zeros(n_settle), np.linspace(500.0, 8000.0, len(ch) - n_settle)]
    ch["towing_force_N"] = tow
    for w in ("FL", "FR", "RL", "RR"):
        ch.loc[: n_settle - 1, f"Fx_{w}_N"] = -500.0
    return ch


def test_tractive_efficiency_chart_shows_the_test_phase_only():
    ch = _with_settle_phase(synthetic_drawbar(4000.0, 15.0))
    cases = pd.DataFrame({"case_id": ["O-L-O"], "layout": ["O-L-O"]})
    fig, n = _curve_figure("tractive_efficiency", cases, lambda cid: ch, {"O-L-O": MetricContext()}, ["layout"], {})
    assert n == 1
    ax = fig.axes[0]
    eff = next(line for line in ax.lines if line.get_label() == "O-L-O: tractive efficiency")
    assert len(eff.get_xdata()) == int((ch["towing_force_N"] > 0).sum())
    y = np.concatenate([np.asarray(line.get_ydata(), float) for line in ax.lines])
    assert np.nanmin(y) >= 0.0 and ax.get_ylim()[0] > -0.2  # the settle phase is not drawn


def test_coinciding_drawbar_pull_curves_differ_in_style():
    # O-L-O and O-SS-O give the same curve: the later one must not hide the earlier one
    cases = pd.DataFrame({"case_id": LAYOUTS, "layout": LAYOUTS})
    fig, n = _curve_figure("drawbar_pull_slip", cases, lambda cid: synthetic_drawbar(4000.0, 15.0),
                           {c: MetricContext() for c in LAYOUTS}, ["layout"], {})
    assert n == 7
    styles = {line.get_label(): (line.get_linestyle(), line.get_linewidth()) for line in fig.axes[0].lines
              if line.get_label() in LAYOUTS}
    assert styles["O-L-O"][0] != styles["O-SS-O"][0]
    assert styles["O-L-O"][1] > styles["O-SS-O"][1]  # the earlier, wider line shows around the later


def test_handling_diagram_legend_is_beside_the_axes():
    cases = pd.DataFrame({"case_id": LAYOUTS, "layout": LAYOUTS})
    fig, n = _curve_figure("handling_diagram", cases,
                           lambda cid: synthetic_ramp_steer(0.5 * LAYOUTS.index(cid), 40.0),
                           {c: MetricContext(wheelbase_m=2.794) for c in LAYOUTS}, ["layout"], {})
    assert n == 7
    fig.canvas.draw()
    ax = fig.axes[0]
    assert ax.get_legend().get_window_extent().x0 >= ax.get_window_extent().x1  # covers no curve


def _rig_table(pressure_bar, mode):
    t = np.linspace(0, 45, len(pressure_bar))
    data = {c: np.zeros_like(t) for c in RIG_COLUMNS}
    data.update(time_s=t, speed_diff_rpm=np.minimum(10 * t, 100), torque_Nm=np.minimum(t, 17.5),
                core_temp_C=26 + t, housing_temp_C=26 + 0.1 * t, pressure_Pa=np.asarray(pressure_bar) * 1e5,
                air_volume_fraction=np.full_like(t, 0.14), tab_twist_rad=1e-5 * t, mode=np.asarray(mode, float))
    return pd.DataFrame(data)


def test_rig_figure_bulk_pressure_near_one_bar_linear_and_mode_on_its_own_axis():
    n = 91
    fig = rig_figure(_rig_table(np.linspace(1.02, 1.26, n), np.zeros(n)), "rig")
    pressure_ax = next(a for a in fig.axes if a.get_ylabel().startswith("bulk pressure"))
    assert pressure_ax.get_yscale() == "linear"
    twist_ax = next(a for a in fig.axes if a.get_ylabel().startswith("tab twist"))
    mode_ax = next(a for a in fig.axes if a.get_ylabel() == "mode")
    assert mode_ax is not twist_ax
    assert [t.get_text() for t in mode_ax.get_yticklabels()] == ["shear", "hump"]
    hump = rig_figure(_rig_table(np.geomspace(1.0, 126.0, n), np.r_[np.zeros(60), np.ones(n - 60)]), "rig")
    assert next(a for a in hump.axes if a.get_ylabel().startswith("bulk pressure")).get_yscale() == "log"


def test_rig_figure_marks_edge_contact_and_hump_onset():
    n = 91
    table = _rig_table(np.linspace(1.02, 1.26, n), np.r_[np.zeros(20), np.ones(n - 20)])
    fig = rig_figure(table, "rig", {"edge_contact_s": 9.0, "hump_onset_s": None})
    torque_ax = next(a for a in fig.axes if a.get_ylabel() == "torque [N m]")
    labels = [t.get_text() for t in torque_ax.get_legend().get_texts()]
    assert "edge contact, 9.00 s" in labels and not any("hump onset" in lb for lb in labels)
    fig = rig_figure(table, "rig", {"edge_contact_s": 9.0, "hump_onset_s": 30.5})
    labels = [t.get_text() for t in next(a for a in fig.axes if a.get_ylabel() == "torque [N m]").get_legend().get_texts()]
    assert "hump onset (voids filled), 30.50 s" in labels


def test_pressure_axis_rule():
    assert not pressure_axis_is_log([1.0, 1.3, 2.0])
    assert pressure_axis_is_log([1.0, 5.0, 126.0])


def test_peak_torque_is_the_start_of_the_plateau_not_a_noise_maximum():
    t = np.linspace(0, 600, 6001)
    torque = np.where(t < 447.0, 90.0, 500.0) + np.where(t >= 447.0, 1e-9 * np.sin(t), 0.0)
    torque[5828] = 500.0 + 1e-6  # the largest sample, late on the plateau (582.8 s)
    peak, when = peak_reached(t, torque)
    assert peak == pytest.approx(500.0) and when == pytest.approx(447.0)


def test_rig_summary_names_when_the_peak_is_first_reached(tmp_path):
    res = CliRunner().invoke(app, ["rig", "--profile", "ramp:60:2,hold:1", "--out", str(tmp_path), "--no-figure"])
    assert res.exit_code == 0, res.output
    tb = pd.read_csv(tmp_path / "rig.csv")
    m = re.search(r"peak torque ([\d.]+) N m, first reached at ([\d.]+) s", res.stdout)
    assert m, res.stdout
    first = tb["time_s"][tb["torque_Nm"] >= 0.995 * tb["torque_Nm"].max()].iloc[0]
    assert float(m.group(2)) == pytest.approx(first, abs=0.06)


def test_tyre_sweep_title_names_the_contact_mode_used(tmp_path, monkeypatch):
    titles = []

    def capture(fig, path, **kw):
        titles.append(fig._suptitle.get_text())
        return save_figure(fig, path, **kw)

    monkeypatch.setattr("awdcli.outputs.save_figure", capture)
    res = CliRunner().invoke(app, ["tyre", "sweep", "--soil", "loam", "--load", "6000", "--slip", "0:0.2:0.1",
                                   "--slip-angle", "0", "--out", str(tmp_path)])
    assert res.exit_code == 0, res.output
    modes = set(pd.read_csv(tmp_path / "tyre_sweep.csv")["mode"])
    (title,) = titles
    assert title.startswith("Elastic tyre model")
    for mode in modes:
        assert f"{mode} mode" in title or f"{mode} at" in title
    if modes == {"rigid"}:
        assert "in rigid mode at every point" in title


def test_contact_mode_text():
    assert contact_modes(pd.Series(["rigid"] * 5)) == " in rigid mode at every point"
    assert contact_modes(pd.Series(["rigid", "elastic", "elastic"])) == " (modes: elastic at 2 points, rigid at 1 point)"
