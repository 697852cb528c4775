"""Loading library and input files: references, inheritance, overrides, validation.

Every file is YAML or TOML (by extension) and starts with ``kind:``. Any library file
(vehicle, soil, fluid, device) may inherit from another of its kind with ``base: NAME``
(deep merge, the file's own values win) and set fields by dotted path with
``overrides: {path: value}``. References are library names or paths relative to the file
holding them; a file that (indirectly) references itself is an error.
"""

from __future__ import annotations

import copy
from pathlib import Path
from typing import Any, Mapping, Optional, Union

from awdcli.config.files import read_mapping
from awdcli.config.library import resolve_ref
from awdcli.config.overrides import apply_overrides
from awdcli.config.schemas.case import CaseConfig
from awdcli.config.schemas.device import DeviceConfig
from awdcli.config.schemas.fluid import FluidConfig
from awdcli.config.schemas.layout import VISCO_TYPES, LayoutConfig, parse_layout_code
from awdcli.config.schemas.soil import SoilConfig
from awdcli.config.schemas.study import StudyConfig
from awdcli.config.schemas.vehicle import VehicleConfig
from awdcli.config.validation import validate
from awdcli.errors import InputError

PathLike = Union[str, Path]

MODELS = {"vehicle": VehicleConfig, "soil": SoilConfig, "fluid": FluidConfig, "device": DeviceConfig}

CASE_KEYS = {
    "kind", "name", "description", "base", "vehicle", "soil", "layout", "device", "fluid",
    "devices", "fluids", "manoeuvre", "solver", "overrides",
}
# case keys whose values are references to files of a kind
REF_KINDS = {"vehicle": "vehicle", "soil": "soil", "device": "device", "fluid": "fluid"}
# first segments of dotted paths applied before visco units are resolved
EARLY = {"name", "description", "vehicle", "soil", "layout", "manoeuvre", "solver"}


def deep_merge(base: Mapping, top: Mapping) -> dict:
    """Merge ``top`` over ``base`` recursively (mappings merge, everything else replaces)."""
    out = copy.deepcopy(dict(base))
    for key, value in top.items():
        if isinstance(value, Mapping) and isinstance(out.get(key), Mapping):
            out[key] = deep_merge(out[key], value)
        else:
            out[key] = copy.deepcopy(value)
    return out


def _check_kind(data: dict, kind: str, path: Path, require: bool) -> None:
    found = data.get("kind")
    if found is not None and not isinstance(found, str):
        raise InputError(f"kind must be text, got {found!r}", file=path, field="kind")
    if found is None:
        if require:
            raise InputError("missing 'kind' (vehicle, soil, fluid, device, case or study)", file=path, field="kind")
        return
    if found != kind:
        raise InputError(f"expected kind {kind!r}, found {found!r}", file=path, field="kind")


def _stack_push(stack: tuple[Path, ...], path: Path) -> tuple[Path, ...]:
    real = path.resolve()
    if real in stack:
        chain = " -> ".join(p.name for p in (*stack, real))
        raise InputError(f"circular reference: {chain}", file=path)
    return (*stack, real)


def _raw_library_file(path: Path, kind: str, stack: tuple[Path, ...]) -> dict:
    """Read a vehicle/soil/fluid/device file: ``base`` merged, ``overrides`` applied; not validated."""
    stack = _stack_push(stack, path)
    data = read_mapping(path)
    _check_kind(data, kind, path, require=False)
    return _raw_from_mapping(data, kind, path.parent, path, stack)


def _raw_from_mapping(data: Mapping, kind: str, base_dir: Optional[Path], file: object, stack: tuple[Path, ...]) -> dict:
    data = dict(data)
    base_ref = data.pop("base", None)
    overrides = data.pop("overrides", None)
    if base_ref is not None:
        if not isinstance(base_ref, str):
            raise InputError(f"base must name a {kind} file", file=file, field="base")
        base_path = resolve_ref(base_ref, kind, base_dir, file=file, field="base")
        parent = _raw_library_file(base_path, kind, stack)
        data = deep_merge(parent, data)
    data["kind"] = kind
    apply_overrides(data, overrides, file=file)
    return data


