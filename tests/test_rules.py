"""The checkable rules of docs/architecture.md, checked on the package source with ``ast``.

* **No inline unit conversions** (:func:`unit_conversion_violations`): outside
  ``thrustdyn/units.py`` no expression of the package converts a quantity's unit. Flagged:

  - the literal ``273.15`` (°C ↔ K; ``units.celsius_to_kelvin`` / ``kelvin_to_celsius``);
  - a product or quotient by a power-of-ten or time factor, :data:`CONVERSION_FACTORS`
    (1e±3, 1e±5, 1e±6, 1e±9, 60, 3600 and their inverses: m ↔ mm/µm, N ↔ kN, Pa ↔ bar/MPa,
    s ↔ min, rpm ↔ Hz), applied to a quantity whose name carries a unit (:func:`unit_of`:
    ``1e-3 * misalignment_mrad``, ``summary["min_film_um"] * 1e-6``, ``speed_rpm / 60``) or
    to a value formatted as it is (``f"{1e6 * h:.3g} µm"``);
  - 2π times a quantity (Hz → rad/s; the whole product chain, ``2 * np.pi * f``,
    ``speed * 2.0 * math.pi / 60``, ``math.tau * f``) and a quotient by 2π or by 2 then π
    (rad/s → Hz); π/30, 30/π (rpm ↔ rad/s) and π/180, 180/π (degrees);
  - the library's degree conversions (``math.radians``, ``np.degrees``, ``np.deg2rad`` ...):
    ``units.deg_to_rad`` / ``rad_to_deg`` give the same bits.

  Not flagged, because they are maths, not a change of unit: 2π·k/N (a product by 2π that is
  then divided by anything but 60: a fraction of a turn, the Fourier and pad-pitch angles),
  2π alone (``np.linspace(0, 2 * np.pi, n)``), a factor inside a comparison (a tolerance,
  ``abs(dx) <= 1e-6 * clearance_m``), keyword values (``rtol=1e-6``), sums (``x + 1e-9``),
  exponents (``10 ** 6``) and factors on a value whose name carries no unit (``1e-9 * cl``, a
  step): the last is also how a conversion of an unnamed value escapes, which syntax cannot
  see; review keeps that rule. A product that matches but is maths carries the marker comment
  :data:`MARKER` on its line, followed by the reason (none does today).
* **Temperatures inside are kelvin**: the only Celsius names (``*_C``) of the physics and
  solver layers (lubricant, pad, bearing, models, solvers) are inputs that their source states
  in °C and the messages that quote them (:data:`CELSIUS_DATA`: the oil's data-sheet
  temperatures, the pad options' wall temperature, the design limit), each converted by
  ``thrustdyn.units`` where it is used; none in bearing, models and solvers.
* **No upward imports**: tests/test_layers.py; here in addition, plots never import studies
  or cli.
* **One modal engine**: no module but ``solvers/linear.py`` calls an eigenvalue solver
  (numpy / scipy ``eig``, ``eigh``, ``eigvals``, ``eigvalsh``, sparse ``eigs`` / ``eigsh``,
  ...), except the eigenvalue problems that are not a system's linear modes, declared with
  their reason in :data:`NOT_MODES` (Floquet multipliers, a static tilt-stability check).

There is no list of exceptions: a violation anywhere in the package fails its test.
"""

from __future__ import annotations

import ast
import math
from pathlib import Path

import thrustdyn
from thrustdyn.units import split_unit_suffix

ROOT = Path(thrustdyn.__file__).parent

MARKER = "# not a unit conversion:"
"""Per-line marker of a justified product that matches the conversion rule but is maths (say
why after the colon)."""

CONVERSION_FACTORS = frozenset({1e3, 1e-3, 1e5, 1e-5, 1e6, 1e-6, 1e9, 1e-9, 60.0, 1 / 60.0,
                                3600.0, 1 / 3600.0})
"""Factors that change a unit when a quantity is multiplied or divided by them."""

DEGREE_FACTORS = (30.0, 180.0)
"""π/30 (rpm -> rad/s) and π/180 (degree -> rad)."""

