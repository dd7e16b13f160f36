"""Axial chain: structure, validation, static equilibrium, Jacobians, modes (issue 6)."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.optimize import brentq

from support.power_law_bearing import PowerLawBearing
from thrustdyn.errors import FilmClosureError, InputError
from thrustdyn.models.axial.chain import AxialChain, FilmLink, LoaderLink, Mass, SpringLink
from thrustdyn.solvers.linear import linear_modes, linear_modes_at, receptance
from thrustdyn.solvers.system import MechanicalSystem

CL = 260e-6


def two_spring_chain(k1=3e8, k2=5e8, m1=40.0, m2=213.0, c1=0.0, c2=0.0, thrust=1e3):
    """ground —k1— housing —k2— shaft."""
    return AxialChain(
        masses=(Mass("housing", m1), Mass("shaft", m2)),
        links=(SpringLink("support", "housing", "ground", k1, c1),
               SpringLink("link", "shaft", "housing", k2, c2)),
        thrust_N={"shaft": thrust},
        excitation_N={"shaft": 700.0},
    )


def rig_chain(loader_k=0.0, housing_mass=30.0, support_k=None, load=5e3, law1=None, law2=None):
    """shaft (213 kg) in bearing #1 (pads on housing-1, pushed by the loader) and bearing #2."""
    law1 = law1 or PowerLawBearing(CL)
    law2 = law2 or PowerLawBearing(CL, reverse_scale=1.3)
    masses = [Mass("shaft", 213.0), Mass("housing-1", housing_mass)]
    links = [
        FilmLink("bearing-1", pads="housing-1", collar="shaft", law=law1, x_ref_m=CL / 2),
        LoaderLink("loader", node="housing-1", load_N=load, stiffness_N_m=loader_k),
    ]
    if support_k is None:
        links.append(FilmLink("bearing-2", pads="ground", collar="shaft", law=law2,
                              x_ref_m=CL / 2, orientation=-1))
    else:
        masses.append(Mass("housing-2", 40.0))
        links += [
            FilmLink("bearing-2", pads="housing-2", collar="shaft", law=law2, x_ref_m=CL / 2,
                     orientation=-1),
            SpringLink("support-2", "housing-2", "ground", support_k),
        ]
    return AxialChain(masses=tuple(masses), links=tuple(links), excitation_N={"shaft": 700.0})


def test_chain_is_a_mechanical_system():
    chain = rig_chain()
    assert isinstance(chain, MechanicalSystem)
    assert chain.n_dof == 2 and chain.mass_matrix.shape == (2, 2)
    assert chain.gaps(chain.equilibrium_state).shape == (4,)


def test_two_springs_in_series_give_the_series_stiffness():
    k1, k2, thrust = 3e8, 5e8, 1e3
    chain = two_spring_chain(k1, k2, thrust=thrust)
    u_shaft = chain.equilibrium_state[chain.dof_names.index("shaft")]
    assert thrust / u_shaft == pytest.approx(1.0 / (1.0 / k1 + 1.0 / k2), rel=1e-12)


def test_undamped_linear_two_dof_modes_match_the_closed_form():
    k1, k2, m1, m2 = 3e8, 5e8, 40.0, 213.0
    modes = linear_modes_at(two_spring_chain(k1, k2, m1, m2))
    # det(K − ω²M) = 0: m1·m2·ω⁴ − (m1·k2 + m2·(k1 + k2))·ω² + k1·k2 = 0
    b = m1 * k2 + m2 * (k1 + k2)
    disc = math.sqrt(b * b - 4 * m1 * m2 * k1 * k2)
    omega = np.sqrt([(b - disc) / (2 * m1 * m2), (b + disc) / (2 * m1 * m2)])
    np.testing.assert_allclose(modes.natural_frequency_Hz, omega / (2 * np.pi), rtol=1e-10)
    np.testing.assert_allclose(modes.undamped_frequency_Hz, omega / (2 * np.pi), rtol=1e-10)
    np.testing.assert_allclose(modes.damping_ratio, 0.0, atol=1e-10)
    # first shape: (K − ω²M)φ = 0 on the housing row: φ_h/φ_s = k2/(k1 + k2 − ω²·m1)
    shape = modes.shapes[:, 0].real
    assert shape[0] / shape[1] == pytest.approx(k2 / (k1 + k2 - omega[0] ** 2 * m1), rel=1e-9)


