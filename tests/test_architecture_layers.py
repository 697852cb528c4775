"""The package's layers import only downwards (docs/architecture.md).

config -> physics (terra, visco, vehicle; drivetrain, which composes visco devices) -> sim
-> manoeuvres, metrics -> study -> sample, tune -> cli.  Foundation modules (errors, outputs,
fit_statistics, kernels) sit below everything.  Physics packages do not import each other, except
the drivetrain, which builds the visco-lock devices into the driveline.
"""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

import awdcli

ROOT = Path(awdcli.__file__).parent

LAYER = {
    "errors": 0, "outputs": 0, "fit_statistics": 0, "kernels": 0, "__init__": 0,
    "config": 1,
    "terra": 2, "visco": 2, "vehicle": 2, "drivetrain": 2,
    "sim": 3,
    "manoeuvres": 4, "metrics": 4,
    "study": 5,
    "sample": 6,
    "tune": 6,
    "cli": 7, "__main__": 7,
}
#: Imports between packages of the same layer that the architecture allows.
SIDEWAYS = {("drivetrain", "visco"), ("__main__", "cli")}


def _imports(path: Path):
    for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
        if isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
            yield node.lineno, node.module
        elif isinstance(node, ast.Import):
            for a in node.names:
                yield node.lineno, a.name


def _package(module: str) -> str | None:
    parts = module.split(".")
    if parts[0] != "awdcli" or len(parts) < 2:
        return None
    return parts[1]


MODULES = sorted(ROOT.rglob("*.py"))


def test_every_module_has_a_layer():
    for p in MODULES:
        top = p.relative_to(ROOT).parts[0].removesuffix(".py")
        assert top in LAYER, f"{p} belongs to no layer"


@pytest.mark.parametrize("path", MODULES, ids=lambda p: str(p.relative_to(ROOT)))
def test_imports_go_downwards(path):
    top = path.relative_to(ROOT).parts[0].removesuffix(".py")
    bad = []
    for line, module in _imports(path):
        pkg = _package(module)
        if pkg is None or pkg == top:
            continue
        mine, theirs = LAYER[top], LAYER.get(pkg, 0)
        if theirs > mine or (theirs == mine and (top, pkg) not in SIDEWAYS):
            bad.append(f"line {line}: {module}")
    assert not bad, f"{path.relative_to(ROOT)} imports upwards or sideways: {bad}"
