"""Study charts: rating bars (thesis fig. 6.13/6.20), overlaid drawbar pull, efficiency and
force-slip curves (fig. 6.9-6.12, 6.15, 6.19), handling diagrams with the neutral steer line
(fig. 6.14, 6.27) and time histories.  Every chart has a title, axis labels with units and a
legend naming the cases, placed beside the axes so that it hides no curve.  Curves of the
drawbar pull test and of the handling diagram are drawn in full where the samples are
quasi-steady and faded elsewhere; overlaid cases differ in colour and line style.  The
tractive efficiency chart comes with its curves as a table (``<name>.csv``).
"""

from __future__ import annotations

import re
from pathlib import Path
from typing import Mapping, Optional, Sequence

import numpy as np
import pandas as pd

from awdcli.metrics import MetricContext
from awdcli.metrics.registry import UNIT_SUFFIXES
from awdcli.metrics.handling import handling_curve, limit_index, neutral_steer_deg
from awdcli.metrics.series import MissingChannel
from awdcli.metrics.traction import efficiency_curve, traction_curves
from awdcli.outputs import save_figure, write_table
from awdcli.study.store import FIGURE_SUFFIXES

_UNITS = [(suffix, unit.replace("m/s^2/deg", "(m/s²)/deg").replace("^2", "²"))
          for suffix, unit in UNIT_SUFFIXES]


def split_unit(name: str) -> tuple[str, str]:
    """``'max_drawbar_pull_N' -> ('max drawbar pull', 'N')``; dimensionless gives ``'-'``."""
    for suffix, unit in _UNITS:
        if name.endswith(suffix):
            return name[: -len(suffix)].replace("_", " "), unit
    return name.replace("_", " "), "-"


#: Readable names of common channels (without the unit).
CHANNEL_NAMES = {
    "speed_kmh": "speed", "ax_mps2": "longitudinal acceleration", "ay_mps2": "lateral acceleration",
    "yaw_rate_radps": "yaw rate", "steer_deg": "mean road-wheel steer angle", "y_m": "lateral position",
    "x_m": "longitudinal position", "engine_speed_rpm": "engine speed", "engine_torque_Nm": "engine torque",
    "towing_force_N": "towing force", "net_tractive_force_front_N": "front axle net tractive force",
    "net_tractive_force_rear_N": "rear axle net tractive force", "input_power_W": "engine power to driveline",
}


def axis_label(name: str) -> str:
    """Axis label with the unit from the name: ``'ax_mps2' -> 'Longitudinal acceleration [m/s²]'``."""
    text, unit = split_unit(name)
    text = CHANNEL_NAMES.get(name, text)
    return f"{text[:1].upper()}{text[1:]} [{unit}]"


def _plt():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def _prefix(study_name: str) -> str:
    return f"{study_name}: " if study_name else ""


def _safe(text: str) -> str:
    return re.sub(r"[^A-Za-z0-9_.@+-]+", "-", text).strip("-")


def _groups(summary: pd.DataFrame, group_by: Sequence[str]) -> list[tuple[dict, pd.DataFrame]]:
    if not group_by:
        return [({}, summary)]
    out = []
    for key, df in summary.groupby(list(group_by), sort=False, dropna=False):
        key = key if isinstance(key, tuple) else (key,)
        out.append((dict(zip(group_by, key)), df))
    return out


def _case_label(row: Mapping, keys: Sequence[str]) -> str:
    parts = [(f"{k.rsplit('.', 1)[-1]} {row[k]}" if "." in k else str(row[k]))
             for k in keys if k in row and row[k] is not None]
    return ", ".join(parts) if parts else str(row["case_id"])


def _group_text(group: Mapping) -> str:
    return "; ".join(f"{k}: {v}" for k, v in group.items())


#: Font sizes of the rating charts [pt]: at 200 dpi a 10 pt label is about 28 px high.
RATING_LABEL_PT = 10
RATING_TICK_PT = 11


