"""``awdcli list`` and ``awdcli show``: the data library and fully resolved SI parameters."""

from __future__ import annotations

import sys
from enum import Enum

import typer
import yaml

from awdcli.cli.contract import handle_errors, print_json
from awdcli.errors import InputError

LIST_HELP = """List the library: vehicles, soils, fluids, devices, layouts or manoeuvres; or the metrics a study may request or rate.

One name per line; `--format json` gives names with descriptions and files. The library is the repository's folders, or $AWDCLI_LIBRARY when set. `metrics` shows each metric with its unit, description and the manoeuvres whose default metrics include it.

Example: awdcli list soils --format json
"""

SHOW_HELP = """Show the fully resolved parameters of a library item (or a file), SI values included.

Prints YAML (or JSON with `--format json`): every field as written (thesis units where the field name says so) and its SI counterpart (fields named with SI units), so you can see exactly what the models use. NAME is a library name or a path; for `layout` a layout code, for `manoeuvre` a manoeuvre type (its defaults).

Example: awdcli show vehicle defender110
"""


class Format(str, Enum):
    text = "text"
    json = "json"


class ListKind(str, Enum):
    vehicles = "vehicles"
    soils = "soils"
    fluids = "fluids"
    devices = "devices"
    layouts = "layouts"
    manoeuvres = "manoeuvres"
    metrics = "metrics"


class ShowKind(str, Enum):
    vehicle = "vehicle"
    soil = "soil"
    fluid = "fluid"
    device = "device"
    layout = "layout"
    manoeuvre = "manoeuvre"
    case = "case"


def _entries(kind: ListKind) -> list[dict]:
    from awdcli.config import MANOEUVRE_TYPES, NAMED_LAYOUTS, library_root, list_names, resolve_ref
    from awdcli.config.files import read_mapping

    if kind is ListKind.layouts:
        return [{"name": k, "description": v} for k, v in NAMED_LAYOUTS.items()]
    if kind is ListKind.metrics:
        from awdcli.metrics.registry import catalogue

        return catalogue()
    if kind is ListKind.manoeuvres:
        return [{"name": k, "description": (cls.__doc__ or "").strip().splitlines()[0]}
                for k, cls in MANOEUVRE_TYPES.items()]
    single = kind.value[:-1]
    out = []
    for name in list_names(single):
        path = resolve_ref(name, single)
        try:
            desc = str(read_mapping(path).get("description", ""))
        except InputError:
            desc = "(invalid file: run awdcli validate)"
        out.append({"name": name, "description": desc, "file": str(path.relative_to(library_root()))
                    if path.is_relative_to(library_root()) else str(path)})
    return out


def _resolve(kind: ShowKind, name: str):
    """The validated model ``show`` prints; a bad NAME is reported as from the command line."""
    try:
        return _resolve_model(kind, name)
    except InputError as exc:
        if exc.file == "<input>":
            raise InputError(exc.problem, file="<command line>", field=exc.field or kind.value) from None
        raise


def _resolve_model(kind: ShowKind, name: str):
    from pydantic import TypeAdapter, ValidationError

    from awdcli import config
    from awdcli.config.schemas.manoeuvre import MANOEUVRE_TYPES, Manoeuvre
    from awdcli.config.validation import validate

    if kind is ShowKind.vehicle:
        return config.load_vehicle(name)
    if kind is ShowKind.soil:
        return config.load_soil(name)
    if kind is ShowKind.fluid:
        return config.load_fluid(name)
    if kind is ShowKind.device:
        return config.load_device(name)
    if kind is ShowKind.case:
        return config.load_case(name)
    if kind is ShowKind.layout:
        return validate(config.LayoutConfig, name, file="<command line>", prefix="layout")
    if name not in MANOEUVRE_TYPES:
        raise InputError(f"unknown manoeuvre type {name!r} (types: {', '.join(MANOEUVRE_TYPES)})",
                         file="<command line>", field="manoeuvre")
    try:
        return TypeAdapter(Manoeuvre).validate_python({"type": name, **({"duration_s": 10.0} if name == "custom" else {})})
    except ValidationError as exc:  # pragma: no cover - defaults are valid
        raise InputError(str(exc), file="<command line>") from None


class _Dumper(yaml.SafeDumper):
    """Lists of plain numbers in flow style, everything else in block style."""


def _represent_list(dumper: yaml.SafeDumper, data: list):
    flow = all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in data)
    return dumper.represent_sequence("tag:yaml.org,2002:seq", data, flow_style=flow)


_Dumper.add_representer(list, _represent_list)


def _tidy(value):
    """Round binary noise of unit conversions (0.39442000000000005) to 12 significant digits."""
    if isinstance(value, float):
        return float(f"{value:.12g}")
    if isinstance(value, dict):
        return {k: _tidy(v) for k, v in value.items()}
    if isinstance(value, list):
        return [_tidy(v) for v in value]
    return value


def to_yaml(data) -> str:
    """YAML text of ``data`` for people: numbers to 12 significant digits, numeric lists inline."""
    return yaml.dump(_tidy(data), Dumper=_Dumper, sort_keys=False, allow_unicode=True, width=100)


def register(app: typer.Typer) -> None:
    """Add the ``list`` and ``show`` commands to ``app``."""

    @app.command("list", help=LIST_HELP)
    @handle_errors
    def list_cmd(
        kind: ListKind = typer.Argument(..., help="What to list."),
        fmt: Format = typer.Option(Format.text, "--format", help="Output format."),
    ) -> None:
        entries = _entries(kind)
        if not entries and kind.value in ("vehicles", "soils", "fluids", "devices"):
            from awdcli.config.library import where_library

            typer.echo(f"note: the library has no {kind.value}: {where_library()}", err=True)
        if fmt is Format.json:
            print_json(entries)
            return
        if kind is ListKind.metrics:
            width = max(len(e["name"]) for e in entries)
            uwidth = max(len(e["unit"]) for e in entries) + 2
            for e in entries:
                typer.echo(f"{e['name']:<{width}}  {'[' + e['unit'] + ']':<{uwidth}}  {e['description']} "
                           f"(manoeuvres: {', '.join(e['manoeuvres']) or 'any'})")
            return
        for e in entries:
            typer.echo(e["name"])

    @app.command("show", help=SHOW_HELP)
    @handle_errors
    def show_cmd(
        kind: ShowKind = typer.Argument(..., help="Kind of item."),
        name: str = typer.Argument(..., help="Library name, path, layout code or manoeuvre type."),
        fmt: Format = typer.Option(Format.text, "--format", help="Output format."),
    ) -> None:
        model = _resolve(kind, name)
        data = model.model_dump(mode="json")
        if fmt is Format.json:
            print_json(data)
            return
        sys.stdout.write(f"# {kind.value} {name}: fields as written and their SI counterparts\n")
        sys.stdout.write(to_yaml(data))
