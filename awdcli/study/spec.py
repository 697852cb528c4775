"""A study prepared for execution: its cases with ids, hashes and resolved inputs.

:func:`prepare` turns the declarative parts (base case, matrix, zip groups, exclusions) into
:class:`PreparedCase` objects.  Resolving a case's references and validating it is delegated
to a ``resolve`` callable (the configuration loader), so that every case of the study is
checked before anything runs: one bad combination is a bad study (exit code 2).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, Callable, Mapping, Optional, Sequence

from awdcli.config.schemas.study import FIGURE_TYPES
from awdcli.errors import InputError
from awdcli.metrics import MetricContext, parse_request
from awdcli.metrics.registry import MetricRequest
from awdcli.study.hashing import content_hash
from awdcli.study.matrix import (MAX_CASES, MatrixError, apply_point, case_ids, check_size, expand,
                                 safe_label, value_label)
from awdcli.study.runner import Runner, runner_name

#: Headline metric of each manoeuvre, rated by default when the layouts are compared.
HEADLINE_METRIC = {
    "drawbar_pull": "max_drawbar_pull_N",
    "acceleration": "time_to_50kmh_s",
    "ramp_steer": "max_lateral_acceleration_mps2",
    "steady_state": "yaw_rate_gain_1ps",
    "step_steer": "yaw_rate_response_time_s",
    "lane_change": "peak_yaw_rate_degps",
}

#: Reference layout of the thesis ratings (fig. 6.13, 6.20).
REFERENCE_LAYOUT = "O-L-O"

#: Case fields a matrix may set directly.
CASE_FIELDS = ("vehicle", "soil", "layout", "fluid", "device", "devices", "fluids",
               "manoeuvre", "solver", "overrides")


@dataclass(frozen=True)
class StudySpec:
    """The declarative content of a study file (plain data)."""

    name: str
    base: Mapping[str, Any]
    matrix: Mapping[str, Sequence[Any]] = field(default_factory=dict)
    zip: Sequence[Sequence[str]] = ()
    exclude: Sequence[Mapping[str, Any]] = ()
    metrics: Sequence[str] = ()
    ratings: Optional[Sequence[Mapping[str, Any]]] = None
    figures: Optional[Sequence[Mapping[str, Any]]] = None
    output_format: str = "parquet"
    figure_format: str = "png"
    description: str = ""
    file: Optional[str] = None
    base_dir: Optional[str] = None
    case_fields: Sequence[str] = CASE_FIELDS


@dataclass
class PreparedCase:
    """One case ready to run."""

    case_id: str
    case_hash: str
    varied: dict[str, Any]  # matrix key -> label
    spec: dict[str, Any]  # the unresolved case mapping (base + varied values)
    resolved: Any  # the validated configuration handed to the runner
    manoeuvre_type: str
    request: MetricRequest
    context: MetricContext
    descriptors: dict[str, str] = field(default_factory=dict)


@dataclass
class PreparedStudy:
    spec: StudySpec
    cases: list[PreparedCase]
    runner: Runner
    ratings: list[dict[str, Any]]
    figures: list[dict[str, Any]]

    @property
    def varied_keys(self) -> list[str]:
        return list(self.spec.matrix)


def _manoeuvre_type(case_spec: Mapping[str, Any], resolved: Any) -> str:
    m = getattr(resolved, "manoeuvre", None)
    if m is not None and getattr(m, "type", None):
        return str(m.type)
    raw = case_spec.get("manoeuvre")
    if isinstance(raw, Mapping) and raw.get("type"):
        return str(raw["type"])
    if isinstance(raw, str):
        return raw
    return "custom"


def _descriptor(value: Any) -> str:
    return value if isinstance(value, str) else value_label(value)


def _descriptors(cspec: Mapping[str, Any], resolved: Any) -> dict[str, str]:
    """Layout code and soil name of a case: from the resolved case, else as written."""
    out = {k: _descriptor(cspec[k]) for k in ("layout", "soil") if k in cspec}
    layout = getattr(resolved, "layout", None)
    if layout is not None and not isinstance(cspec.get("layout"), str):
        from awdcli.config.schemas.layout import layout_code

        try:
            out["layout"] = layout_code(layout)
        except (ValueError, AttributeError):
            pass
    soil = getattr(resolved, "soil", None)
    written = cspec.get("soil")
    is_name = isinstance(written, str) and "/" not in written and not written.endswith((".yaml", ".yml", ".toml"))
    if getattr(soil, "name", None) and not is_name:
        out["soil"] = str(soil.name)  # a path or an inline soil: its name
    return out


def prepare(
    spec: StudySpec,
    resolve: Callable[[dict, dict, str], Any],
    context_of: Callable[[Any], MetricContext],
    runner: Runner,
    max_cases: int = MAX_CASES,
    check: Optional[Callable[[Any], None]] = None,
) -> PreparedStudy:
    """Expand, resolve, hash and label every case of ``spec``.

    ``resolve(case_mapping, varied_values, case_id)`` returns the validated case (it may use
    either the merged mapping or the base plus the varied values); ``context_of(case)`` its
    :class:`~awdcli.metrics.MetricContext`; ``check(case)`` (optional, the runner's pre-check,
    :func:`awdcli.study.runner.runner_check`) raises :class:`InputError` for a resolved case the
    runner cannot run. A matrix of more than ``max_cases`` combinations is refused before it is
    expanded.

    Raises
    ------
    InputError
        For a malformed or too large matrix, an unknown metric, a bad rating or figure entry,
        or any case that does not resolve or does not pass ``check`` (the error names the case).
    """
    file = spec.file or "<study>"
    try:
        check_size(spec.matrix, spec.zip, max_cases)
        points = expand(spec.matrix, spec.zip, spec.exclude)
        specs = [apply_point(spec.base, p, spec.case_fields) for p in points]
    except MatrixError as exc:
        raise InputError(exc.problem, file, exc.field) from None
    if not points:
        raise InputError("the exclusions remove every case", file, "exclude")
    ids = case_ids(points, base_name=_safe_name(spec.name))
    rname = runner_name(runner)
    cases: list[PreparedCase] = []
    for cid, point, cspec in zip(ids, points, specs):
        try:
            resolved = resolve(cspec, point.as_dict(), cid)
            if check is not None:
                check(resolved)
        except InputError as exc:
            where = f"case {cid}" + (f": {exc.field}" if exc.field else "")
            raise InputError(exc.problem, exc.file or file, where) from None
        mtype = _manoeuvre_type(cspec, resolved)
        try:
            request = parse_request(spec.metrics, mtype)
        except ValueError as exc:
            raise InputError(str(exc), file, "metrics") from None
        request = _with_rated_metrics(request, spec, file)
        descriptors = _descriptors(cspec, resolved)
        descriptors["manoeuvre"] = mtype
        cases.append(PreparedCase(
            case_id=cid, case_hash=content_hash(resolved, rname),
            varied={k: value_label(v) if not isinstance(v, (int, float, bool)) else v
                    for k, v in point.values},
            spec=cspec, resolved=resolved, manoeuvre_type=mtype, request=request,
            context=context_of(resolved), descriptors=descriptors,
        ))
    ratings = normalise_ratings(spec, cases)
    figures = normalise_figures(spec, cases)
    return PreparedStudy(spec, cases, runner, ratings, figures)


def _with_rated_metrics(request: MetricRequest, spec: StudySpec, file: str) -> MetricRequest:
    """Add the metrics a rating needs to the request (a rating of an uncomputed metric is empty)."""
    from awdcli.metrics.registry import group_of

    singles = list(request.singles)
    for i, r in enumerate(spec.ratings or []):
        m = str(r.get("metric", ""))
        if not m:
            continue
        try:
            group_of(m)  # an unknown metric is bad input
        except ValueError as exc:
            raise InputError(str(exc), file, f"ratings[{i}].metric") from None
        if request.group_for(m) not in request.groups and m not in singles:
            singles.append(m)
    return MetricRequest(request.groups, tuple(singles), request.manoeuvre_type)


def _safe_name(name: str) -> str:
    return safe_label(name) or "base"


def _columns(cases: Sequence[PreparedCase]) -> set[str]:
    cols = set(cases[0].varied) if cases else set()
    cols |= set(cases[0].descriptors) if cases else set()
    return cols | {"case_id"}


def normalise_ratings(spec: StudySpec, cases: Sequence[PreparedCase]) -> list[dict[str, Any]]:
    """Rating entries as ``{metric, reference: {column: value} | case id, group_by: [...]}``.

    A string reference is a case id, or ``column=value``.  Without a ``ratings`` entry in the
    study: when the matrix varies ``layout`` and includes O-L-O, the manoeuvre's headline
    metric is rated against O-L-O, grouped by the other varied keys (thesis fig. 6.13).
    """
    file = spec.file or "<study>"
    cols = _columns(cases)
    ids = {c.case_id for c in cases}
    entries = spec.ratings
    if entries is None:
        entries = []
        layouts = spec.matrix.get("layout", [])
        mtypes = {c.manoeuvre_type for c in cases}
        if REFERENCE_LAYOUT in [str(v) for v in layouts] and len(mtypes) == 1:
            metric = HEADLINE_METRIC.get(next(iter(mtypes)))
            if metric:
                # keys zipped with the layout vary with it: grouping by them would put every
                # layout in a group of its own
                with_layout = {k for g in spec.zip if "layout" in g for k in g}
                entries = [{"metric": metric, "reference": {"layout": REFERENCE_LAYOUT},
                            "group_by": [k for k in spec.matrix
                                         if k != "layout" and k not in with_layout
                                         and len(spec.matrix[k]) > 1]}]
    out = []
    for i, e in enumerate(entries):
        e = dict(e)
        metric = e.get("metric")
        if not metric:
            raise InputError("a rating needs a metric", file, f"ratings[{i}].metric")
        ref = e.get("reference")
        if isinstance(ref, str):
            if ref in ids:
                pass
            elif "=" in ref:
                k, _, v = ref.partition("=")
                ref = {k.strip(): v.strip()}
            else:
                raise InputError(f"reference {ref!r} is neither a case id nor column=value",
                                 file, f"ratings[{i}].reference")
        if isinstance(ref, Mapping):
            bad = [k for k in ref if k not in cols]
            if bad:
                raise InputError(f"reference column {bad[0]!r} is not a varied key", file,
                                 f"ratings[{i}].reference")
            ref = {k: str(v) for k, v in ref.items()}
        elif not isinstance(ref, str):
            raise InputError("a rating needs a reference (case id or {column: value})", file,
                             f"ratings[{i}].reference")
        group_by = list(e.get("group_by") or [])
        bad = [g for g in group_by if g not in cols]
        if bad:
            raise InputError(f"group_by column {bad[0]!r} is not a varied key", file,
                             f"ratings[{i}].group_by")
        if isinstance(ref, Mapping):
            _check_reference_in_groups(cases, ref, group_by, file, i)
        out.append({"metric": str(metric), "reference": ref, "group_by": group_by})
    return out


def _row(case: PreparedCase) -> dict[str, str]:
    row = {k: str(v) for k, v in case.descriptors.items()}
    row.update({k: str(v) for k, v in case.varied.items()})
    row["case_id"] = case.case_id
    return row


def _check_reference_in_groups(cases: Sequence[PreparedCase], ref: Mapping[str, str],
                               group_by: Sequence[str], file: str, i: int) -> None:
    groups: dict[tuple, bool] = {}
    for c in cases:
        row = _row(c)
        key = tuple(row.get(g) for g in group_by)
        hit = all(row.get(k) == v for k, v in ref.items())
        groups[key] = groups.get(key, False) or hit
    missing = [k for k, ok in groups.items() if not ok]
    if missing:
        where = ", ".join(f"{g}={v}" for g, v in zip(group_by, missing[0])) or "the study"
        sel = ", ".join(f"{k}={v}" for k, v in ref.items())
        raise InputError(f"no case matches the reference {sel} in group {where}", file,
                         f"ratings[{i}].reference")



#: Default figures per manoeuvre type (besides one chart per rating).
DEFAULT_FIGURES: dict[str, list[dict[str, Any]]] = {
    "drawbar_pull": [{"type": "drawbar_pull_slip"}, {"type": "tractive_efficiency"},
                     {"type": "force_slip"}],
    "acceleration": [{"type": "time_history", "channels": ["speed_kmh", "ax_mps2", "gear"]}],
    "ramp_steer": [{"type": "handling_diagram"}],
    "steady_state": [{"type": "steady_state_gains"},
                     {"type": "time_history", "channels": ["speed_kmh", "yaw_rate_radps", "ay_mps2"]}],
    "step_steer": [{"type": "time_history", "channels": ["steer_deg", "yaw_rate_radps", "ay_mps2"]}],
    "lane_change": [{"type": "time_history", "channels": ["steer_deg", "yaw_rate_radps", "ay_mps2", "y_m"]}],
    "custom": [{"type": "time_history", "channels": ["speed_kmh"]}],
}


def _default_channels(cases: Sequence[PreparedCase]) -> list[str]:
    mtype = cases[0].manoeuvre_type if cases else "custom"
    for f in DEFAULT_FIGURES.get(mtype, []):
        if f["type"] == "time_history":
            return list(f["channels"])
    return ["speed_kmh", "towing_force_N", "net_tractive_force_front_N", "net_tractive_force_rear_N"]


def normalise_figures(spec: StudySpec, cases: Sequence[PreparedCase]) -> list[dict[str, Any]]:
    """Figure entries ``{type, name, group_by, channels?, metric?}``.

    ``name`` is the file name stem of the chart (its type by default); two charts never share
    a file: a later chart of the same type without its own name is called ``{type}_{N}``
    (``N`` its 1-based position in the list).

    Default ``group_by`` is every varied key but the last (with the keys zipped to it), so
    that the last key's values are the curves overlaid in each chart (layouts per soil).
    """
    file = spec.file or "<study>"
    cols = _columns(cases)
    keys = [k for k in spec.matrix if len(spec.matrix[k]) > 1]
    zipped = {k: tuple(z) for z in spec.zip for k in z}
    last = zipped.get(keys[-1], (keys[-1],)) if keys else ()
    default_group = [k for k in keys if k not in last]  # the last factor (with its zip partners) is the curves
    entries = spec.figures
    if entries is None:
        mtypes = [c.manoeuvre_type for c in cases]
        entries = [dict(f) for f in DEFAULT_FIGURES.get(mtypes[0] if mtypes else "custom", [])] \
            if len(set(mtypes)) == 1 else []
        entries = [{"type": "ratings"}] + entries
    out = []
    used: set[str] = set()
    for i, e in enumerate(entries):
        e = dict(e)
        ftype = e.get("type")
        if ftype not in FIGURE_TYPES:
            raise InputError(f"unknown figure type {ftype!r} (one of {', '.join(FIGURE_TYPES)})",
                             file, f"figures[{i}].type")
        name = e.get("name")
        if name and name in used:
            raise InputError(f"figure name {name!r} is used by an earlier figure", file, f"figures[{i}].name")
        if not name:
            name = ftype if ftype not in used else f"{ftype}_{i + 1}"
        used.add(name)
        e["name"] = name
        group_by = list(e.get("group_by", default_group) or [])
        bad = [g for g in group_by if g not in cols]
        if bad:
            raise InputError(f"group_by column {bad[0]!r} is not a varied key", file,
                             f"figures[{i}].group_by")
        e["group_by"] = group_by
        if ftype == "time_history":
            chans = e.get("channels") or _default_channels(cases)
            e["channels"] = [str(c) for c in chans]
        out.append(e)
    return out


def study_folder_name(name: str) -> str:
    """The study's ``name`` as a folder name (the default run directory ``runs/<name>``):
    characters other than letters, digits and ``.@+-`` become ``-``, as in case ids."""
    return safe_label(name) or "study"
