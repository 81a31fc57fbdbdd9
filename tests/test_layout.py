"""The package layout: the import rules of the data flow, read from the source."""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

PACKAGE = Path(__file__).resolve().parent.parent / "rotclone_sim"
FLOW = (
    "models",
    "kinematics",
    "motion",
    "planning",
    "physics",
    "sweep",
    "show",
    "authoring",
    "studies",
    "cli",
)
"""Subpackages in flow order; a subpackage may import only those before it."""
LIGHT = {
    "errors",
    "transforms",
    "constants",
    "glbackend",
    "progress",
    "runfolder",
    "pool",
    "jsonio",
    "writer",
    "rowfile",
    "interrupts",
    "provenance",
    "runlock",
}
"""Root modules that every subpackage may import (no MuJoCo)."""
FORBIDDEN = {
    "models": set(FLOW[1:]),
    "kinematics": set(FLOW[2:]),
    "motion": set(FLOW[3:]) | {"kinematics"},
    "planning": {"physics", "sweep", "show", "authoring", "studies", "cli"},
    "physics": {"sweep", "show", "authoring", "studies", "cli"},
    "sweep": {"physics", "show", "authoring", "studies", "cli"},
    "show": {"authoring", "studies", "cli"},
    "authoring": {"studies", "cli"},
    "studies": {"cli"},
}
"""What each subpackage must never import. ``motion`` reads demo files but never solves
kinematics (the scripted takes that need the Niryo IK live in ``authoring``); ``sweep``
plans only and runs no physics."""
CLI_MAY_IMPORT = {
    "rotclone_sim.errors",
    "rotclone_sim.glbackend",
    "rotclone_sim.cli",
    "rotclone_sim.studies",
}
"""The modules (and their submodules) the CLI may import: it parses, calls a study and
prints; every computation is a study's."""
REGISTRIES = {
    "rotclone_sim.kinematics": {"TRACKERS"},
    "rotclone_sim.planning": {"COSTS", "PLANNERS"},
    "rotclone_sim.sweep": {"BACKENDS"},
}
"""The registries the CLI's flags choose from (imported by name from their packages)."""


def _imports(path: Path) -> set[str]:
    """rotclone_sim modules imported by ``path`` (absolute imports, at any depth)."""
    out = set()
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
            if node.module.startswith("rotclone_sim"):
                out.add(node.module)
                out.update(f"{node.module}.{a.name}" for a in node.names)
        elif isinstance(node, ast.Import):
            out.update(a.name for a in node.names if a.name.startswith("rotclone_sim"))
    return out


def _subpackage(module: str) -> str | None:
    parts = module.split(".")
    return parts[1] if len(parts) > 1 and parts[1] in FLOW else None


@pytest.mark.parametrize("package", list(FORBIDDEN))
def test_subpackage_imports_follow_the_flow(package):
    broken = []
    for path in sorted((PACKAGE / package).rglob("*.py")):
        for module in _imports(path):
            if _subpackage(module) in FORBIDDEN[package]:
                broken.append(f"{path.relative_to(PACKAGE)} imports {module}")
    assert not broken, "\n".join(broken)


def _cli_imports(path: Path) -> list[tuple[str, tuple[str, ...]]]:
    """(module, names) of every rotclone_sim import of ``path`` (names: () for ``import``)."""
    out = []
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
            if node.module.startswith("rotclone_sim"):
                out.append((node.module, tuple(a.name for a in node.names)))
        elif isinstance(node, ast.Import):
            out += [(a.name, ()) for a in node.names if a.name.startswith("rotclone_sim")]
    return out


def _cli_breaks(path: Path) -> list[str]:
    broken = []
    for module, names in _cli_imports(path):
        allowed = any(module == m or module.startswith(m + ".") for m in CLI_MAY_IMPORT)
        if module == "rotclone_sim" and set(names) <= {"studies"}:
            allowed = True
        if module in REGISTRIES and names and set(names) <= REGISTRIES[module]:
            allowed = True
        if not allowed:
            broken.append(f"{path.name} imports {module} {list(names)}")
    return broken


def test_cli_imports_only_the_studies_and_the_registries():
    broken = [b for path in sorted((PACKAGE / "cli").rglob("*.py")) for b in _cli_breaks(path)]
    assert not broken, "\n".join(broken)


def test_cli_rule_reader_sees_study_logic_in_the_cli(tmp_path):
    """Negative control: a CLI module planning by itself, or taking more than a registry."""
    bad = tmp_path / "bad.py"
    bad.write_text(
        "from rotclone_sim.planning import PLANNERS, build_planner\n"
        "from rotclone_sim.show.plots import plot_plan\n"
        "from rotclone_sim.studies.plan import plan_slice\n"
    )
    assert _cli_breaks(bad) == [
        "bad.py imports rotclone_sim.planning ['PLANNERS', 'build_planner']",
        "bad.py imports rotclone_sim.show.plots ['plot_plan']",
    ]


def test_root_light_modules_import_no_subpackage():
    for name in LIGHT:
        imported = {_subpackage(m) for m in _imports(PACKAGE / f"{name}.py")} - {None}
        assert not imported, f"{name}.py imports {imported}"


def test_constants_import_only_the_standard_library():
    """``constants`` holds figures and paths for plots, CLI and models: it imports nothing
    but the standard library (no MuJoCo, no numpy, no other module of the package)."""
    import sys

    tree = ast.parse((PACKAGE / "constants.py").read_text())
    roots = {
        (n.module if isinstance(n, ast.ImportFrom) else a.name).split(".")[0]
        for n in ast.walk(tree)
        if isinstance(n, ast.Import | ast.ImportFrom)
        for a in (n.names if isinstance(n, ast.Import) else [n])
    }
    assert roots <= set(sys.stdlib_module_names) | {"__future__"}, roots


def test_rule_reader_sees_a_forbidden_import(tmp_path):
    """Negative control: the reader catches a planning module importing physics."""
    bad = tmp_path / "bad.py"
    bad.write_text("def f():\n    from rotclone_sim.physics.pickup import pickup\n")
    assert _subpackage(next(iter(_imports(bad)))) == "physics"


def test_every_subpackage_exports_what_it_lists():
    import importlib

    for package in FLOW:
        module = importlib.import_module(f"rotclone_sim.{package}")
        for name in getattr(module, "__all__", []):
            assert getattr(module, name) is not None, f"{package}.{name}"


MAX_MODULE_LINES = 400
MAX_FUNCTION_LINES = 80


def test_every_module_is_short_and_states_its_responsibility():
    too_long, undocumented = [], []
    for path in sorted(PACKAGE.rglob("*.py")):
        name = path.relative_to(PACKAGE).as_posix()
        text = path.read_text()
        if len(text.splitlines()) > MAX_MODULE_LINES:
            too_long.append(f"{name}: {len(text.splitlines())} lines")
        if not ast.get_docstring(ast.parse(text)):
            undocumented.append(name)
    assert not too_long and not undocumented, (too_long, undocumented)


def test_every_function_is_short():
    long = []
    for path in sorted(PACKAGE.rglob("*.py")):
        name = path.relative_to(PACKAGE).as_posix()
        for node in ast.walk(ast.parse(path.read_text())):
            if isinstance(node, ast.FunctionDef | ast.AsyncFunctionDef):
                lines = node.end_lineno - node.lineno + 1
                if lines > MAX_FUNCTION_LINES:
                    long.append(f"{name}: {node.name} {lines} lines")
    assert not long, long
