"""The data library: where library names (``defender110``, ``clay``, ``lsd2``) are found.

The library root is ``$AWDCLI_LIBRARY`` when set; else the copy a wheel carries
(``awdcli/library``, made by the build); else the repository root (the parent of the
``awdcli`` package folder, for a source checkout or an editable install). A name of kind K
resolves to
``<root>/<folder of K>/<name>.(yaml|yml|toml)``. A reference with a path separator or a file
extension is a path, relative to the file that contains it (or to the current folder).
"""

from __future__ import annotations

import os
from pathlib import Path

from awdcli.config.files import EXTENSIONS
from awdcli.errors import InputError

FOLDERS: dict[str, str] = {
    "vehicle": "vehicles",
    "soil": "soils",
    "fluid": "fluids",
    "device": "devices",
    "case": "cases",
    "study": "studies",
}


def library_root() -> Path:
    """The library root folder."""
    env = os.environ.get("AWDCLI_LIBRARY")
    if env:
        return Path(env).expanduser()
    package = Path(__file__).resolve().parent.parent
    packaged = package / "library"
    if packaged.is_dir():
        return packaged
    return package.parent


def where_library() -> str:
    """The library root, with how it was chosen, for messages about an empty library."""
    env = os.environ.get("AWDCLI_LIBRARY")
    root = library_root()
    if env:
        return f"{root} (from AWDCLI_LIBRARY)"
    return f"{root} (set AWDCLI_LIBRARY to a folder with vehicles/, soils/, fluids/, devices/)"


def list_names(kind: str) -> list[str]:
    """Library names of ``kind`` (``vehicle``, ``soil``, ``fluid``, ``device`` ...), sorted."""
    folder = library_root() / FOLDERS[kind]
    if not folder.is_dir():
        return []
    names = {p.stem for p in folder.iterdir() if p.is_file() and p.suffix.lower() in EXTENSIONS}
    return sorted(names, key=lambda s: (s.lower(), s))


def is_path_ref(ref: str) -> bool:
    """True when ``ref`` is written as a path rather than a library name."""
    return "/" in ref or "\\" in ref or Path(ref).suffix.lower() in EXTENSIONS


def resolve_ref(ref: str, kind: str, base_dir: Path | None = None, file: object = None, field: str | None = None) -> Path:
    """Resolve a library name or a path to an existing file.

    Raises
    ------
    InputError
        Unknown library name or missing file (naming ``file`` and ``field`` of the reference).
    """
    if not isinstance(ref, str) or not ref.strip():
        raise InputError(f"expected a {kind} name or path, got {ref!r}", file=file, field=field)
    ref = ref.strip()
    if is_path_ref(ref):
        p = Path(ref).expanduser()
        if not p.is_absolute():
            p = (base_dir or Path.cwd()) / p
        if not p.is_file():
            raise InputError(f"{kind} file not found: {p}", file=file, field=field)
        return p
    folder = library_root() / FOLDERS[kind]
    for ext in EXTENSIONS:
        p = folder / f"{ref}{ext}"
        if p.is_file():
            return p
    names = list_names(kind)
    if not names:
        raise InputError(f"unknown {kind} {ref!r}: the library has no {FOLDERS[kind]}: {where_library()}",
                         file=file, field=field)
    raise InputError(f"unknown {kind} {ref!r} (library {kind}s: {', '.join(names)})", file=file, field=field)