def _resolve_part(ref: Any, kind: str, base_dir: Optional[Path], file: object, field: Optional[str],
                  stack: tuple[Path, ...]) -> tuple[dict, object, Optional[Path]]:
    """Resolve a reference (name, path or inline mapping) to a validated raw dict.

    Returns the raw dict, the file it came from and the folder its own references resolve against.
    """
    if isinstance(ref, Path):
        ref = str(ref)
    if isinstance(ref, Mapping):
        raw = _raw_from_mapping(ref, kind, base_dir, file, stack)
        validate(MODELS[kind], raw, file=file, prefix=field)
        return raw, file, base_dir
    if not isinstance(ref, str):
        raise InputError(f"expected a {kind} name, path or mapping, got {ref!r}", file=file, field=field)
    path = resolve_ref(ref, kind, base_dir, file=file, field=field)
    raw = _raw_library_file(path, kind, stack)
    validate(MODELS[kind], raw, file=path)
    return raw, path, path.parent


def _load_model(kind: str, ref: Any, base_dir: Optional[PathLike]):
    bd = None if base_dir is None else Path(base_dir)
    raw, file, _ = _resolve_part(ref, kind, bd, "<input>", None, ())
    return validate(MODELS[kind], raw, file=file)


def load_vehicle(ref: Any, base_dir: Optional[PathLike] = None) -> VehicleConfig:
    """Load a vehicle by library name, path or mapping."""
    return _load_model("vehicle", ref, base_dir)


def load_soil(ref: Any, base_dir: Optional[PathLike] = None) -> SoilConfig:
    """Load a soil by library name, path or mapping."""
    return _load_model("soil", ref, base_dir)


def load_fluid(ref: Any, base_dir: Optional[PathLike] = None) -> FluidConfig:
    """Load a fluid by library name, path or mapping."""
    return _load_model("fluid", ref, base_dir)


def load_device(ref: Any, base_dir: Optional[PathLike] = None) -> DeviceConfig:
    """Load a visco device by library name, path or mapping."""
    return _load_model("device", ref, base_dir)


def _pop_overrides(data: dict, file: object) -> dict:
    """Remove and return ``data["overrides"]`` (a mapping, or nothing)."""
    over = data.pop("overrides", None)
    if over is None:
        return {}
    if not isinstance(over, Mapping):
        raise InputError("must be a mapping of dotted.path: value", file=file, field="overrides")
    return {str(k): v for k, v in over.items()}


def _split_values(values: Optional[Mapping[str, Any]]) -> tuple[dict, dict]:
    top, dotted = {}, {}
    for key, value in (values or {}).items():
        (dotted if "." in key else top)[key] = value
    return top, dotted


def _first_source(candidates: list[tuple[bool, Any, Optional[Path], str]]) -> tuple[Any, Optional[Path], str]:
    """(reference, folder, field) of the first candidate present, in order of precedence.

    Each candidate is ``(present, reference, folder references are relative to, field path)``;
    the last one (the vehicle's default) is always present.
    """
    return next((ref, folder, field) for present, ref, folder, field in candidates if present)