ANGLE_FUNCTIONS = {("math", "radians"), ("math", "degrees"), ("np", "radians"),
                   ("np", "degrees"), ("np", "deg2rad"), ("np", "rad2deg"),
                   ("numpy", "deg2rad"), ("numpy", "rad2deg")}
"""Library degree <-> radian conversions (``units.deg_to_rad`` / ``rad_to_deg`` give the same bits)."""

PI_NAMES = {("np", "pi"), ("numpy", "pi"), ("math", "pi"), ("scipy", "pi")}
TAU_NAMES = {("np", "tau"), ("math", "tau")}




def _number(node) -> float | None:
    if isinstance(node, ast.Constant) and isinstance(node.value, (int, float)) \
            and not isinstance(node.value, bool):
        return float(node.value)
    if isinstance(node, ast.UnaryOp) and isinstance(node.op, ast.USub):
        value = _number(node.operand)
        return None if value is None else -value
    return None


def _attribute(node) -> tuple[str, str] | None:
    if isinstance(node, ast.Attribute) and isinstance(node.value, ast.Name):
        return node.value.id, node.attr
    return None


def _is_pi(node) -> bool:
    return _attribute(node) in PI_NAMES or (isinstance(node, ast.Name) and node.id == "pi")


def is_two_pi(node) -> bool:
    """``2 * np.pi``, ``np.pi * 2``, ``2.0 * math.pi``, ``math.tau``, ``np.pi + np.pi``."""
    if _attribute(node) in TAU_NAMES:
        return True
    if isinstance(node, ast.BinOp) and isinstance(node.op, ast.Mult):
        return (_number(node.left) == 2.0 and _is_pi(node.right)) or \
            (_is_pi(node.left) and _number(node.right) == 2.0)
    return False


def _is_conversion_factor(node) -> bool:
    value = _number(node)
    return value is not None and any(math.isclose(abs(value), f, rel_tol=1e-12)
                                     for f in CONVERSION_FACTORS)


def unit_of(node) -> str:
    """The unit an expression's name carries (``speed_rpm`` -> "rpm", ``s.probe_radius_mm``,
    ``summary["min_film_um"]``; a product or quotient: its first operand with one), else ""."""
    if isinstance(node, ast.Name):
        return split_unit_suffix(node.id)[1]
    if isinstance(node, ast.Attribute):
        return split_unit_suffix(node.attr)[1]
    if isinstance(node, ast.Subscript):
        key = node.slice
        if isinstance(key, ast.Constant) and isinstance(key.value, str):
            return split_unit_suffix(key.value)[1]
        return unit_of(node.value)
    if isinstance(node, ast.Call) and isinstance(node.func, ast.Name) \
            and node.func.id in ("float", "abs", "int") and node.args:
        return unit_of(node.args[0])
    if isinstance(node, ast.BinOp) and isinstance(node.op, (ast.Mult, ast.Div)):
        return unit_of(node.left) or unit_of(node.right)
    if isinstance(node, ast.UnaryOp):
        return unit_of(node.operand)
    return ""


def _factors(node) -> list:
    """The factors of a product chain ``a * b * c`` (one factor if not a product)."""
    if isinstance(node, ast.BinOp) and isinstance(node.op, ast.Mult):
        return _factors(node.left) + _factors(node.right)
    return [node]


def _has_two_pi(factors) -> bool:
    numbers = [_number(f) for f in factors]
    return any(_attribute(f) in TAU_NAMES or is_two_pi(f) for f in factors) or \
        (2.0 in numbers and any(_is_pi(f) for f in factors))


def _inside(node, kinds) -> bool:
    while node is not None:
        if isinstance(node, kinds):
            return True
        node = getattr(node, "_parent", None)
    return False


