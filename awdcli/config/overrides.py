"""Dotted-path overrides of fields: ``{"tyre.inflation_pressure_front_bar": 1.0}``."""

from __future__ import annotations

from typing import Any, Mapping

from awdcli.errors import InputError


def set_path(data: dict, path: str, value: Any, file: object = None) -> None:
    """Set ``value`` at dotted ``path`` in nested dicts/lists ``data`` (in place).

    Missing intermediate mappings are created (the schema then rejects unknown names);
    list elements are addressed by integer segments (``gearbox.ratios.0``).

    Raises
    ------
    InputError
        Naming the path, when it is empty or descends into a value that is not a mapping
        or list, or a list index is out of range.
    """
    if not isinstance(path, str) or not path or any(not s for s in path.split(".")):
        raise InputError(f"bad override path {path!r}", file=file, field="overrides")
    parts = path.split(".")
    node: Any = data
    for i, seg in enumerate(parts):
        last = i == len(parts) - 1
        here = ".".join(parts[: i + 1])
        if isinstance(node, dict):
            if last:
                node[seg] = value
                return
            if seg not in node or node[seg] is None:
                node[seg] = {}
            node = node[seg]
        elif isinstance(node, list):
            try:
                idx = int(seg)
            except ValueError:
                raise InputError(f"override path: {seg!r} is not a list index", file=file, field=here) from None
            if not -len(node) <= idx < len(node):
                raise InputError(f"override path: index {idx} out of range (length {len(node)})", file=file, field=here)
            if last:
                node[idx] = value
                return
            node = node[idx]
        else:
            prev = ".".join(parts[:i])
            raise InputError(
                f"override path: {prev!r} is a value, not a section, so {seg!r} cannot be set",
                file=file,
                field=path,
            )


def apply_overrides(data: dict, overrides: Mapping[str, Any] | None, file: object = None) -> dict:
    """Apply every override to ``data`` in place and return it.

    Raises
    ------
    InputError
        When ``overrides`` is not a mapping, or a path is bad.
    """
    if overrides is None:
        return data
    if not isinstance(overrides, Mapping):
        raise InputError("must be a mapping of dotted.path: value", file=file, field="overrides")
    for path, value in overrides.items():
        set_path(data, str(path), value, file=file)
    return data


def get_path(node: Any, path: str) -> Any:
    """The value at dotted ``path`` in a validated model or nested dicts/lists.

    Model attributes count only when they are declared fields (not computed ones), so a path
    that reads here can also be set as an override.

    Raises
    ------
    KeyError
        Naming the first segment that does not exist.
    """
    parts = path.split(".")
    for i, seg in enumerate(parts):
        here = ".".join(parts[: i + 1])
        if isinstance(node, dict):
            if seg not in node:
                raise KeyError(here)
            node = node[seg]
        elif isinstance(node, list):
            try:
                node = node[int(seg)]
            except (ValueError, IndexError):
                raise KeyError(here) from None
        elif hasattr(type(node), "model_fields") and seg in type(node).model_fields:
            node = getattr(node, seg)
        else:
            raise KeyError(here)
    return node


def paths_overlap(a: str, b: str) -> bool:
    """True when dotted paths ``a`` and ``b`` are equal or one contains the other
    (``soil`` and ``soil.n``), segment by segment."""
    pa, pb = a.split("."), b.split(".")
    n = min(len(pa), len(pb))
    return pa[:n] == pb[:n]
