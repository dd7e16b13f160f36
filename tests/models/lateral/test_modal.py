"""Modal analysis: gyroscopics, whirl, damping, tilting springs, Campbell diagram, bad input."""

import numpy as np
import pytest

from thrustdyn.errors import InputError
from thrustdyn.models.lateral import (
    BearingSupport, Disk, Material, Rotor, ShaftElement, TiltSpring, campbell_diagram,
    mesh_nodes, modal_analysis, uniform_shaft_elements,
)
from thrustdyn.units import rpm_to_rad_s

STEEL = Material(young_Pa=211e9, shear_Pa=81.2e9, density_kg_m3=7810.0)


def _rigid_disk_rotor(k_N_m, kt_Nm_rad, c_Ns_m=0.0, m=10.0, ip=0.4, idia=0.25):
    """A disk on one short element, almost rigid and massless (mass diameter 5 mm: 1.5 g, stiffness
    diameter 0.1 m), held at node 0 by a translational spring-damper and a tilting spring. The
    element's mass and flexibility perturb the exact results by ~1e-5: tolerances 1e-4."""
    el = ShaftElement.build(length_m=0.01, outer_diameter_m=5e-3, stiffness_outer_diameter_m=0.1)
    return Rotor.build(
        elements=(el,), material=STEEL,
        disks=(Disk.build(node=0, mass_kg=m, polar_inertia_kg_m2=ip, diametral_inertia_kg_m2=idia),),
        bearings=(BearingSupport.isotropic(0, k_N_m, c_Ns_m),),
        tilt_springs=(TiltSpring.build(node=0, stiffness_Nm_rad=kt_Nm_rad),),
    )


def test_spinning_disk_on_tilting_spring_exact():
    """Id ω² ∓ Ip Ω ω − kt = 0: ω_f,b = (±IpΩ + √(Ip²Ω² + 4 Id kt)) / 2Id; translation √(k/m)."""
    m, ip, idia, k, kt = 10.0, 0.4, 0.25, 4e5, 1e4
    rotor = _rigid_disk_rotor(k, kt, m=m, ip=ip, idia=idia)
    omega = rpm_to_rad_s(3000.0)
    modes = modal_analysis(rotor, 3000.0, 4)
    root = np.sqrt(ip**2 * omega**2 + 4 * idia * kt)
    w_b, w_f = (-ip * omega + root) / (2 * idia), (ip * omega + root) / (2 * idia)
    w_t = np.sqrt(k / m)
    got = modes.frequency_Hz * 2 * np.pi
    expected = sorted([w_b, w_f, w_t, w_t])
    np.testing.assert_allclose(got, expected, rtol=1e-4)  # element flexibility/mass ~1e-6
    # the tilt mode above sqrt(kt/Id) is forward, the one below backward (orbit sense)
    i_f, i_b = int(np.argmin(abs(got - w_f))), int(np.argmin(abs(got - w_b)))
    assert modes.whirl[i_f] == "forward" and modes.whirl[i_b] == "backward"
    assert modes.whirl_ratio[i_f] > 0.99 and modes.whirl_ratio[i_b] < -0.99


def test_damping_ratio_and_log_decrement_of_a_damped_disk():
    """m ẍ + c ẋ + k x = 0: ζ = c / (2√(km)), ω_d = ω_n√(1−ζ²), δ = 2πζ/√(1−ζ²)."""
    m, k, c = 10.0, 4e5, 250.0
    rotor = _rigid_disk_rotor(k, 1e9, c_Ns_m=c, m=m)
    modes = modal_analysis(rotor, 0.0, 2)
    zeta = c / (2 * np.sqrt(k * m))
    np.testing.assert_allclose(modes.damping_ratio, zeta, rtol=1e-4)
    np.testing.assert_allclose(modes.frequency_Hz * 2 * np.pi,
                               np.sqrt(k / m) * np.sqrt(1 - zeta**2), rtol=1e-4)
    np.testing.assert_allclose(modes.log_decrement, 2 * np.pi * zeta / np.sqrt(1 - zeta**2),
                               rtol=1e-4)


def _friswell():
    disks = (Disk.from_geometry(2, 0.28, 0.05, 0.07, 7810.0),
             Disk.from_geometry(4, 0.35, 0.05, 0.07, 7810.0))
    bearings = (BearingSupport.isotropic(0, 1e6), BearingSupport.isotropic(6, 1e6))
    return Rotor.build(elements=uniform_shaft_elements(1.5, 0.05, 6), material=STEEL,
                       disks=disks, bearings=bearings)