def _conversion(node: ast.BinOp) -> str | None:
    """The conversion an arithmetic node writes inline, or None."""
    if not isinstance(node.op, (ast.Mult, ast.Div)):
        return None
    parent = getattr(node, "_parent", None)
    left, right = node.left, node.right
    # a power-of-ten or time factor applied to a quantity that names its unit, or printed
    for factor, other in ((right, left), (left, right)):
        if factor is left and isinstance(node.op, ast.Div):
            continue
        if _is_conversion_factor(factor) and not _is_conversion_factor(other):
            shown = isinstance(parent, ast.FormattedValue)
            if (unit_of(other) or shown) and not _inside(node, ast.Compare):
                op = "*" if isinstance(node.op, ast.Mult) else "/"
                return f"{op} {_number(factor):g} on {unit_of(other) or 'a printed value'}"
    # pi/30, 30/pi, pi/180, 180/pi
    if isinstance(node.op, ast.Div):
        numerator = _factors(left)
        if (any(_is_pi(f) for f in numerator) and _number(right) in DEGREE_FACTORS) or \
                (any(_number(f) in DEGREE_FACTORS for f in numerator) and _is_pi(right)):
            return "π/30 or π/180 (rpm or degrees)"
    # x / (2 pi), x / 2 / pi: rad/s -> Hz
    if isinstance(node.op, ast.Div) and (_attribute(right) in TAU_NAMES or is_two_pi(right)):
        return "/ 2π (rad/s -> Hz)"
    if isinstance(node.op, ast.Div) and _is_pi(right) and isinstance(left, ast.BinOp) \
            and isinstance(left.op, ast.Div) and _number(left.right) == 2.0:
        return "/ 2 / π (rad/s -> Hz)"
    # 2π times a quantity (the whole product chain, once): Hz -> rad/s, or rpm -> rad/s when
    # divided by 60; 2π·k/N (divided by anything else) is a fraction of a turn
    if isinstance(node.op, ast.Mult) and not (isinstance(parent, ast.BinOp)
                                             and isinstance(parent.op, ast.Mult)):
        factors = _factors(node)
        if len(factors) > 2 and _has_two_pi(factors) or \
                len(factors) == 2 and any(_attribute(f) in TAU_NAMES for f in factors):
            if isinstance(parent, ast.BinOp) and isinstance(parent.op, ast.Div) \
                    and parent.left is node:
                if _number(parent.right) == 60.0:
                    return "2π · n / 60 (rpm -> rad/s)"
                return None
            return "2π · x (Hz -> rad/s)"
    return None


def unit_conversion_violations(root: Path) -> list[str]:
    """``file:line: what`` for every inline unit conversion of the package folder root."""
    bad = []
    for path in sorted(root.rglob("*.py")):
        rel = path.relative_to(root).as_posix()
        if rel == "units.py":
            continue
        text = path.read_text()
        lines = text.splitlines()
        tree = ast.parse(text, filename=str(path))
        for parent in ast.walk(tree):
            for child in ast.iter_child_nodes(parent):
                child._parent = parent
        for node in ast.walk(tree):
            what = None
            if isinstance(node, ast.Constant) and isinstance(node.value, float) \
                    and math.isclose(abs(node.value), 273.15, rel_tol=1e-12):
                what = "273.15 (°C <-> K)"
            elif isinstance(node, ast.BinOp):
                what = _conversion(node)
            elif isinstance(node, ast.Call) and _attribute(node.func) in ANGLE_FUNCTIONS:
                what = ".".join(_attribute(node.func)) + " (degrees <-> rad)"
            if what is None:
                continue
            if MARKER in lines[node.lineno - 1] or MARKER in lines[getattr(node, "end_lineno", node.lineno) - 1]:
                continue
            bad.append(f"{rel}:{node.lineno}: {what}")
    first = {}
    for line in bad:  # one finding per line (2π·n/60 is also a quotient by 60)
        rel, number, _ = line.split(":", 2)
        first.setdefault((rel, int(number)), line)
    return [first[k] for k in sorted(first)]


def test_no_inline_unit_conversions():
    assert unit_conversion_violations(ROOT) == []


def _write(root: Path, rel: str, text: str) -> None:
    path = root / rel
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(text)