def rating_chart(ratings: pd.DataFrame, metric: str, group_by: Sequence[str], label_keys: Sequence[str],
                 summary: pd.DataFrame, title: Optional[str] = None):
    """Grouped bars of ``metric`` per case, one cluster per group, labelled with the rating [%].

    With one group the bars are named on the x axis; with several a legend names the cases
    (one colour per case across the clusters) and the axis the groups.
    """
    plt = _plt()
    r = ratings[ratings["metric"] == metric]
    merged = r.merge(summary[["case_id", *[k for k in label_keys if k in summary.columns]]],
                     on="case_id", how="left", suffixes=("", "_s"))
    groups = _groups(merged, group_by)
    n_max = max((len(df) for _, df in groups), default=1)
    single = len(groups) == 1
    fig, ax = plt.subplots(figsize=(max(6.4, 1.2 + 0.75 * n_max * len(groups)), 5.0))
    width = 0.8 / max(n_max, 1)
    labels_all = []
    for df in (d for _, d in groups):
        for _, row in df.iterrows():
            lab = _case_label(row, label_keys)
            if lab not in labels_all:
                labels_all.append(lab)
    n_col = 10 if len(labels_all) <= 10 else 20
    colours = plt.get_cmap(f"tab{n_col}")
    handles = {}
    ticks, tick_labels = [], []
    top = 0.0
    for gi, (group, df) in enumerate(groups):
        for j, (_, row) in enumerate(df.iterrows()):
            lab = _case_label(row, label_keys)
            x = gi + (j - (len(df) - 1) / 2) * width
            val = row["value"]
            y = 0.0 if not np.isfinite(val) else val
            top = max(top, y)
            bar = ax.bar(x, y, width * 0.92, color=colours(labels_all.index(lab) % n_col))
            handles.setdefault(lab, bar)
            ticks.append(x)
            tick_labels.append(lab)
            pct = row["rating_pct"]
            text = f"{pct:.0f} %" if np.isfinite(pct) else "n/a"
            ax.annotate(text, (x, y), ha="center", va="bottom", fontsize=RATING_LABEL_PT,
                        fontweight="bold", xytext=(0, 3), textcoords="offset points")
    if top > 0:
        ax.set_ylim(0, top * 1.12)  # room for the labels above the tallest bar
    if single:
        ax.set_xticks(ticks)
        ax.set_xticklabels(tick_labels, fontsize=RATING_TICK_PT, rotation=30 if len(ticks) > 5 else 0,
                           ha="right" if len(ticks) > 5 else "center")
        gt = _group_text(groups[0][0]) if groups else ""
        if gt:
            ax.set_xlabel(gt, fontsize=RATING_TICK_PT)
    else:
        ax.set_xticks(range(len(groups)))
        ax.set_xticklabels([_group_text(g) or "all cases" for g, _ in groups], fontsize=RATING_TICK_PT)
        ax.legend(handles.values(), handles.keys(), fontsize=RATING_LABEL_PT, ncol=min(4, len(handles)),
                  loc="upper center", bbox_to_anchor=(0.5, -0.1))
    ax.tick_params(axis="y", labelsize=RATING_TICK_PT)
    ax.set_ylabel(axis_label(metric), fontsize=RATING_TICK_PT)
    ref = r["reference_case_id"].dropna().unique()
    ax.set_title(title or f"{split_unit(metric)[0].capitalize()} rated against "
                 f"{', '.join(map(str, ref)) if len(ref) else 'the reference'} (= 100 %)", fontsize=12)
    ax.grid(axis="y", alpha=0.3)
    return fig


#: Line styles that tell overlaid cases apart where their curves coincide (cycled with the colours).
LINE_STYLES = ("-", "--", "-.", ":", (0, (5, 1)), (0, (3, 1, 1, 1, 1, 1)), (0, (1, 1)))


def _plot_steady(ax, x, y, steady, color, ls, label, lw=1.6):
    """Plot ``y(x)``: the quasi-steady samples in full, the rest faded (same style, thin)."""
    x = np.asarray(x, dtype=float)
    y = np.asarray(y, dtype=float)
    steady = np.asarray(steady, dtype=bool)
    if not steady.all():
        ax.plot(x, y, color=color, ls=ls, lw=0.8, alpha=0.3)
    ax.plot(x, np.where(steady, y, np.nan), color=color, ls=ls, lw=lw, label=label)


