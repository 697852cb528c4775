"""Build hook: the wheel carries a copy of the data library.

A source checkout (and an editable install) reads the library from the repository's
``vehicles/``, ``soils/``, ``fluids/``, ``devices/`` and ``cases/`` folders; a wheel has no
repository beside it, so ``build_py`` copies their library files into the package as
``awdcli/library/<folder>/`` (see :func:`awdcli.config.library.library_root`).  Everything
else is configured in ``pyproject.toml``.
"""

import shutil
from pathlib import Path

from setuptools import setup
from setuptools.command.build_py import build_py

ROOT = Path(__file__).resolve().parent
LIBRARY_FOLDERS = ("vehicles", "soils", "fluids", "devices", "cases")
LIBRARY_SUFFIXES = (".yaml", ".yml", ".toml")


class BuildPyWithLibrary(build_py):
    """``build_py`` that also copies the library files into ``awdcli/library``."""

    def run(self):
        super().run()
        if getattr(self, "editable_mode", False):
            return  # an editable install reads the repository folders themselves
        library = Path(self.build_lib) / "awdcli" / "library"
        shutil.rmtree(library, ignore_errors=True)  # no file removed from the repository survives
        for folder in LIBRARY_FOLDERS:
            for src in sorted((ROOT / folder).glob("*")):
                if src.is_file() and src.suffix.lower() in LIBRARY_SUFFIXES:
                    dest = library / folder / src.name
                    self.mkpath(str(dest.parent))
                    self.copy_file(str(src), str(dest))


setup(cmdclass={"build_py": BuildPyWithLibrary})