def test_gyroscopic_splitting():
    """Pairs coincide at 0 rpm; with speed the forward whirl rises and the backward one falls."""
    camp = campbell_diagram(_friswell(), 0.0, 6000.0, 7, 4)
    f = camp.frequency_Hz
    np.testing.assert_allclose(f[0, 0::2], f[0, 1::2], rtol=1e-9)
    assert np.all(camp.whirl_ratio[1:, 0::2] < 0) and np.all(camp.whirl_ratio[1:, 1::2] > 0)
    assert np.all(np.diff(f[:, 1::2], axis=0) > 0)  # forward rises
    assert np.all(np.diff(f[:, 0::2], axis=0) < 0)  # backward falls
    ds = camp.to_dataset()
    assert ds["damped_frequency"].attrs["units"] == "Hz" and ds["natural_frequency"].attrs["units"] == "Hz" and ds["speed"].attrs["units"] == "rpm"
    np.testing.assert_allclose(ds["one_x"].values, camp.speed_rpm / 60.0)


def _symmetric_rotor(spring_Nm_rad=None, collar_at_midspan=False):
    """Uniform shaft, two equal disks and two equal bearings placed symmetrically; optionally a
    thrust collar (a third, wider disk) at midspan, where the spring then acts."""
    z = mesh_nodes((0.0, 0.1, 0.4, 0.5, 0.6, 0.9, 1.0), 0.05)
    els = tuple(ShaftElement.build(length_m=float(L), outer_diameter_m=0.05) for L in np.diff(z))
    node = lambda p: int(np.argmin(abs(z - p)))  # noqa: E731
    disks = tuple(Disk.from_geometry(node(p), 0.25, 0.05, 0.04, 7810.0) for p in (0.4, 0.6))
    if collar_at_midspan:
        disks += (Disk.from_geometry(node(0.5), 0.3, 0.05, 0.06, 7810.0, name="collar"),)
    bearings = tuple(BearingSupport.isotropic(node(p), 5e7) for p in (0.1, 0.9))
    springs = () if spring_Nm_rad is None else (
        TiltSpring.build(node=node(0.5), stiffness_Nm_rad=spring_Nm_rad),)
    return Rotor.build(elements=els, material=STEEL, disks=disks, bearings=bearings,
                       tilt_springs=springs)


def _split_by_midspan_tilt(modes):
    """Frequencies of the modes with a slope node at midspan, and of those that tilt it."""
    mid = int(np.argmin(abs(modes.node_positions_m - 0.5)))
    tilt = np.abs(modes.shapes[4 * mid + 2, :]) + np.abs(modes.shapes[4 * mid + 3, :])
    slope_node = tilt < 1e-8 * np.abs(modes.shapes).max()
    return modes.frequency_Hz[slope_node], modes.frequency_Hz[~slope_node]


@pytest.mark.parametrize("collar", [False, True], ids=["bare-midspan", "collar-at-midspan"])
def test_tilting_spring_raises_tilting_modes_only(collar):
    """Spring at the midspan of a symmetric rotor (on the shaft, or on a collar disk there):
    symmetric modes have a slope node there and do not move (exactly, by symmetry, at any
    speed); antisymmetric modes tilt it and rise."""
    speed = 5000.0
    sym0, anti0 = _split_by_midspan_tilt(modal_analysis(_symmetric_rotor(None, collar), speed, 12))
    sym1, anti1 = _split_by_midspan_tilt(modal_analysis(_symmetric_rotor(2e5, collar), speed, 12))
    assert sym0.size >= 4 and anti0.size >= 4 and anti1.size >= 4
    np.testing.assert_allclose(sym1[:4], sym0[:4], rtol=1e-9)
    rise = anti1[:4] / anti0[:4] - 1.0
    assert np.all(rise > 1e-3), rise


def test_mode_shapes_normalised_and_dataset():
    modes = modal_analysis(_friswell(), 4000.0, 4)
    disp = np.concatenate([modes.shapes[0::4], modes.shapes[1::4]])
    np.testing.assert_allclose(np.abs(disp).max(axis=0), 1.0, rtol=1e-12)
    ds = modes.to_dataset()
    assert ds["damped_frequency"].attrs["units"] == "Hz" and ds["natural_frequency"].attrs["units"] == "Hz" and ds["z"].attrs["units"] == "m"
    assert ds["shape_v_real"].shape == (7, 4)