def test_damped_two_dof_modes_are_the_eigenvalues_of_the_quadratic_problem():
    """Damped 2-DOF chain (non-proportional damping): the modes are the roots λ of
    det(λ²M + λC + K) = 0, found here from the generalised pencil of the first-order form
    (no M⁻¹) by scipy.linalg.eig: ω_n = |λ|, ζ = −Re λ/|λ|; the shapes solve (λ²M + λC + K)φ = 0."""
    import scipy.linalg

    k1, k2, m1, m2, c1, c2 = 3e8, 5e8, 40.0, 213.0, 2e5, 1e4
    chain = two_spring_chain(k1, k2, m1, m2, c1, c2)
    m, k, c = chain.linear_matrices()
    np.testing.assert_allclose(k, [[k1 + k2, -k2], [-k2, k2]])  # DOFs (housing, shaft)
    np.testing.assert_allclose(c, [[c1 + c2, -c2], [-c2, c2]])
    z, eye = np.zeros((2, 2)), np.eye(2)
    lam = scipy.linalg.eig(np.block([[z, eye], [-k, -c]]), np.block([[eye, z], [z, m]]),
                           right=False)
    lam = lam[lam.imag > 0]
    lam = lam[np.argsort(np.abs(lam))]
    modes = linear_modes_at(chain)
    assert not modes.overdamped.any()
    # two eigensolvers on a pencil spanning 1e8 (K) to 1 (M): agreement to ~1e-8
    np.testing.assert_allclose(modes.natural_frequency_Hz, np.abs(lam) / (2 * np.pi), rtol=1e-7)
    np.testing.assert_allclose(modes.damping_ratio, -lam.real / np.abs(lam), rtol=1e-6)
    np.testing.assert_allclose(modes.damped_frequency_Hz, lam.imag / (2 * np.pi), rtol=1e-7)
    assert 0.1 < modes.damping_ratio.min() and modes.damping_ratio.max() < 1.0  # damping matters
    own = 2 * np.pi * (-modes.damping_ratio * modes.natural_frequency_Hz
                       + 1j * modes.damped_frequency_Hz)  # the chain's λ of each mode
    for j, root in enumerate(own):
        phi = modes.shapes[:, j]
        residual = (root**2 * m + root * c + k) @ phi
        assert np.linalg.norm(residual) < 1e-11 * np.linalg.norm(k) * np.linalg.norm(phi)


def test_damped_one_dof_mode_matches_the_closed_form():
    m, k, c = 213.0, 4e8, 2e5  # ζ = c/(2√(km)) ≈ 0.034
    modes = linear_modes([[m]], [[k]], [[c]])
    assert modes.natural_frequency_Hz[0] == pytest.approx(math.sqrt(k / m) / (2 * np.pi), rel=1e-12)
    assert modes.damping_ratio[0] == pytest.approx(c / (2 * math.sqrt(k * m)), rel=1e-12)
    over = linear_modes([[m]], [[k]], [[3 * 2 * math.sqrt(k * m)]])  # ζ = 3
    assert over.overdamped[0] and over.damping_ratio[0] == pytest.approx(3.0, rel=1e-10)
    assert over.natural_frequency_Hz[0] == pytest.approx(math.sqrt(k / m) / (2 * np.pi), rel=1e-10)


def test_receptance_of_one_dof_matches_the_closed_form():
    m, k, c, w = 2.0, 50.0, 0.3, np.array([1.0, 5.0, 9.0])
    h = receptance([[m]], [[k]], [[c]], w)[:, 0, 0]
    np.testing.assert_allclose(h, 1.0 / (k - w**2 * m + 1j * w * c), rtol=1e-14)


