"""Every module of rotclone_sim imports (the fast tier's guard against a broken import, and
what lets its coverage report see every module, run or not)."""

from __future__ import annotations

import importlib
import pkgutil
from pathlib import Path

import pytest

import rotclone_sim

PACKAGE = Path(rotclone_sim.__file__).parent


def _modules() -> list[str]:
    """Every module and package below rotclone_sim, except the ``__main__`` entry points
    (importing one runs the command)."""
    found = pkgutil.walk_packages(rotclone_sim.__path__, "rotclone_sim.")
    return sorted(m.name for m in found if m.name.rsplit(".", 1)[-1] != "__main__")


MODULES = _modules()


def test_the_walk_finds_every_source_file():
    """pkgutil sees each .py file of the checkout (a folder without ``__init__.py`` would
    hide its modules from the walk, and so from this test)."""
    files = {
        ".".join(("rotclone_sim", *p.relative_to(PACKAGE).with_suffix("").parts))
        for p in PACKAGE.rglob("*.py")
        if p.name != "__main__.py"
    }
    files = {f.removesuffix(".__init__") for f in files} - {"rotclone_sim"}
    assert files == set(MODULES)


@pytest.mark.parametrize("name", MODULES)
def test_module_imports(name):
    importlib.import_module(name)
