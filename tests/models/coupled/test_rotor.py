"""Coupled rotor with axial DOFs (models/coupled): a rigid collar disk on springs against its
closed form; with the collar cross terms off the model splits exactly into today's lateral model
and today's axial one-mass and chain models (issue 10, items 2 and 6)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from support.coupled_rig import RIG_COLLAR_FACE_RADII_M, rig_collar_laws, rig_coupled, rig_lateral_rotor
from thrustdyn.errors import InputError
from thrustdyn.models.assembly import bar_element_matrices
from thrustdyn.models.coupled import AxialProbe, CollarSpec, coupled_modes, coupled_rotor
from thrustdyn.solvers.linear import state_matrix as _state_matrix


@pytest.fixture(scope="module")
def cache_dir(tmp_path_factory):
    return tmp_path_factory.mktemp("coupled-cache")


@pytest.fixture(scope="module")
def load_case(cache_dir):
    """Both rig bearings at 260 µm, 14000 rpm, 55 °C (Table 4 load case), THD."""
    return rig_collar_laws(260.0, cache_dir=cache_dir, n_positions=21)


def _eigenvalues(M, K, C):
    return np.linalg.eigvals(_state_matrix(M, K, C))


def _contains(big, small, rtol):
    """Every value of small has a partner in big within rtol·|value|."""
    return all(np.min(np.abs(big - s)) <= rtol * abs(s) for s in small)


def test_bar_element_closed_form():
    M, K = bar_element_matrices(2.0, 0.01, 0.01, 200e9, 7800.0)
    assert M.sum() == pytest.approx(7800 * 0.01 * 2.0)  # the element mass
    assert K @ np.ones(2) == pytest.approx(np.zeros(2))  # rigid motion free
    # one fixed end: first mode of a fixed-free bar, ω = (π/2)·c/L, with 40 elements
    from thrustdyn.models.lateral import Rotor, ShaftElement

    L, n = 2.0, 40
    e = ShaftElement.build(length_m=L / n, outer_diameter_m=0.1)
    rotor = Rotor.build(elements=(e,) * n)
    from thrustdyn.models.assembly import Assembly
    from thrustdyn.models.lateral.rotor import AXIAL_DOF_NAMES, node_dof_name

    dofs = [node_dof_name(i, d) for i in range(n + 1) for d in AXIAL_DOF_NAMES]
    Mp, Kp, _, _ = Assembly(dofs, rotor.assembly_elements(axial=True)).matrices
    w = np.arange(4, 5 * (n + 1), 5)[1:]  # fix node 0
    lam = np.sort(np.linalg.eigvals(np.linalg.solve(Mp[np.ix_(w, w)], Kp[np.ix_(w, w)])).real)
    c_wave = math.sqrt(rotor.material.young_Pa / rotor.material.density_kg_m3)
    assert math.sqrt(lam[0]) == pytest.approx(0.5 * math.pi * c_wave / L, rel=1e-3)


def test_rigid_collar_disk_on_springs_closed_form(cache_dir):
    """One rigid disk (a very stiff, nearly massless stub element) on an isotropic journal
    spring and on bearing #2 at 600 µm: axial m λ² + c λ + k = 0; translation ω² = k_j/m;
    tilt I_d λ² + (c_t − i I_p Ω) λ + K_t = 0 and its conjugate (gyroscopic split)."""
    from thrustdyn.models.lateral import BearingSupport, Disk, Material, Rotor, ShaftElement

    laws = rig_collar_laws(600.0, cache_dir=cache_dir, n_positions=21, bearings=("decamillo-2",))
    law = laws["decamillo-2"][2]
    stub = ShaftElement.build(length_m=0.01, outer_diameter_m=0.05)
    material = Material.build(young_Pa=2e13, shear_Pa=8e12, density_kg_m3=1.0)
    disk = Disk.build(node=0, mass_kg=20.0, polar_inertia_kg_m2=0.4, diametral_inertia_kg_m2=0.22)
    k_j = 3e7
    rotor = Rotor.build(elements=(stub,), material=material, disks=(disk,),
                        bearings=(BearingSupport.isotropic(0, k_j),))
    speed = 12000.0
    system = coupled_rotor(rotor, {"b": CollarSpec(0, RIG_COLLAR_FACE_RADII_M)}, {"b": law},
                           speed_rpm=speed)
    lam = _eigenvalues(*system.linear_matrices())
    x0 = law.zero_force_position()
    K3, C3 = law.linear_coefficients(x0)
    omega = speed * math.pi / 30
    expected = list(np.roots([20.0, C3[0, 0], K3[0, 0]]))
    expected += [1j * math.sqrt(k_j / 20.0), -1j * math.sqrt(k_j / 20.0)]
    for sign in (1, -1):
        expected += list(np.roots([0.22, C3[1, 1] - sign * 1j * 0.4 * omega, K3[1, 1]]))
    for e in expected:
        assert np.min(np.abs(lam - e)) <= 1e-4 * abs(e), (e, lam[np.argmin(np.abs(lam - e))])


def test_cross_terms_off_split_into_todays_lateral_and_one_mass(load_case):
    from thrustdyn.models.axial import OneMassAxialModel
    from thrustdyn.models.lateral import modal_analysis

    x_refs = {n: law.zero_force_position() for n, (_, _, law) in load_case.items()}
    off = {n: (b, c, law.with_options(coupling=False, tilt_damping=False,
                                      decoupled_position_m=x_refs[n]))
           for n, (b, c, law) in load_case.items()}
    system = rig_coupled(off, speed_rpm=14000.0, axial_shaft="rigid")
    lam = _eigenvalues(*system.linear_matrices())
    k_tilt = tuple(float(law.linear_coefficients(x_refs[n])[0][1, 1])
                   for n, (_, _, law) in load_case.items())
    lateral = modal_analysis(rig_lateral_rotor(k_tilt), 14000.0, n_modes=12)
    assert _contains(lam, lateral.eigenvalues, 1e-8)
    assert _contains(lam, lateral.eigenvalues.conj(), 1e-8)
    one_mass = OneMassAxialModel(213.0, tuple(c for _, c, _ in load_case.values()))
    assert system.mass_matrix[system.axial_dofs][:, system.axial_dofs].sum() == pytest.approx(
        213.0, rel=1e-9)
    lin = one_mass.linearised()
    roots = np.roots([213.0, lin.damping_N_s_m, lin.stiffness_N_m])
    assert _contains(lam, roots, 1e-8)
    # and the coupled law itself splits when symmetric, centred and aligned (zero cross terms)
    full = rig_coupled(load_case, speed_rpm=14000.0, axial_shaft="rigid")
    lam_full = _eigenvalues(*full.linear_matrices())
    assert _contains(lam_full, roots, 1e-8)


def test_cross_terms_off_split_into_todays_chain(load_case):
    """Housings, loader and support of the rig chain on the collar axial DOFs."""
    from thrustdyn.case import ChainSpec, build_chain

    laws = {n: c for n, (_, c, _) in load_case.items()}
    chain = build_chain(ChainSpec(preset="decamillo-rig"), laws, shaft_mass_kg=213.0,
                        static_load_N=5000.0)
    system = rig_coupled(load_case, axial_shaft="rigid", chain=chain)
    assert set(system.housing_names) == {"housing-1", "housing-2"}
    M, K, C = chain.linear_matrices()
    lam_chain = _eigenvalues(M, K, C)
    lam = _eigenvalues(*system.linear_matrices())
    assert _contains(lam, lam_chain, 1e-6)
    # the static state: each collar at the chain's film positions
    for j, link in enumerate(chain.film_links):
        pose = system.collar_pose(j, system.equilibrium_state)
        assert pose[0] == pytest.approx(chain.equilibrium.film_position_m[j], rel=1e-7)


def test_probe_outside_the_collar_face_is_an_input_error(load_case):
    system = rig_coupled(load_case)
    with pytest.raises(InputError, match="probe.radius_m"):
        coupled_modes(system, probe=AxialProbe(0, 0.2))
    with pytest.raises(InputError, match="probe.radius_m"):
        coupled_modes(system, probe=AxialProbe(0, 0.05))


@pytest.mark.parametrize("rig_chain", [False, True], ids=["one-mass supports", "rig chain"])
def test_static_equilibrium_of_the_rig_is_the_former_newtons(cache_dir, monkeypatch, rig_chain):
    """The rig at 2 kN, 1 mrad misalignment (11-position laws): solvers.static gives the
    collar poses and the loader housing of the coupled rotor's former own Newton with load
    ramp (values of that code, before the one static solver)."""
    from thrustdyn.case import case_bearing_laws, load_case
    from thrustdyn.studies.chain_stiffness import case_chain_spec
    from thrustdyn.studies.coupled import case_coupled_rotor

    monkeypatch.setenv("THRUSTDYN_CACHE_DIR", str(cache_dir))
    case = load_case("decamillo-rig")
    system = case_coupled_rotor(case, case_bearing_laws(case, n_positions=11),
                                misalignment_rad=1e-3, chain_spec=case_chain_spec(case, rig_chain),
                                static_load_N=2000.0)
    z, held = system.equilibrium
    former = [(1.2867836682891944e-04, -6.341836092710895e-04, -7.665280935819592e-09),
              (1.2881687655595848e-04, -6.463854809119921e-04, -2.58194855472671e-09)]
    # The former values were computed on laws tabulated at the sine grid's 11 films per side;
    # the laws now tabulate each side on the film lattice shared by every clearance (7 films
    # at 11 positions, bearing.positions.film_lattice), which moves the collar positions by
    # up to 1.4e-4 relative, the loader housing by 3.6e-4 and the ~8e-9 rad tilt by ~1.5e-10
    # rad: the tolerances are that change of the laws, not the static solver's (the force
    # balance below is its check)
    for j, pose in enumerate(former):
        np.testing.assert_allclose(system.collar_pose(j, z), pose, rtol=3e-4, atol=3e-10)
    if rig_chain:
        assert held == {}
    else:
        assert held["housing-bearing-1"] == pytest.approx(3.418335214679495e-06, rel=5e-4)
    f = system.internal_force(z, np.zeros_like(z))[0]
    assert np.max(np.abs(f - system.static_force)) <= 1e-6 * 2000.0