@pytest.mark.parametrize(
    "build",
    [
        lambda: ShaftElement.build(length_m=0.0, outer_diameter_m=0.1),
        lambda: ShaftElement.build(length_m=-1.0, outer_diameter_m=0.1),
        lambda: ShaftElement.build(length_m=1.0, outer_diameter_m=0.0),
        lambda: ShaftElement.build(length_m=1.0, outer_diameter_m=0.1, inner_diameter_m=0.2),
        lambda: ShaftElement.build(length_m=1.0, outer_diameter_m=0.1,
                                   stiffness_outer_diameter_m=-0.1),
        lambda: uniform_shaft_elements(-1.5, 0.05, 6),
        lambda: uniform_shaft_elements(1.5, 0.05, 0),
        lambda: Disk.from_geometry(0, 0.0, 0.0, 0.05, 7800.0),
        lambda: Disk.from_geometry(0, 0.3, 0.1, -0.05, 7800.0),
        lambda: BearingSupport.isotropic(0, 0.0),
        lambda: BearingSupport.isotropic(0, -1e6),
        lambda: BearingSupport.build(node=0, kxx_N_m=-1.0, kyy_N_m=1.0),
        lambda: TiltSpring.build(node=0, stiffness_Nm_rad=-5.0),
        lambda: TiltSpring.build(node=0, stiffness_Nm_rad=0.0),
        lambda: Material.build(young_Pa=-1.0),
        lambda: ShaftElement.build(length_m=float("inf"), outer_diameter_m=0.1),
        lambda: BearingSupport.isotropic(0, float("nan")),
        lambda: TiltSpring.build(node=0, stiffness_Nm_rad=float("inf")),
    ],
)
def test_bad_geometry_raises_input_error(build):
    with pytest.raises(InputError):
        build()


def test_node_outside_rotor_raises_input_error_naming_it():
    els = uniform_shaft_elements(1.0, 0.05, 4)  # nodes 0..4
    with pytest.raises(InputError) as info:
        Rotor.build(elements=els, bearings=(BearingSupport.isotropic(5, 1e6),))
    assert "bearings" in info.value.field and info.value.value == 5
    with pytest.raises(InputError):
        Rotor.build(elements=els, disks=(Disk.from_geometry(9, 0.2, 0.05, 0.05, 7800.0),))
    with pytest.raises(InputError):
        Rotor.build(elements=els, tilt_springs=(TiltSpring.build(node=7, stiffness_Nm_rad=1.0),))
    with pytest.raises(InputError):
        Rotor.build(elements=())


def test_bad_analysis_input_raises_input_error():
    rotor = _friswell()
    with pytest.raises(InputError):
        modal_analysis(rotor, -100.0)
    with pytest.raises(InputError):
        modal_analysis(rotor, 1000.0, n_modes=0)
    with pytest.raises(InputError):
        campbell_diagram(rotor, 5000.0, 1000.0)
    with pytest.raises(InputError):
        campbell_diagram(rotor, n_speeds=0)


def test_cross_coupled_support_exact_and_destabilises_forward_whirl():
    """Disk on a support with kxy = q, kyx = −q: in r = u + iv, m r̈ + c ṙ + (k − iq) r = 0,
    s = (−c ± √(c² − 4m(k − iq)))/2m; q > 0 lowers the damping of the forward whirl only."""
    m, k, c, q = 10.0, 4e5, 80.0, 2e4
    el = ShaftElement.build(length_m=0.01, outer_diameter_m=5e-3, stiffness_outer_diameter_m=0.1)
    rotor = Rotor.build(
        elements=(el,), material=STEEL,
        disks=(Disk.build(node=0, mass_kg=m, polar_inertia_kg_m2=0.4, diametral_inertia_kg_m2=0.25),),
        bearings=(BearingSupport.build(node=0, kxx_N_m=k, kyy_N_m=k, kxy_N_m=q, kyx_N_m=-q,
                                       cxx_Ns_m=c, cyy_Ns_m=c),),
        tilt_springs=(TiltSpring.build(node=0, stiffness_Nm_rad=1e9),),
    )
    modes = modal_analysis(rotor, 0.0, 2)
    roots = (-c + np.array([1, -1]) * np.sqrt(c**2 - 4 * m * (k - 1j * q) + 0j)) / (2 * m)
    # r = u + iv ~ e^{st}: Im s > 0 is forward; Im s < 0 is backward, seen as conj(s) in Im > 0
    fwd = roots[np.argmax(roots.imag)]
    bwd = np.conj(roots[np.argmin(roots.imag)])
    i_f = modes.whirl.index("forward")
    i_b = modes.whirl.index("backward")
    np.testing.assert_allclose(modes.eigenvalues[i_f], fwd, rtol=1e-4)
    np.testing.assert_allclose(modes.eigenvalues[i_b], bwd, rtol=1e-4)
    assert modes.damping_ratio[i_f] < c / (2 * np.sqrt(k * m)) < modes.damping_ratio[i_b]
