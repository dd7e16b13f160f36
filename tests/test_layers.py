"""Import rules between thrustdyn's layers, checked on the source with ``ast`` (every import
statement, including those inside functions).

Layers, bottom up: the floor (errors, units, netcdf, fingerprint, processes, progress, limits, lazy
and the package root);
lubricant -> pad -> bearing -> models (axial, lateral); solvers beside the physics (numerics on
MechanicalSystem / AxialForceLaw contracts: they import no physics). The models may use the
solvers (generic numerics, which import nothing above the floor, so no cycle can form).
parameter_sets are data: nothing of thrustdyn but errors and units. The case package builds
physics objects from case files and parameter sets; io, studies, plots and cli are on top and
unrestricted here. No physics or solver module imports parameter_sets, case, io, studies, cli
or plots.
"""

from __future__ import annotations

import ast
from pathlib import Path

import thrustdyn

FLOOR = frozenset({"", "errors", "units", "netcdf", "fingerprint", "processes", "progress",
                   "limits", "lazy"})
"""Modules below every layer ("" is the package root, thrustdyn/__init__.py)."""

ALLOWED: dict[str, frozenset[str]] = {
    "": FLOOR,
    "errors": FLOOR,
    "units": FLOOR,
    "netcdf": FLOOR,
    "fingerprint": FLOOR,
    "processes": FLOOR,
    "progress": FLOOR,
    "limits": FLOOR,
    "lazy": FLOOR,
    "lubricant": FLOOR,
    "pad": FLOOR | {"lubricant"},
    "bearing": FLOOR | {"pad", "lubricant"},
    "models": FLOOR | {"bearing", "pad", "lubricant", "solvers"},
    "solvers": FLOOR,
    "parameter_sets": frozenset({"errors", "units"}),
    "case": FLOOR | {"lubricant", "pad", "bearing", "models", "solvers", "parameter_sets"},
    "plots": FLOOR | {"lubricant", "pad", "bearing", "models", "solvers"},
}
"""Layer -> the layers its modules may import (besides their own). The plots draw results (the
physics' and the solvers' result classes, read back with their from_dataset), never the
studies or the CLI. Layers not listed (io, studies, cli) may import anything."""


def layer_of(module: str) -> str:
    """'thrustdyn.models.axial.chain' -> 'models'; 'thrustdyn' -> ''."""
    parts = module.split(".")
    return parts[1] if len(parts) > 1 else ""


def module_name(path: Path, root: Path) -> str:
    """Dotted module name of a source file under the package folder root."""
    rel = path.relative_to(root).with_suffix("")
    parts = [root.name, *rel.parts]
    if parts[-1] == "__init__":
        parts.pop()
    return ".".join(parts)


def imported_modules(path: Path, root: Path) -> list[tuple[int, str]]:
    """(line, absolute module name) of every import in a file that names the package."""
    package = root.name
    this = module_name(path, root)
    is_package = path.name == "__init__.py"
    found = []
    for node in ast.walk(ast.parse(path.read_text(), filename=str(path))):
        if isinstance(node, ast.Import):
            found += [(node.lineno, alias.name) for alias in node.names]
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = this.split(".")
                base = base if is_package else base[:-1]
                base = base[: len(base) - (node.level - 1)]
                module = ".".join(base + ([node.module] if node.module else []))
            else:
                module = node.module or ""
            found.append((node.lineno, module))
    return [(line, m) for line, m in found if m == package or m.startswith(package + ".")]


def layer_violations(root: Path) -> list[str]:
    """Every import that breaks :data:`ALLOWED` in the package folder root."""
    bad = []
    for path in sorted(root.rglob("*.py")):
        source = module_name(path, root)
        layer = layer_of(source)
        allowed = ALLOWED.get(layer)
        if allowed is None:
            continue
        for line, target in imported_modules(path, root):
            other = layer_of(target)
            if other != layer and other not in allowed:
                bad.append(f"{path.relative_to(root.parent)}:{line}: {layer or 'root'} "
                           f"imports {target}")
    return bad


