"""Each mechanism on a synthetic system where exactly it is planted, against its closed form;
the diagnosis names the planted one at the right frequency."""

from __future__ import annotations

import math

import pytest

from support.self_excited import Lienard
from support.ssv_planted import (
    LinearCollarLaw, LinearOscillator, clearance_frequency_Hz, clearance_wall_law,
)
from thrustdyn.studies.ssv.axial_resonance import axial_resonance
from thrustdyn.studies.ssv.diagnosis import rank_mechanisms
from thrustdyn.studies.ssv.mechanism import MECHANISMS, absent
from thrustdyn.studies.ssv.rattling import dead_band_rattling
from thrustdyn.studies.ssv.self_excited import limit_cycle


def test_axial_resonance_of_a_mass_on_a_spring():
    k, m, zeta = 4.0e8, 213.0, 0.02
    c = 2 * zeta * math.sqrt(k * m)
    mech = axial_resonance(LinearOscillator(k, m, c), [0.0], 0, 700.0)
    f_n = math.sqrt(k / m) / (2 * math.pi)
    assert mech.present and mech.name == "axial resonance"
    assert mech.frequency_Hz == pytest.approx(f_n * math.sqrt(1 - zeta**2), rel=1e-10)
    w = 2 * math.pi * mech.frequency_Hz
    gain_m_N = 1.0 / abs(k - m * w**2 + 1j * c * w)
    assert mech.gains["probe_per_axial_force_um_N"] == pytest.approx(gain_m_N * 1e6, rel=1e-10)
    assert mech.amplitude_um == pytest.approx(700.0 * gain_m_N * 1e6, rel=1e-10)
    assert mech.uncertainty_Hz == pytest.approx(zeta * f_n, rel=1e-10)


def test_an_overdamped_axial_mode_puts_no_line():
    k, m = 4.0e8, 213.0
    mech = axial_resonance(LinearOscillator(k, m, 3.0 * 2 * math.sqrt(k * m)), [0.0], 0, 700.0)
    assert not mech.present and "overdamped" in mech.reason and mech.frequency_Hz is None


def test_bending_mode_of_a_tilting_disk_seen_by_the_probe():
    """A rigid disk on a journal spring, its collar on a law with an axial spring and a tilt
    spring: the tilt mode √(K_t/I_d) is the probe's bending line (the translation mode does not
    move the probe, the axial one is not a bending mode)."""
    from thrustdyn.models.coupled import AxialProbe, CollarSpec, coupled_rotor
    from thrustdyn.models.lateral import BearingSupport, Disk, Material, Rotor, ShaftElement
    from thrustdyn.studies.ssv.bending import bending_mode

    m, I_d = 20.0, 0.22
    f_tilt, f_axial, f_lateral = 120.0, 400.0, 60.0
    K_t = I_d * (2 * math.pi * f_tilt) ** 2
    law = LinearCollarLaw(m * (2 * math.pi * f_axial) ** 2, K_t, c_axial=50.0, c_tilt=1.0)
    stub = ShaftElement.build(length_m=0.01, outer_diameter_m=0.05)
    material = Material.build(young_Pa=2e13, shear_Pa=8e12, density_kg_m3=1.0)
    disk = Disk.build(node=0, mass_kg=m, polar_inertia_kg_m2=0.4, diametral_inertia_kg_m2=I_d)
    rotor = Rotor.build(elements=(stub,), material=material, disks=(disk,),
                        bearings=(BearingSupport.isotropic(0, m * (2 * math.pi * f_lateral) ** 2),))
    system = coupled_rotor(rotor, {"b": CollarSpec(0, (0.06, 0.15))}, {"b": law}, speed_rpm=0.0)
    mech = bending_mode(system, AxialProbe(0, 0.12), input_node=0, lateral_force_N=700.0)
    assert mech.present and mech.name == "bending mode via collar tilt"
    # the stub adds a little to the disk's inertia: within 1 % of the rigid disk
    assert mech.frequency_Hz == pytest.approx(f_tilt, rel=1e-2)
    assert all(abs(f - f_tilt) < 0.01 * f_tilt for f in mech.details["candidate_frequencies_Hz"])
    assert mech.details["probe_participation"] > 0.1


def test_clearance_oscillator_band_against_the_exact_period():
    """A mass on a linear wall under a load, a gap, a second wall: the rattling band over the
    amplitudes the gap allows is the exact period's range (small swing: √(k/m)/2π; a flight
    to the far wall: the lowest)."""
    k, m, W, end, far = 4.0e8, 213.0, 2.0e3, 40e-6, 240e-6
    mech = dead_band_rattling(clearance_wall_law(k, end, far), m, W, (end, far), 0.0,
                              min_amplitude_m=1e-6)
    x_eq = end - W / k
    assert mech.present and mech.name == "dead-band rattling"
    f_hi = clearance_frequency_Hz(k, m, W, end, x_eq + 1e-6)
    f_lo = clearance_frequency_Hz(k, m, W, end, x_eq + 0.999 * (far - x_eq))
    assert mech.band_Hz[1] == pytest.approx(f_hi, rel=1e-6)
    assert mech.band_Hz[0] == pytest.approx(f_lo, rel=1e-6)
    assert mech.amplitude_um is None and mech.reason