def test_the_conversion_checker_finds_conversions_and_spares_maths(tmp_path):
    root = tmp_path / "thrustdyn"
    _write(root, "units.py", "ZERO_CELSIUS_K = 273.15\ndef f(x_mm):\n    return x_mm * 1e-3\n")
    _write(root, "bad.py", "\n".join([
        "import math, numpy as np",
        "t_K = t_C + 273.15",                                  # 2
        "x_m = 1e-6 * clearance_um",                           # 3
        "f = case['load_kN'] * 1e3",                           # 4
        "omega = 2 * np.pi * f_Hz",                            # 5
        "f = omega / (2.0 * math.pi)",                         # 6
        "w = speed_rpm * 2.0 * math.pi / 60.0",                # 7
        "w = speed * np.pi / 30",                              # 8
        "print(f'{1e6 * h:.3g} um')",                          # 9
        "f = lam.imag / 2 / np.pi",                            # 10
        "w = math.tau * f",                                    # 11
        "a = angle * 180 / np.pi",                             # 12
        "n = omega_rad_s * 60",                                # 13
        "b = math.radians(pad_angle_deg)",                     # 14
    ]) + "\n")
    _write(root, "good.py", "\n".join([
        "import math, numpy as np",
        "theta = 2 * np.pi * k / n_pads",                      # a fraction of a turn
        "grid = np.linspace(0.0, 2 * np.pi, 33)",
        "phase = 2.0 * math.pi * np.arange(n) / n",
        "eps = 1e-9 * cl",                                     # a step, no unit in the name
        "ok = abs(x - half) <= 1e-6 * bearing.clearance_m",    # a tolerance, compared
        "r = solve(f, rtol=1e-6)",
        "big = 10 ** 6",
        "tol = 1e-6 * scale_m  # not a unit conversion: a tolerance of the scale",
    ]) + "\n")
    found = unit_conversion_violations(root)
    assert [line.split(":")[0] for line in found] == ["bad.py"] * 13
    assert [int(line.split(":")[1]) for line in found] == list(range(2, 15))


# -- temperatures --------------------------------------------------------------------------------
PHYSICS_LAYERS = ("lubricant", "pad", "bearing", "models", "solvers")

CELSIUS_DATA = {
    "t1_C", "t2_C",                 # lubricant: the data sheet's viscosity temperatures
    "validity_range_C",             # lubricant: the law's trusted range, for messages
    "lo_C", "hi_C", "cold_C", "hot_C",  # lubricant: those messages' locals
    "wall_temperature_C",           # pad: the PadSolverOptions input (converted where read)
    "max_temperature_C", "t_max_C",  # pad: DesignLimits input and its message
}
"""Every Celsius name of the physics and solver layers: inputs as their user writes them and
the messages that quote them. Each is converted by ``thrustdyn.units`` before a computation."""


def celsius_names(root: Path) -> dict[str, list[str]]:
    """Celsius name (``*_C``) -> the ``file:line`` of the physics and solver layers using it."""
    found: dict[str, list[str]] = {}
    for layer in PHYSICS_LAYERS:
        for path in sorted((root / layer).rglob("*.py")):
            for node in ast.walk(ast.parse(path.read_text(), filename=str(path))):
                name = (node.id if isinstance(node, ast.Name) else
                        node.attr if isinstance(node, ast.Attribute) else
                        node.arg if isinstance(node, (ast.arg, ast.keyword)) and node.arg else
                        node.name if isinstance(node, ast.FunctionDef) else None)
                if name and name.endswith("_C"):
                    found.setdefault(name, []).append(
                        f"{path.relative_to(root).as_posix()}:{node.lineno}")
    return found


def test_temperatures_inside_are_kelvin():
    found = celsius_names(ROOT)
    assert set(found) <= CELSIUS_DATA, {k: v for k, v in found.items() if k not in CELSIUS_DATA}
    assert not any(where.startswith(("models/", "solvers/", "bearing/"))
                   for places in found.values() for where in places)


# -- imports -------------------------------------------------------------------------------------
def _imports(path: Path) -> list[tuple[int, str]]:
    found = []
    for node in ast.walk(ast.parse(path.read_text(), filename=str(path))):
        if isinstance(node, ast.Import):
            found += [(node.lineno, alias.name) for alias in node.names]
        elif isinstance(node, ast.ImportFrom):
            if node.level:  # plots' relative imports stay inside plots unless they climb
                module = "thrustdyn." + (node.module or "") if node.level > 1 else "thrustdyn.plots"
            else:
                module = node.module or ""
            found.append((node.lineno, module))
    return found


