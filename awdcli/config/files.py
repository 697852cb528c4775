"""Reading YAML and TOML files into mappings, with errors that name the file and line."""

from __future__ import annotations

import copy
import hashlib
import re
import tomllib
from pathlib import Path
from typing import Any

import yaml

from awdcli.errors import InputError

EXTENSIONS = (".yaml", ".yml", ".toml")

# parsed mappings by (extension, content hash): a study reads the same library files for every
# case; a changed file is parsed again. Only valid mappings are kept; callers get copies.
_CACHE: dict[tuple[str, str], dict] = {}
_CACHE_SIZE = 256


#: Most values a YAML document may hold once its aliases are expanded: an alias repeats the
#: node it names, so a few hundred bytes of nested aliases can stand for billions of values.
MAX_YAML_VALUES = 1_000_000

#: Floats as YAML 1.2 writes them: the exponent sign is optional (``1.2e3``, ``1e6``, ``.5E-3``).
#: PyYAML resolves the YAML 1.1 forms only (``1.2e+3``) and would read ``1.2e3`` as text.
_FLOAT_12 = re.compile(r"^[-+]?(?:[0-9][0-9_]*(?:\.[0-9_]*)?|\.[0-9_]+)[eE][-+]?[0-9]+$")


class _UniqueKeyLoader(getattr(yaml, "CSafeLoader", yaml.SafeLoader)):  # type: ignore[misc]
    """Safe loader (the C parser when available) that rejects duplicate keys in a mapping and
    reads YAML 1.2 exponents (``1.2e3``) as numbers."""


_UniqueKeyLoader.add_implicit_resolver("tag:yaml.org,2002:float", _FLOAT_12, list("-+0123456789."))


def _construct_mapping(loader: _UniqueKeyLoader, node: yaml.MappingNode, deep: bool = False) -> dict:
    loader.flatten_mapping(node)
    out: dict = {}
    for key_node, value_node in node.value:
        key = loader.construct_object(key_node, deep=deep)
        if key in out:
            raise yaml.constructor.ConstructorError(
                None, None, f"duplicate key {key!r}", key_node.start_mark
            )
        out[key] = loader.construct_object(value_node, deep=deep)
    return out


_UniqueKeyLoader.add_constructor(yaml.resolver.BaseResolver.DEFAULT_MAPPING_TAG, _construct_mapping)


def parse_text(text: str, suffix: str, file: object) -> Any:
    """Parse YAML (``.yaml``/``.yml``) or TOML (``.toml``) text.

    Raises
    ------
    InputError
        On a syntax error, with the line number.
    """
    if suffix == ".toml":
        try:
            return tomllib.loads(text)
        except tomllib.TOMLDecodeError as exc:
            raise InputError(f"TOML syntax error: {exc}", file=file) from None
    try:
        loader = _UniqueKeyLoader(text)
        try:
            node = loader.get_single_node()
            if node is None:
                return None
            if _expanded_size(node) > MAX_YAML_VALUES:
                raise InputError(f"YAML aliases expand to more than {MAX_YAML_VALUES:,} values",
                                 file=file)
            return loader.construct_document(node)
        finally:
            loader.dispose()
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None) or getattr(exc, "context_mark", None)
        where = f" at line {mark.line + 1}, column {mark.column + 1}" if mark is not None else ""
        problem = getattr(exc, "problem", None) or str(exc)
        raise InputError(f"YAML syntax error{where}: {problem}", file=file) from None


def _expanded_size(root: yaml.Node) -> int:
    """Number of values of a composed YAML document with every alias expanded (counted, not built)."""
    sizes: dict[int, int] = {}
    pending: list[tuple[yaml.Node, bool]] = [(root, False)]
    while pending:  # post-order walk; an alias is the same node object reached twice
        node, children_done = pending.pop()
        if id(node) in sizes:
            continue
        if isinstance(node, yaml.ScalarNode):
            sizes[id(node)] = 1
            continue
        children = ([n for pair in node.value for n in pair] if isinstance(node, yaml.MappingNode)
                    else list(node.value))
        if children_done:
            sizes[id(node)] = 1 + sum(sizes.get(id(c), 0) for c in children)
        else:
            pending.append((node, True))
            pending.extend((c, False) for c in children if id(c) not in sizes)
    return sizes[id(root)]


def read_mapping(path: str | Path) -> dict[str, Any]:
    """Read a YAML or TOML file whose top level is a mapping.

    Raises
    ------
    InputError
        Missing or unreadable file, unknown extension, syntax error, or a top level that
        is not a mapping.
    """
    p = Path(path)
    suffix = p.suffix.lower()
    if not p.exists():
        raise InputError("file not found", file=p)
    if p.is_dir():
        raise InputError("is a folder, not a file", file=p)
    if not p.is_file():
        raise InputError("is not a regular file (a device, pipe or socket)", file=p)
    if suffix not in EXTENSIONS:
        raise InputError(f"unsupported file type {p.suffix or '(none)'!r}: use .yaml, .yml or .toml", file=p)
    try:
        text = p.read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as exc:
        raise InputError(f"cannot read file: {exc}", file=p) from None
    key = (suffix, hashlib.sha1(text.encode("utf-8")).hexdigest())
    if key in _CACHE:
        return copy.deepcopy(_CACHE[key])
    data = parse_text(text, suffix, p)
    if data is None:
        raise InputError("file is empty", file=p)
    if not isinstance(data, dict):
        raise InputError(f"top level must be a mapping of fields, not {type(data).__name__}", file=p)
    for name in data:
        if not isinstance(name, str):
            raise InputError(f"field names must be text, got {name!r}", file=p)
    if len(_CACHE) >= _CACHE_SIZE:
        _CACHE.pop(next(iter(_CACHE)))
    _CACHE[key] = copy.deepcopy(data)
    return data