def test_jacobians_are_exact_against_central_differences():
    chain = rig_chain(loader_k=2e7, support_k=3e8)
    rng = np.random.default_rng(1)
    x0 = chain.equilibrium_state
    x = x0[:, None] + 20e-6 * rng.standard_normal((chain.n_dof, 5))
    v = 0.05 * rng.standard_normal((chain.n_dof, 5))
    f, dfdx, dfdv = chain.internal_force(x, v)
    assert f.shape == (3, 5) and dfdx.shape == (3, 3, 5)
    for j in range(chain.n_dof):
        e = np.zeros((chain.n_dof, 1))
        e[j] = 1e-9
        fd_x = (chain.internal_force(x + e, v)[0] - chain.internal_force(x - e, v)[0]) / 2e-9
        e[j] = 1e-6
        fd_v = (chain.internal_force(x, v + e)[0] - chain.internal_force(x, v - e)[0]) / 2e-6
        np.testing.assert_allclose(dfdx[:, j, :], fd_x, rtol=1e-5, atol=1e-6 * np.abs(dfdx).max())
        np.testing.assert_allclose(dfdv[:, j, :], fd_v, rtol=1e-6, atol=1e-8 * np.abs(dfdv).max())


def test_one_film_on_rigid_ground_equilibrium_and_frequency():
    law = PowerLawBearing(CL, reverse_scale=1.3)
    thrust = 8e3
    chain = AxialChain(
        masses=(Mass("shaft", 213.0),),
        links=(FilmLink("b", "ground", "shaft", law, x_ref_m=CL / 2),),
        thrust_N={"shaft": thrust},
    )
    # independent: bracketed root of F(x) + thrust = 0
    x_eq = brentq(lambda x: float(law.force(x)[0]) + thrust, 1e-7, CL - 1e-7, xtol=1e-16)
    assert chain.equilibrium.film_position_m[0] == pytest.approx(x_eq, rel=1e-10)
    k = -float(law.force(x_eq)[1])
    modes = linear_modes_at(chain)
    assert modes.undamped_frequency_Hz[0] == pytest.approx(math.sqrt(k / 213.0) / (2 * np.pi),
                                                          rel=1e-9)


@pytest.mark.parametrize("loader_k", [0.0, 5e7, math.inf])
def test_loader_delivers_the_static_load_through_both_bearings(loader_k):
    load = 5e3
    chain = rig_chain(loader_k=loader_k, load=load)
    eq = chain.equilibrium
    # the loader pushes housing-1 (+x); bearing-1 pushes the collar +x with the load, bearing-2
    # (mounted reversed, orientation −1) pushes it back: +load in its own law coordinate
    np.testing.assert_allclose(eq.film_force_N, [load, load], rtol=1e-9)
    f, _, _ = chain.internal_force(chain.equilibrium_state, np.zeros(chain.n_dof))
    np.testing.assert_allclose(f, chain.static_force, atol=1e-6 * load)
    if loader_k == math.inf:
        assert chain.dof_names == ("shaft",)
        k1, k2 = eq.film_stiffness_N_m
        modes = linear_modes_at(chain)
        assert modes.undamped_frequency_Hz[0] == pytest.approx(
            math.sqrt((k1 + k2) / 213.0) / (2 * np.pi), rel=1e-10)
    else:
        # M = diag(m_s, m_h), K = [[k1 + k2, −k1], [−k1, k1 + k_L]]: closed-form ω²
        k1, k2 = eq.film_stiffness_N_m
        ms, mh = 213.0, 30.0
        a, b, d = k1 + k2, -k1, k1 + loader_k
        tr = a / ms + d / mh
        det = (a * d - b * b) / (ms * mh)
        w2 = np.array([tr - math.sqrt(tr * tr - 4 * det), tr + math.sqrt(tr * tr - 4 * det)]) / 2
        modes = linear_modes_at(chain)
        np.testing.assert_allclose(modes.undamped_frequency_Hz, np.sqrt(w2) / (2 * np.pi),
                                   rtol=1e-9)


def test_stiff_support_tends_to_the_rigid_support():
    rigid = linear_modes_at(rig_chain(support_k=None)).undamped_frequency_Hz
    stiff = linear_modes_at(rig_chain(support_k=1e14)).undamped_frequency_Hz[:2]
    np.testing.assert_allclose(stiff, rigid, rtol=1e-4)