def build_case(raw: Mapping[str, Any], base_dir: Optional[PathLike] = None, values: Optional[Mapping[str, Any]] = None,
               name: Optional[str] = None, file: object = None, _stack: tuple[Path, ...] = ()) -> CaseConfig:
    """Resolve a case mapping (as written in a case file or a study's ``base``) into a CaseConfig.

    Parameters
    ----------
    raw : mapping
        The case as written: references by name/path/mapping, ``overrides`` by dotted path.
    base_dir : path, optional
        Folder that relative paths in ``raw`` resolve against (default: current folder).
    values : mapping, optional
        Variations to apply (a study's matrix values): case keys (``soil``, ``layout``,
        ``fluid`` ...) replace the written value, dotted paths override resolved fields.
    name : str, optional
        Name of the case (default: the ``name`` written, else ``"case"``).
    file : str, optional
        The file ``raw`` came from, for error messages.

    Raises
    ------
    InputError
        For any bad input, naming the file and field.
    """
    bd = Path(base_dir) if base_dir is not None else None
    data = dict(raw)
    if "base" in data:
        data, _stack = _flatten_case(data, bd, file, _stack)
    top, dotted = _split_values(values)
    for key in top:
        if key not in CASE_KEYS or key in ("kind", "base", "overrides"):
            raise InputError(f"{key!r} cannot be varied (use a case key or a dotted path)", file=file, field=key)
    data.update(top)
    unknown = sorted(set(data) - CASE_KEYS)
    if unknown:
        raise InputError("unknown field", file=file, field=unknown[0])
    if data.get("kind", "case") != "case":
        raise InputError(f"expected kind 'case', found {data.get('kind')!r}", file=file, field="kind")
    overrides = {**_pop_overrides(dict(data), file), **dotted}
    early = {k: v for k, v in overrides.items() if str(k).split(".")[0] in EARLY}
    late = {k: v for k, v in overrides.items() if k not in early}

    out: dict[str, Any] = {"kind": "case", "name": name or data.get("name", "case"),
                           "description": data.get("description", "")}
    if "vehicle" not in data:
        raise InputError("required field missing", file=file, field="vehicle")
    if "soil" not in data:
        raise InputError("required field missing", file=file, field="soil")
    vehicle_raw, vfile, vdir = _resolve_part(data["vehicle"], "vehicle", bd, file, "vehicle", _stack)
    soil_raw, _, _ = _resolve_part(data["soil"], "soil", bd, file, "soil", _stack)
    out["vehicle"] = vehicle_raw
    out["soil"] = soil_raw
    layout = data.get("layout", "O-O-O")
    if isinstance(layout, str):
        try:
            layout = parse_layout_code(layout)
        except ValueError as exc:
            raise InputError(str(exc), file=file, field="layout") from None
    out["layout"] = copy.deepcopy(layout)
    if "manoeuvre" in data:
        out["manoeuvre"] = copy.deepcopy(data["manoeuvre"])
    if "solver" in data:
        out["solver"] = copy.deepcopy(data["solver"])
    case_device = data.get("device")
    case_fluid = data.get("fluid")
    apply_overrides(out, early, file=file)
    if isinstance(out.get("layout"), str):
        try:
            out["layout"] = parse_layout_code(out["layout"])
        except ValueError as exc:
            raise InputError(str(exc), file=file, field="layout") from None
    # re-validate parts touched by overrides so errors name the overridden path
    vehicle = validate(VehicleConfig, out["vehicle"], file=file, prefix="vehicle")
    layout_model = validate(LayoutConfig, out["layout"], file=file, prefix="layout")

    devices_in = data.get("devices") or {}
    fluids_in = data.get("fluids") or {}
    for key, table in (("devices", devices_in), ("fluids", fluids_in)):
        if not isinstance(table, Mapping):
            raise InputError("must map layout positions (front, centre, rear) to references", file=file, field=key)
    defaults = vehicle.default_devices
    devices: dict[str, Any] = {}
    fluids: dict[str, Any] = {}
    for pos in layout_model.visco_positions():
        unit = getattr(layout_model, pos)
        default = getattr(defaults, unit.type) if unit.type in VISCO_TYPES else defaults.lsd_ss
        # device: explicit per position > layout unit > case-wide > vehicle default;
        # fluid: the same, then the default fluid of a device not taken from the vehicle
        dref, ddir, dfield = _first_source([
            (pos in devices_in, devices_in.get(pos), bd, f"devices.{pos}"),
            (bool(unit.device), unit.device, bd, f"layout.{pos}.device"),
            (case_device is not None, case_device, bd, "device"),
            (True, default.device, vdir, f"vehicle.default_devices.{unit.type}.device"),
        ])
        dev_from_vehicle = dfield.startswith("vehicle.")
        dev_raw, dev_file, dev_dir = _resolve_part(dref, "device", ddir, vfile if dev_from_vehicle else file,
                                                   dfield, _stack)
        fref, fdir, ffield = _first_source([
            (pos in fluids_in, fluids_in.get(pos), bd, f"fluids.{pos}"),
            (bool(unit.fluid), unit.fluid, bd, f"layout.{pos}.fluid"),
            (case_fluid is not None, case_fluid, bd, "fluid"),
            (not dev_from_vehicle and bool(dev_raw.get("default_fluid")), dev_raw.get("default_fluid"),
             dev_dir, "default_fluid"),
            (True, default.fluid, vdir, f"vehicle.default_devices.{unit.type}.fluid"),
        ])
        ffile = vfile if ffield.startswith("vehicle.") else dev_file if ffield == "default_fluid" else file
        fl_raw, _, _ = _resolve_part(fref, "fluid", fdir, ffile, ffield, _stack)
        devices[pos] = dev_raw
        fluids[pos] = fl_raw
    for key, table in (("devices", devices_in), ("fluids", fluids_in)):
        extra = sorted(set(table) - set(devices))
        if extra:
            raise InputError("the layout has no visco unit at this position", file=file, field=f"{key}.{extra[0]}")
    out["devices"] = devices
    out["fluids"] = fluids
    apply_overrides(out, late, file=file)
    return validate(CaseConfig, out, file=file)