def _curve_figure(kind: str, cases: pd.DataFrame, load, contexts, label_keys, group):
    plt = _plt()
    fig, ax = plt.subplots(figsize=(10.0, 5.0), layout="constrained")
    plotted = 0
    colours = plt.get_cmap("tab10")
    titles = {
        "drawbar_pull_slip": "Drawbar pull vs slip",
        "tractive_efficiency": "Tractive efficiency vs drawbar pull",
        "force_slip": "Axle tractive force vs slip",
        "handling_diagram": "Handling diagram",
    }
    speeds = set()
    single = len(cases) == 1
    for i, (_, row) in enumerate(cases.iterrows()):
        ch = load(row["case_id"])
        if ch is None:
            continue
        ctx = contexts.get(row["case_id"], MetricContext())
        lab = _case_label(row, label_keys)
        c = colours(i % 10)
        ls = LINE_STYLES[i % len(LINE_STYLES)]
        lw = max(2.6 - 0.35 * i, 1.2)  # earlier cases wider: a solid line shows around a later dashed one
        try:
            if kind == "handling_diagram":
                hc = handling_curve(ch, ctx)
                k = limit_index(hc["ay_mps2"].to_numpy()) + 1  # up to the handling limit
                _plot_steady(ax, hc["ay_mps2"][:k], hc["steer_deg"][:k], hc["quasi_steady"][:k], c, ls, lab, lw)
                if "speed_kmh" in ch.columns and len(ch):
                    head = ch["speed_kmh"].to_numpy()[: max(len(ch) // 20, 1)]
                    speeds.add(round(float(np.median(head)), 0))  # the speed the test starts at
            else:
                cur = traction_curves(ch, ctx)
                qs = cur["quasi_steady"].to_numpy()
                if kind == "drawbar_pull_slip":
                    _plot_steady(ax, 100 * cur["slip"], cur["drawbar_pull_N"], qs, c, ls, lab, lw)
                elif kind == "force_slip":  # several cases: one legend entry per case, styles below
                    _plot_steady(ax, 100 * cur["slip_front"], cur["force_front_N"], qs, c, "-",
                                 f"{lab}: front axle" if single else lab)
                    _plot_steady(ax, 100 * cur["slip_rear"], cur["force_rear_N"], qs, c, "--",
                                 f"{lab}: rear axle" if single else "_nolegend_")
                    if single:  # fig. 6.9: every wheel too
                        for w, wls in zip(("FL", "FR", "RL", "RR"), (":", (0, (1, 3)), "-.", (0, (3, 1, 1, 1)))):
                            _plot_steady(ax, 100 * cur[f"slip_{w}"], cur[f"Fx_{w}_N"], qs, "0.4", wls,
                                         f"{lab}: wheel {w}", lw=1.0)
                elif kind == "tractive_efficiency":
                    ok = np.isfinite(cur["tractive_efficiency"]).to_numpy()
                    fd = cur["drawbar_pull_N"][ok]
                    _plot_steady(ax, fd, cur["tractive_efficiency"][ok], qs[ok], c, "-" if single else ls,
                                 f"{lab}: tractive efficiency" if single else lab, 1.6 if single else lw)
                    if single:  # fig. 6.10/6.11: the three factors and the slip
                        for n, fls in (("transmission_efficiency", ":"), ("slip_efficiency", "--"),
                                       ("motion_efficiency", "-.")):
                            _plot_steady(ax, fd, cur[n][ok], qs[ok], "0.35", fls, f"{lab}: {n.replace('_', ' ')}")
                        _plot_steady(ax, fd, cur["slip"][ok], qs[ok], "tab:red", "-",
                                     f"{lab}: longitudinal slip [-]", lw=1.0)
        except MissingChannel:
            continue
        plotted += 1
    if kind == "force_slip" and not single and ax.lines:  # the line styles, once
        ax.plot([], [], color="0.3", label="front axle (solid)")
        ax.plot([], [], color="0.3", ls="--", label="rear axle (dashed)")
    if kind == "handling_diagram":
        ctx0 = next(iter(contexts.values()), MetricContext()) if contexts else MetricContext()
        if ctx0.wheelbase_m and ax.lines:
            amax = max(float(np.nanmax(l.get_xdata())) for l in ax.lines)
            a = np.linspace(0, max(amax, 0.1), 50)
            for v in sorted(speeds):
                ax.plot(a, neutral_steer_deg(a, np.full_like(a, v / 3.6), ctx0.wheelbase_m), "k:",
                        label=f"neutral steer ({v:g} km/h)")
        ax.set_xlabel("Lateral acceleration [m/s²]")
        ax.set_ylabel("Mean road-wheel steer angle [deg]")
    elif kind == "tractive_efficiency":
        ax.set_xlabel("Drawbar pull [N]")
        ax.set_ylabel("Tractive efficiency [-]" if not single else "Efficiency, slip [-]")
    else:
        ax.set_xlabel("Longitudinal slip [%]")
        ax.set_ylabel("Drawbar pull [N]" if kind == "drawbar_pull_slip" else "Net tractive force [N]")
    gt = _group_text(group)
    ax.set_title(titles[kind] + (f" ({gt})" if gt else ""))
    ax.grid(alpha=0.3)
    if ax.lines:
        # beside the axes, so that no curve is hidden under it
        ax.legend(fontsize=8, loc="upper left", bbox_to_anchor=(1.02, 1.0), borderaxespad=0.0)
        note = ("faded: not quasi-steady" if kind == "handling_diagram"
                else "faded: not quasi-steady (|m a| > 2 % of the pull)")
        ax.annotate(note, (1.02, 0.0), xycoords="axes fraction", fontsize=7, color="0.4", va="bottom")
    return fig, plotted


_GAIN = re.compile(r"^(yaw_rate|lateral_acceleration)_gain_(\d+(?:\.\d+)?)kmh_(1ps|mps2_per_deg)$")


def steady_state_gains_figure(cases: pd.DataFrame, label_keys, group):
    """Yaw rate and lateral acceleration gains against speed, one line per case (fig. 4.15)."""
    plt = _plt()
    fig, axes = plt.subplots(2, 1, figsize=(7.5, 6.5), sharex=True)
    colours = plt.get_cmap("tab10")
    cols = [(m.group(1), float(m.group(2)), c) for c in cases.columns if (m := _GAIN.match(str(c)))]
    plotted = 0
    for i, (_, row) in enumerate(cases.iterrows()):
        for ax, kind in zip(axes, ("yaw_rate", "lateral_acceleration")):
            pts = sorted((v, row[c]) for k, v, c in cols if k == kind and np.isfinite(row[c]))
            if pts:
                ax.plot([p[0] for p in pts], [p[1] for p in pts], "o-", color=colours(i % 10),
                        label=_case_label(row, label_keys))
                plotted += kind == "yaw_rate"
    axes[0].set_ylabel("Yaw rate gain [(rad/s)/rad]")
    axes[1].set_ylabel("Lateral acceleration gain [(m/s²)/deg]")
    axes[1].set_xlabel("Speed [km/h]")
    for ax in axes:
        ax.grid(alpha=0.3)
    if axes[0].lines:
        axes[0].legend(fontsize=8)
    gt = _group_text(group)
    axes[0].set_title("Steady-state gains" + (f" ({gt})" if gt else ""))
    return fig, plotted


def _time_history_figure(channels: Sequence[str], cases: pd.DataFrame, load, label_keys, group):
    plt = _plt()
    fig, axes = plt.subplots(len(channels), 1, figsize=(7.5, 2.2 + 1.8 * len(channels)), sharex=True,
                             squeeze=False)
    plotted = 0
    colours = plt.get_cmap("tab10")
    for i, (_, row) in enumerate(cases.iterrows()):
        ch = load(row["case_id"], ["time_s", *channels])
        if ch is None:
            continue
        plotted += 1
        for ax, name in zip(axes[:, 0], channels):
            if name in ch.columns:
                ax.plot(ch["time_s"], ch[name], color=colours(i % 10), label=_case_label(row, label_keys))
    for ax, name in zip(axes[:, 0], channels):
        ax.set_ylabel(axis_label(name), fontsize=9)
        ax.grid(alpha=0.3)
        if ax.lines and all(_whole_numbers(line.get_ydata()) for line in ax.lines):
            _integer_axis(ax)  # gear, stage, mode: ticks at the values the channel takes
    axes[-1, 0].set_xlabel("Time [s]")
    if axes[0, 0].lines:
        axes[0, 0].legend(fontsize=8)
    gt = _group_text(group)
    axes[0, 0].set_title("Time histories" + (f" ({gt})" if gt else ""))
    return fig, plotted


def _whole_numbers(values) -> bool:
    v = np.asarray(values, dtype=float)
    v = v[np.isfinite(v)]
    return bool(v.size) and bool(np.all(v == np.round(v)))


def _integer_axis(ax) -> None:
    """Integer ticks (at most one per value) and step-drawn lines on ``ax``."""
    from matplotlib.ticker import MaxNLocator

    ax.yaxis.set_major_locator(MaxNLocator(integer=True, min_n_ticks=1))
    for line in ax.lines:
        line.set_drawstyle("steps-post")
    lo, hi = ax.get_ylim()
    if hi - lo < 2:  # a channel with one or two values: keep a margin around them
        ax.set_ylim(np.floor(lo + 0.25) - 0.5, np.ceil(hi - 0.25) + 0.5)


def efficiency_table(cases: pd.DataFrame, load, contexts) -> pd.DataFrame:
    """The efficiency curves of the cases against the drawbar pull, one block of rows per case
    (:func:`awdcli.metrics.traction.efficiency_curve`, first column ``case_id``)."""
    frames = []
    for _, row in cases.iterrows():
        ch = load(row["case_id"])
        if ch is None:
            continue
        try:
            cur = efficiency_curve(ch, contexts.get(row["case_id"], MetricContext()))
        except MissingChannel:
            continue
        cur.insert(0, "case_id", row["case_id"])
        frames.append(cur)
    return pd.concat(frames, ignore_index=True) if frames else pd.DataFrame()


def render_all(run, summary: pd.DataFrame, ratings: pd.DataFrame, rating_specs: Sequence[dict],
               figure_specs: Sequence[dict], contexts: Mapping[str, MetricContext],
               varied_keys: Sequence[str], study_name: str = "", figure_format: str = "png",
               ) -> tuple[list[Path], list[str]]:
    """Render every figure of the study into ``run.figures`` as ``figure_format`` files (``png``,
    ``svg``, ``pdf``); returns the files and errors.

    Curves of one chart are told apart by the varied keys not used for grouping.
    """
    run.figures.mkdir(parents=True, exist_ok=True)
    varied_keys = [k for k in varied_keys if k in summary.columns
                   and summary[k].astype(str).nunique() > 1]
    written: list[Path] = []
    errors: list[str] = []
    cache: dict[str, Optional[pd.DataFrame]] = {}

    def load(case_id, columns=None):
        if columns is not None:
            return run.load_timeseries(case_id, columns)
        if case_id not in cache:
            cache.clear()
            cache[case_id] = run.load_timeseries(case_id)
        return cache[case_id]

    for spec in figure_specs:
        try:
            ftype = spec["type"]
            group_by = spec.get("group_by", [])
            if ftype == "ratings":
                for r in rating_specs:
                    label_keys = [k for k in varied_keys if k not in r["group_by"]]
                    ref = r["reference"]
                    ref_text = (", ".join(f"{k} {v}" for k, v in ref.items())
                                if isinstance(ref, Mapping) else str(ref))
                    per = f" per {', '.join(r['group_by'])}" if r["group_by"] else ""
                    title = (f"{split_unit(r['metric'])[0].capitalize()}: rating against "
                             f"{ref_text} = 100 %{per}")
                    fig = rating_chart(ratings, r["metric"], r["group_by"], label_keys, summary,
                                       _prefix(study_name) + title)
                    written.append(save_figure(fig, run.figures / f"rating_{_safe(r['metric'])}.{figure_format}"))
                continue
            for group, df in _groups(summary, group_by):
                label_keys = [k for k in varied_keys if k not in group_by]
                if ftype == "time_history":
                    fig, n = _time_history_figure(spec["channels"], df, load, label_keys, group)
                elif ftype == "steady_state_gains":
                    fig, n = steady_state_gains_figure(df, label_keys, group)
                else:
                    fig, n = _curve_figure(ftype, df, load, contexts, label_keys, group)
                if study_name and fig.axes:
                    ax0 = fig.axes[0]
                    ax0.set_title(_prefix(study_name) + ax0.get_title())
                suffix = ("__" + _safe("_".join(str(v) for v in group.values()))) if group else ""
                name = f"{spec.get('name') or ftype}{suffix}.{figure_format}"
                if n == 0:
                    _plt().close(fig)
                    errors.append(f"figure {name}: no case in the group has a usable time history")
                    continue
                written.append(save_figure(fig, run.figures / name))
                if ftype == "tractive_efficiency":  # the curves as a table beside the figure
                    table = efficiency_table(df, load, contexts)
                    if len(table):
                        written.append(write_table(table, (run.figures / name).with_suffix(".csv")))
        except Exception as exc:  # a figure must not lose the results already written
            errors.append(f"figure {spec.get('type')}: {type(exc).__name__}: {exc}")
    keep = {p.resolve() for p in written}
    for old in [p for p in run.figures.iterdir() if p.suffix in (*FIGURE_SUFFIXES, ".csv")]:
        if old.resolve() not in keep:
            old.unlink()  # a figure of an earlier run of this directory, no longer valid
    return written, errors