def test_load_beyond_capacity_raises_film_closure():
    law = PowerLawBearing(CL, A=6.6e-4, a=20e-6)  # capacity A/a² − A/(cl + a)² ≈ 1.6 MN
    capacity = 6.6e-4 / 20e-6**2 - 6.6e-4 / (CL + 20e-6) ** 2
    base = dict(masses=(Mass("shaft", 213.0),))
    ok = AxialChain(links=(FilmLink("b", "ground", "shaft", law, CL / 2),),
                    thrust_N={"shaft": -0.9 * capacity}, **base)
    assert ok.equilibrium.min_gap_m > 0
    too_much = AxialChain(links=(FilmLink("b", "ground", "shaft", law, CL / 2),),
                          thrust_N={"shaft": -1.1 * capacity}, **base)
    with pytest.raises(FilmClosureError):
        too_much.equilibrium


def test_bad_chains_raise_named_input_errors():
    law = PowerLawBearing(CL)
    shaft = Mass("shaft", 213.0)
    with pytest.raises(InputError, match="mass_kg"):
        AxialChain((Mass("shaft", -1.0),), (FilmLink("b", "ground", "shaft", law, CL / 2),))
    with pytest.raises(InputError, match="stiffness_N_m"):
        AxialChain((shaft,), (SpringLink("s", "shaft", "ground", -1e6),))
    with pytest.raises(InputError, match="not connected"):
        AxialChain((shaft, Mass("lost", 1.0)), (FilmLink("b", "ground", "shaft", law, CL / 2),))
    with pytest.raises(InputError, match="does not hold a node"):  # zero-stiffness loader only
        AxialChain((shaft,), (LoaderLink("l", "shaft", 1e3, 0.0),))
    with pytest.raises(InputError, match="does not hold a node"):  # a damper does not ground
        AxialChain((shaft,), (SpringLink("d", "shaft", "ground", 0.0, 1e3),))
    with pytest.raises(InputError, match="unknown node"):
        AxialChain((shaft,), (FilmLink("b", "ground", "rotor", law, CL / 2),))
    with pytest.raises(InputError, match="x_ref_m"):
        AxialChain((shaft,), (FilmLink("b", "ground", "shaft", law, CL),))
    with pytest.raises(InputError, match="orientation"):
        AxialChain((shaft,), (FilmLink("b", "ground", "shaft", law, CL / 2, orientation=2),))
    film = FilmLink("b", "ground", "shaft", law, CL / 2)
    with pytest.raises(InputError, match="damping_N_s_m"):
        AxialChain((shaft,), (film, SpringLink("s", "shaft", "ground", 1e6, -5.0)))
    with pytest.raises(InputError, match=r"loader\].stiffness_N_m"):
        AxialChain((shaft,), (film, LoaderLink("loader", "shaft", 1e3, -1e6)))
    with pytest.raises(InputError, match="mass_kg"):
        AxialChain((shaft, Mass("h", 0.0)), (film, SpringLink("s", "h", "shaft", 1e6)))
    # a loader pushing a housing whose only other link is a damper: the housing has no path to
    # ground that can hold it statically (the loader's reaction side is ground, its own is not)
    with pytest.raises(InputError, match="does not hold a node") as info:
        AxialChain((shaft, Mass("h", 5.0)),
                   (film, LoaderLink("loader", "h", 1e3, 0.0),
                    SpringLink("d", "h", "shaft", 0.0, 1e3)))
    assert info.value.value == ["h"]
    # a loader reacting on a mass that is itself floating: named, not a singular Newton
    with pytest.raises(InputError, match="does not hold a node"):
        AxialChain((shaft, Mass("h", 5.0)), (film, LoaderLink("loader", "shaft", 1e3, 1e6, "h")))


def test_modes_dataset_round_trips(tmp_path):
    from thrustdyn.netcdf import load_dataset, save_dataset

    ds = linear_modes_at(rig_chain(support_k=3e8)).to_dataset()
    back = load_dataset(save_dataset(ds, tmp_path / "modes.nc"))
    assert back["natural_frequency"].attrs["units"] == "Hz"
    np.testing.assert_allclose(back["natural_frequency"].values, ds["natural_frequency"].values)


def test_equilibrium_read_back_from_netcdf(tmp_path):
    from support.round_trip import assert_same_result, round_trip

    eq = rig_chain(support_k=5e8).equilibrium
    assert eq.film_names and eq.iterations > 0
    assert_same_result(eq, round_trip(eq, tmp_path))