def _flatten_case(data: Mapping, base_dir: Optional[Path], file: object,
                  stack: tuple[Path, ...]) -> tuple[dict, tuple[Path, ...]]:
    """Merge a case mapping's ``base`` chain into one mapping (overrides combined, own last).

    Returns the merged mapping and the reference stack extended by the files read.
    """
    data = dict(data)
    ref = data.pop("base")
    if not isinstance(ref, str):
        raise InputError("base must name a case file", file=file, field="base")
    path = resolve_ref(ref, "case", base_dir, file=file, field="base")
    stack = _stack_push(stack, path)
    parent = read_mapping(path)
    _check_kind(parent, "case", path, require=False)
    if "base" in parent:
        parent, stack = _flatten_case(parent, path.parent, path, stack)
    over = {**_pop_overrides(parent, path), **_pop_overrides(data, file)}
    merged = deep_merge(parent, data)
    merged["overrides"] = over
    return merged, stack


def load_case(path_or_dict: Union[PathLike, Mapping[str, Any]], base_dir: Optional[PathLike] = None,
              values: Optional[Mapping[str, Any]] = None) -> CaseConfig:
    """Load a case from a file path or a mapping (references resolved, overrides applied)."""
    if isinstance(path_or_dict, Mapping):
        return build_case(path_or_dict, base_dir, values=values, file="<input>")
    path = Path(path_or_dict)
    stack = _stack_push((), path)
    data = read_mapping(path)
    _check_kind(data, "case", path, require=False)
    return build_case(data, path.parent, values=values, file=path, _stack=stack)


def load_study(path: PathLike) -> StudyConfig:
    """Load a study file: the base case resolved and every matrix value checked."""
    p = Path(path)
    data = read_mapping(p)
    _check_kind(data, "study", p, require=False)
    return study_from_mapping(data, p.parent, p)


def study_from_mapping(data: Mapping[str, Any], base_dir: Optional[PathLike], file: object = "<input>") -> StudyConfig:
    """Build a StudyConfig from a mapping (``base`` a case file reference or an inline case)."""
    data = dict(data)
    bd = Path(base_dir) if base_dir is not None else None
    if "base" not in data:
        raise InputError("required field missing", file=file, field="base")
    base = data.pop("base")
    case_dir = bd
    if isinstance(base, str):
        case_path = resolve_ref(base, "case", bd, file=file, field="base")
        base_raw = read_mapping(case_path)
        _check_kind(base_raw, "case", case_path, require=False)
        if "base" in base_raw:
            base_raw, _ = _flatten_case(base_raw, case_path.parent, case_path, (case_path.resolve(),))
        case_dir, case_file = case_path.parent, case_path
    elif isinstance(base, Mapping):
        base_raw, case_file = dict(base), file
    else:
        raise InputError("base must be a case file reference or a mapping", file=file, field="base")
    try:
        base_case = build_case(base_raw, case_dir, file=case_file)
    except InputError as exc:
        if case_file is file and exc.field:
            exc = InputError(exc.problem, file=exc.file, field=f"base.{exc.field}")
        raise exc from None
    data["base"] = base_case
    data.setdefault("kind", "study")
    study = validate(StudyConfig, data, file=file)
    study._base_raw = base_raw
    study._base_dir = case_dir
    study._source = Path(file) if isinstance(file, (str, Path)) and file != "<input>" else None
    for key, vals in study.matrix.items():
        for i, value in enumerate(vals):
            try:
                if key in REF_KINDS and isinstance(value, (str, Mapping)):
                    # checked on its own too: the base layout may not use a device or fluid
                    _resolve_part(value, REF_KINDS[key], case_dir, case_file, key, ())
                build_case(base_raw, case_dir, values={key: value}, file=case_file)
            except InputError as exc:
                raise InputError(exc.problem, file=file, field=f"matrix.{key}[{i}]"
                                 + (f" ({exc.field})" if exc.field and exc.field != key else "")) from None
    return study


def load_any(path: PathLike):
    """Load any input file by its ``kind``: returns the validated model."""
    p = Path(path)
    data = read_mapping(p)
    kind = data.get("kind")
    if kind is None:
        raise InputError("missing 'kind' (vehicle, soil, fluid, device, case or study)", file=p, field="kind")
    if not isinstance(kind, str):
        raise InputError(f"kind must be text, got {kind!r}", file=p, field="kind")
    if kind in MODELS:
        raw = _raw_library_file(p, kind, ())
        return validate(MODELS[kind], raw, file=p)
    if kind == "case":
        return load_case(p)
    if kind == "study":
        return load_study(p)
    if kind == "tune":
        from awdcli.config.tuning import load_tune

        return load_tune(p)
    raise InputError(f"unknown kind {kind!r} (vehicle, soil, fluid, device, case, study or tune)", file=p, field="kind")


def input_dict(model) -> dict:
    """The model as input data (JSON types, no computed fields): valid input to its schema."""
    return model.model_dump(mode="json", round_trip=True)