def test_no_dead_band_or_no_load_is_absent_with_a_reason():
    force = clearance_wall_law(4e8, 40e-6, 240e-6)
    assert "no dead band" in dead_band_rattling(force, 213.0, 2e3, None, 0.0).reason
    assert "floats" in dead_band_rattling(force, 213.0, 0.0, (40e-6, 240e-6), 0.0).reason


def test_hopf_oscillator_limit_cycle_frequency_amplitude():
    """van der Pol (Liénard p, σ = −1, κ = 0, k = m = 1): a supercritical Hopf point at p = 0
    of 1/(2π) Hz, cycles of amplitude 2√(p) (averaging), no hysteresis."""
    def vdp(p):
        return Lienard(p, sigma=-1.0)

    p = 0.04
    mech = limit_cycle(vdp, "p", p, (-0.5, 0.5), 0, harmonics=5, n_steps=5)
    assert mech.present and mech.name == "limit cycle"
    assert mech.frequency_Hz == pytest.approx(1 / (2 * math.pi), rel=1e-3)
    assert mech.amplitude_um == pytest.approx(2e6 * math.sqrt(p), rel=2e-2)
    assert mech.details["hopf_points"][0]["criticality"] == "supercritical"
    assert mech.hysteresis is None
    below = limit_cycle(vdp, "p", -0.2, (-0.5, 0.5), 0, harmonics=5, n_steps=5)
    assert not below.present and "no limit cycle" in below.reason


def test_subcritical_hopf_oscillator_hysteresis_interval():
    """Liénard σ = κ = 0.1: subcritical at p = 0, the cycles fold at p = −σ²/(8κ) (averaging:
    p + σA²/4 − κA⁴/8 = 0), so a cycle coexists with the stable static state over
    (−σ²/(8κ), 0); at p = −0.005 the stable one is the outer root of that quadratic in A²."""
    def lienard(p):
        return Lienard(p, sigma=0.1, kappa=0.1)

    p = -0.005
    mech = limit_cycle(lienard, "p", p, (-0.05, 0.05), 0, harmonics=7, n_steps=5)
    assert mech.present and mech.details["stable"]
    lo, hi = mech.hysteresis
    assert hi == pytest.approx(0.0, abs=1e-6)
    assert lo == pytest.approx(-0.1**2 / (8 * 0.1), rel=5e-2)
    A2 = (0.1 / 4 + math.sqrt((0.1 / 4) ** 2 + 4 * 0.1 / 8 * p)) / (2 * 0.1 / 8)
    assert mech.amplitude_um == pytest.approx(1e6 * math.sqrt(A2), rel=5e-2)


def _planted_set(present):
    """Every mechanism absent but the planted one."""
    return [present if name == present.name else absent(name, "not planted")
            for name in MECHANISMS]


@pytest.mark.parametrize("line_Hz", [119.0, 121.5])
def test_diagnosis_names_the_planted_mechanism(line_Hz):
    k, m = 4.0e8, 213.0
    axial = axial_resonance(LinearOscillator(k, m, 0.02 * 2 * math.sqrt(k * m)), [0.0], 0, 700.0)
    ranked, missing = rank_mechanisms(_planted_set(axial), line_Hz)
    assert [r.mechanism.name for r in ranked] == ["axial resonance"]
    assert len(missing) == len(MECHANISMS) - 1
    assert ranked[0].distance_Hz == pytest.approx(abs(line_Hz - axial.frequency_Hz))


def test_ranking_prefers_the_near_line_then_the_amplitude():
    from thrustdyn.studies.ssv.mechanism import Mechanism

    a = Mechanism("axial resonance", True, 140.0, 50.0, uncertainty_Hz=5.0)
    b = Mechanism("bending mode via collar tilt", True, 160.0, 3.0, uncertainty_Hz=20.0)
    c = Mechanism("dead-band rattling", True, 300.0, None, uncertainty_Hz=50.0,
                  band_Hz=(250.0, 350.0))
    ranked, _ = rank_mechanisms([a, b, c], 142.0)
    assert [r.mechanism.name for r in ranked][:2] == ["axial resonance",
                                                       "bending mode via collar tilt"]
    # both within one uncertainty of 150 Hz: the measured 3 µm picks the bending mode
    ranked, _ = rank_mechanisms([a, b, c], 144.0, amplitude_um=3.0)
    assert ranked[0].mechanism.name == "bending mode via collar tilt"
    ranked, _ = rank_mechanisms([a, b, c], 300.0)
    assert ranked[0].mechanism.name == "dead-band rattling" and ranked[0].distance_Hz == 0.0


