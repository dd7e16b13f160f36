"""The one linear-modes function (solvers/linear.py) and the one static solver
(solvers/static.py), against closed forms."""

import math

import numpy as np
import pytest

from thrustdyn.errors import ConvergenceError, FilmClosureError, InputError
from thrustdyn.solvers.linear import linear_modes, linear_modes_at, receptance
from thrustdyn.solvers.static import solve_static, static_equilibrium


@pytest.mark.parametrize("zeta", [0.02, 0.5, 0.999])
def test_underdamped_one_dof_matches_the_textbook_mode(zeta):
    """m x'' + c x' + k x = 0: ω_n = √(k/m), ζ = c/(2√(km)), ω_d = ω_n√(1 − ζ²)."""
    m, k = 3.0, 7.5e6
    c = 2 * zeta * math.sqrt(k * m)
    modes = linear_modes([[m]], [[k]], [[c]])
    wn = math.sqrt(k / m)
    assert modes.n_modes == 1 and not modes.overdamped[0]
    assert modes.natural_frequency_Hz[0] == pytest.approx(wn / (2 * math.pi), rel=1e-12)
    assert modes.damping_ratio[0] == pytest.approx(zeta, rel=1e-10)
    assert modes.damped_frequency_Hz[0] == pytest.approx(
        wn * math.sqrt(1 - zeta**2) / (2 * math.pi), rel=1e-8)
    assert modes.undamped_frequency_Hz[0] == pytest.approx(wn / (2 * math.pi), rel=1e-12)


@pytest.mark.parametrize("zeta", [1.001, 1.5, 3.0, 20.0])
def test_overdamped_one_dof_keeps_the_textbook_frequency_and_damping_ratio(zeta):
    """Real roots λ = ω_n(−ζ ± √(ζ² − 1)): reported as one overdamped mode with
    f_n = √(λ1λ2)/2π = √(k/m)/2π and ζ = −(λ1 + λ2)/(2ω_n) = c/(2√(km))."""
    m, k = 213.0, 2.6e9
    c = 2 * zeta * math.sqrt(k * m)
    modes = linear_modes([[m]], [[k]], [[c]])
    assert modes.n_modes == 1 and modes.overdamped[0]
    assert modes.natural_frequency_Hz[0] == pytest.approx(math.sqrt(k / m) / (2 * math.pi),
                                                          rel=1e-9)
    assert modes.damping_ratio[0] == pytest.approx(zeta, rel=1e-9)
    assert modes.damped_frequency_Hz[0] == 0.0
    roots = np.sort(np.roots([m, c, k]).real)
    assert np.sort(modes.eigenvalues.real) == pytest.approx(roots, rel=1e-9)


def test_two_dof_undamped_and_proportionally_damped_modes():
    """Two equal masses, springs k to ground and k between: ω² = k/m and 3k/m; with C = αK
    (proportional damping) ζ_i = αω_i/2 and the shapes (1, 1), (1, −1)."""
    m, k, alpha = 2.0, 8e5, 2e-5
    M = np.diag([m, m])
    K = np.array([[2 * k, -k], [-k, 2 * k]])
    modes = linear_modes(M, K, alpha * K, dof_names=("a", "b"))
    w = np.sqrt([k / m, 3 * k / m])
    assert modes.natural_frequency_Hz == pytest.approx(w / (2 * np.pi), rel=1e-10)
    assert modes.undamped_frequency_Hz == pytest.approx(w / (2 * np.pi), rel=1e-12)
    assert modes.damping_ratio == pytest.approx(alpha * w / 2, rel=1e-9)
    assert modes.shapes[:, 0].real == pytest.approx([1.0, 1.0], abs=1e-9)
    assert sorted(np.abs(modes.shapes[:, 1].real)) == pytest.approx([1.0, 1.0], abs=1e-9)
    assert modes.shapes[0, 1].real * modes.shapes[1, 1].real < 0
    assert modes.least_damped == 0
    assert [r["shape"].keys() for r in modes.as_records()][0] == {"a", "b"}
    ds = modes.to_dataset()
    assert ds["natural_frequency"].attrs["units"] == "Hz" and list(ds["dof"].values) == ["a", "b"]


def test_receptance_is_the_one_dof_closed_form():
    m, k, c = 2.0, 5e5, 40.0
    w = np.array([10.0, 500.0, 2000.0])
    h = receptance([[m]], [[k]], [[c]], w)[:, 0, 0]
    assert h == pytest.approx(1.0 / (k - w**2 * m + 1j * w * c), rel=1e-14)


def test_shapes_are_checked():
    with pytest.raises(InputError):
        linear_modes(np.eye(2), np.eye(3), np.eye(2))
    with pytest.raises(InputError):
        linear_modes(np.eye(2), np.eye(2), np.eye(2), dof_names=("a",))


class _Hardening:
    """x'' + f(x) with f = k x + k3 x³ − (a wall at x = −g) and a static force: a 1-DOF
    system whose equilibrium solves a cubic (closed form by numpy.roots)."""

    n_dof = 1
    mass_matrix = np.array([[1.0]])
    excitation = np.array([0.0])

    def __init__(self, load, k=1e4, k3=1e12, c=3.0, gap=1e-3):
        self.static_force = np.array([load])
        self.k, self.k3, self.c, self.gap = k, k3, c, gap

    def internal_force(self, x, v):
        x, v = np.asarray(x, float), np.asarray(v, float)
        f = self.k * x + self.k3 * x**3 + self.c * v
        return f, (self.k + 3 * self.k3 * x**2)[None], np.full((1, 1, x.shape[1]), self.c)

    def gaps(self, x):
        return np.asarray(x, float) + self.gap


@pytest.mark.parametrize("homotopy", [False, True])
def test_static_equilibrium_solves_the_cubic(homotopy):
    system = _Hardening(load=50.0)
    sol = solve_static(system, load_homotopy=homotopy)
    roots = np.roots([system.k3, 0.0, system.k, -50.0])
    x_ref = float(roots[np.abs(roots.imag) < 1e-9].real[0])
    assert sol.x[0] == pytest.approx(x_ref, rel=1e-12)
    assert sol.residual_N <= 1e-12 * 50.0 and sol.load_steps >= 1
    assert static_equilibrium(system)[0] == pytest.approx(x_ref, rel=1e-12)
    modes = linear_modes_at(system)  # about that equilibrium: k + 3k3 x²
    k_eq = system.k + 3 * system.k3 * x_ref**2
    assert modes.stiffness_N_m[0, 0] == pytest.approx(k_eq, rel=1e-10)
    assert modes.natural_frequency_Hz[0] == pytest.approx(math.sqrt(k_eq) / (2 * math.pi),
                                                          rel=1e-10)


def test_static_equilibrium_keeps_the_gaps_open_and_reports_a_closing_film():
    # a pull towards the wall stronger than the spring can hold inside the gap
    system = _Hardening(load=-1e6, k3=0.0)
    with pytest.raises((FilmClosureError, ConvergenceError)):
        solve_static(system)
    with pytest.raises(FilmClosureError):
        solve_static(system, load_homotopy=True, closing_gap_m=1e-4)
    with pytest.raises(FilmClosureError):
        solve_static(system, x0=np.array([-2e-3]))  # the start closes the gap