def plots_importing_the_top(root: Path) -> dict[str, list[str]]:
    """Plot module -> the studies / cli modules it imports (every import, in functions too)."""
    found: dict[str, list[str]] = {}
    for path in sorted((root / "plots").rglob("*.py")):
        for _, module in _imports(path):
            if module.startswith(("thrustdyn.studies", "thrustdyn.cli")):
                found.setdefault(path.relative_to(root).as_posix(), []).append(module)
    return found


def test_plots_never_import_studies_or_cli():
    found = plots_importing_the_top(ROOT)
    assert not found, found


# -- one modal engine ----------------------------------------------------------------------------
EIGENVALUE_SOLVERS = frozenset({"eig", "eigh", "eigvals", "eigvalsh", "eigs", "eigsh",
                                "eig_banded", "eigvals_banded", "eigh_tridiagonal",
                                "eigvalsh_tridiagonal", "lobpcg", "schur", "qz", "ordqz"})
"""numpy.linalg, scipy.linalg and scipy.sparse.linalg functions that compute eigenvalues."""

MODAL_ENGINE = "solvers/linear.py"

NOT_MODES = {
    "solvers/stability.py": "Floquet multipliers (eigenvalues of monodromy matrices) and "
                            "Hill's exponents of a periodic solution, and the one "
                            "diagonalisation of the condensed monodromy's linear part",
    "solvers/product_spectrum.py": "Floquet multipliers: the eigenvalues of a product of "
                                   "step matrices, cluster by cluster of its periodic Schur "
                                   "form",
    "solvers/periodic_branch.py": "Floquet multipliers and vectors of period-k orbits "
                                  "(eigenvalues of monodromy matrices, issue 21)",
    "models/pad_stability/operating_point.py": "tilt_stable: the signs of the eigenvalues of "
                                               "a pad's 2×2 tilt stiffness (static stability)",
    "pad/dynamics.py": "InletStripLag.time_constant_s: the slowest lag of a starved strip's "
                       "fill, an eigenvalue of its transport-time matrix T (reported, not a mode)",
}
"""Eigenvalue problems that are not the linear modes of a system."""

def eigenvalue_calls(root: Path) -> dict[str, list[int]]:
    """Module (relative path) -> lines calling or importing an eigenvalue solver."""
    found: dict[str, list[int]] = {}
    for path in sorted(root.rglob("*.py")):
        rel = path.relative_to(root).as_posix()
        for node in ast.walk(ast.parse(path.read_text(), filename=str(path))):
            hit = False
            if isinstance(node, ast.Call):
                func = node.func
                name = func.attr if isinstance(func, ast.Attribute) else \
                    func.id if isinstance(func, ast.Name) else None
                hit = name in EIGENVALUE_SOLVERS
            elif isinstance(node, ast.ImportFrom) and (node.module or "").startswith(("numpy", "scipy")):
                hit = any(alias.name in EIGENVALUE_SOLVERS for alias in node.names)
            if hit:
                found.setdefault(rel, []).append(node.lineno)
    return found


def test_one_modal_engine():
    found = eigenvalue_calls(ROOT)
    assert MODAL_ENGINE in found  # the checker sees the engine's own call
    others = set(found) - {MODAL_ENGINE} - set(NOT_MODES)
    assert not others, {path: found[path] for path in sorted(others)}


def test_the_eigenvalue_checker_finds_calls(tmp_path):
    root = tmp_path / "thrustdyn"
    _write(root, "a.py", "import numpy as np\nlam = np.linalg.eigvals(A)\n")
    _write(root, "b.py", "from scipy.linalg import eigh\nw2, phi = eigh(K, M)\n")
    _write(root, "c.py", "import scipy.sparse.linalg as sla\nsla.eigs(A, k=6)\nnp.linalg.solve(A, b)\n")
    assert eigenvalue_calls(root) == {"a.py": [2], "b.py": [1, 2], "c.py": [2]}