def test_thrustdyn_layers_point_down():
    root = Path(thrustdyn.__file__).parent
    assert layer_violations(root) == []


def test_physics_and_solvers_never_import_the_upper_layers():
    upper = {"parameter_sets", "case", "io", "studies", "cli", "plots"}
    for layer in ("lubricant", "pad", "bearing", "models", "solvers"):
        assert not ALLOWED[layer] & upper
    assert not ALLOWED["solvers"] & {"lubricant", "pad", "bearing", "models"}
    assert ALLOWED["parameter_sets"] == {"errors", "units"}


def test_plots_never_import_the_studies_or_the_cli():
    assert not ALLOWED["plots"] & {"studies", "cli", "io", "case", "parameter_sets"}


def _write(root: Path, rel: str, text: str) -> None:
    path = root / rel
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(text)


def test_the_checker_finds_upward_imports(tmp_path):
    root = tmp_path / "thrustdyn"
    _write(root, "__init__.py", "from thrustdyn.errors import InputError\n")
    _write(root, "errors.py", "")
    _write(root, "lubricant/__init__.py", "")
    _write(root, "pad/__init__.py", "from .solver import x\n")
    _write(root, "pad/solver.py",
           "import numpy\nfrom thrustdyn.lubricant import oil\n\n"
           "def f():\n    from thrustdyn.bearing import curves  # upward, in a function\n")
    _write(root, "bearing/__init__.py", "from ..parameter_sets import BEARINGS\n")
    _write(root, "solvers/newton.py", "import thrustdyn.models.axial\n")
    _write(root, "parameter_sets/__init__.py", "from thrustdyn.netcdf import save_dataset\n")
    _write(root, "studies/x.py", "from thrustdyn.cli import main\n")  # on top: unrestricted
    _write(root, "plots/x.py", "from thrustdyn.studies.rig import points\n")
    bad = layer_violations(root)
    assert bad == [
        "thrustdyn/bearing/__init__.py:1: bearing imports thrustdyn.parameter_sets",
        "thrustdyn/pad/solver.py:5: pad imports thrustdyn.bearing",
        "thrustdyn/parameter_sets/__init__.py:1: parameter_sets imports thrustdyn.netcdf",
        "thrustdyn/plots/x.py:1: plots imports thrustdyn.studies.rig",
        "thrustdyn/solvers/newton.py:1: solvers imports thrustdyn.models.axial",
    ]


def module_cycles(root: Path) -> list[list[str]]:
    """Groups of modules of the package that import each other in a loop (strongly connected
    components of the import graph, function-level imports included). Imports of a package's
    ``__init__`` are left out: a package face re-exports its modules by design."""
    modules = {module_name(p, root): p for p in root.rglob("*.py") if p.name != "__init__.py"}
    graph = {m: {t for _, t in imported_modules(p, root) if t in modules and t != m}
             for m, p in modules.items()}
    index, low, stack, on_stack, groups = {}, {}, [], set(), []

    def visit(v):  # Tarjan's algorithm
        index[v] = low[v] = len(index)
        stack.append(v)
        on_stack.add(v)
        for w in graph[v]:
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on_stack:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            group = []
            while True:
                w = stack.pop()
                on_stack.discard(w)
                group.append(w)
                if w == v:
                    break
            if len(group) > 1:
                groups.append(sorted(group))

    for v in sorted(graph):
        if v not in index:
            visit(v)
    return sorted(groups)


def test_no_module_imports_itself_through_others():
    assert module_cycles(Path(thrustdyn.__file__).parent) == []


def test_the_cycle_checker_finds_a_loop(tmp_path):
    root = tmp_path / "thrustdyn"
    _write(root, "__init__.py", "")
    _write(root, "models/__init__.py", "from .a import x\nfrom .b import y\n")
    _write(root, "models/a.py", "from thrustdyn.models.b import y\n")
    _write(root, "models/b.py", "def f():\n    from thrustdyn.models.a import x\n")
    _write(root, "models/c.py", "from thrustdyn.models.a import x\n")
    assert module_cycles(root) == [["thrustdyn.models.a", "thrustdyn.models.b"]]