def _planted_bending():
    """The tilting disk of test_bending_mode_of_a_tilting_disk_seen_by_the_probe (120 Hz)."""
    from thrustdyn.models.coupled import AxialProbe, CollarSpec, coupled_rotor
    from thrustdyn.models.lateral import BearingSupport, Disk, Material, Rotor, ShaftElement
    from thrustdyn.studies.ssv.bending import bending_mode

    m, I_d = 20.0, 0.22
    law = LinearCollarLaw(m * (2 * math.pi * 400.0) ** 2, I_d * (2 * math.pi * 120.0) ** 2,
                          c_axial=50.0, c_tilt=1.0)
    stub = ShaftElement.build(length_m=0.01, outer_diameter_m=0.05)
    material = Material.build(young_Pa=2e13, shear_Pa=8e12, density_kg_m3=1.0)
    disk = Disk.build(node=0, mass_kg=m, polar_inertia_kg_m2=0.4, diametral_inertia_kg_m2=I_d)
    rotor = Rotor.build(elements=(stub,), material=material, disks=(disk,),
                        bearings=(BearingSupport.isotropic(0, m * (2 * math.pi * 60.0) ** 2),))
    system = coupled_rotor(rotor, {"b": CollarSpec(0, (0.06, 0.15))}, {"b": law}, speed_rpm=0.0)
    return bending_mode(system, AxialProbe(0, 0.12), input_node=0, lateral_force_N=700.0), 120.0


def _planted_rattling():
    k, m, W, end, far = 4.0e8, 213.0, 2.0e3, 40e-6, 240e-6
    mech = dead_band_rattling(clearance_wall_law(k, end, far), m, W, (end, far), 0.0,
                              min_amplitude_m=1e-6)
    return mech, math.sqrt(mech.band_Hz[0] * mech.band_Hz[1])


def _planted_cycle():
    return (limit_cycle(lambda p: Lienard(p, sigma=-1.0), "p", 0.04, (-0.5, 0.5), 0,
                        harmonics=5, n_steps=5), 1 / (2 * math.pi))


@pytest.mark.parametrize("plant, name", [
    (_planted_bending, "bending mode via collar tilt"),
    (_planted_rattling, "dead-band rattling"),
    (_planted_cycle, "limit cycle"),
])
def test_the_map_and_the_diagnosis_name_each_planted_mechanism(plant, name):
    """Exactly one mechanism planted (the others absent): the map's dominant mechanism and the
    diagnosis of a line 2 % off its closed-form frequency both name it, at that frequency."""
    from thrustdyn.studies.ssv.map import dominant

    mech, f_exact = plant()
    assert mech.present and mech.name == name
    records = [m.to_dict() for m in _planted_set(mech)]
    assert dominant(records)["name"] == name
    ranked, missing = rank_mechanisms(_planted_set(mech), 1.02 * f_exact)
    assert [r.mechanism.name for r in ranked] == [name]
    assert len(missing) == len(MECHANISMS) - 1
    assert ranked[0].mechanism.frequency_Hz == pytest.approx(f_exact, rel=1e-2)


def test_an_undamped_bending_mode_predicts_no_amplitude():
    """The tilting disk with no tilt damping (nor any other on the tilt mode): the linear
    gain at resonance is 1/ζ round-off, so the line is there but no amplitude is predicted."""
    from thrustdyn.models.coupled import AxialProbe, CollarSpec, coupled_rotor
    from thrustdyn.models.lateral import BearingSupport, Disk, Material, Rotor, ShaftElement
    from thrustdyn.studies.ssv.bending import bending_mode

    m, I_d = 20.0, 0.22
    law = LinearCollarLaw(m * (2 * math.pi * 400.0) ** 2, I_d * (2 * math.pi * 120.0) ** 2,
                          c_axial=50.0, c_tilt=0.0)
    stub = ShaftElement.build(length_m=0.01, outer_diameter_m=0.05)
    material = Material.build(young_Pa=2e13, shear_Pa=8e12, density_kg_m3=1.0)
    disk = Disk.build(node=0, mass_kg=m, polar_inertia_kg_m2=0.4, diametral_inertia_kg_m2=I_d)
    rotor = Rotor.build(elements=(stub,), material=material, disks=(disk,),
                        bearings=(BearingSupport.isotropic(0, m * (2 * math.pi * 60.0) ** 2),))
    system = coupled_rotor(rotor, {"b": CollarSpec(0, (0.06, 0.15))}, {"b": law}, speed_rpm=0.0)
    mech = bending_mode(system, AxialProbe(0, 0.12), input_node=0, lateral_force_N=700.0)
    assert mech.present and mech.frequency_Hz == pytest.approx(120.0, rel=1e-2)
    assert mech.amplitude_um is None and "undamped" in mech.reason
