"""`thrustdyn modes`, `coupled` and `pad-stability` report the same rig state's axial mode
consistently (issue 19, item 2): one engine, one convention (natural frequency |λ|/2π, damped
frequency Im λ/2π, ζ).

The state: bearing #1 alone at 600 µm, 9000 rpm, 55 °C, no load (the Table 4 shaft-speed
case), rotor 213 kg. What the commands compute there:

- ``modes``: the one-mass model on the bearing's free-tilt curves (massless pads, quasi-static
  THD), a rigid shaft: f_n = 87.0 Hz, f_d = 71.5 Hz, ζ = 0.569.
- ``coupled``: the FE rotor with axial bar elements and the 3-DOF collar law on the same curves.
  With a rigid axial shaft it is the same model as ``modes`` (its axial DOF splits off exactly:
  aligned, centred collar), and the mode agrees to 1e-9. The command's default axial shaft is
  the bar: then f_n = 87.1 Hz (+0.12 %: the shaft's axial flexibility in series with the film),
  ζ = 0.566 and f_d = 71.8 Hz. The issue's "87.0 vs 71.8 Hz" was the natural frequency of one
  against the damped frequency of the other (and 0.12 % of model).
- ``pad-stability``: the collar with every pad (pad inertia, tilt relaxing at a finite rate
  K_tt/C_tt, frozen or quasi-static film temperature): a different model, 92-93 Hz. On its own
  matrices the engine gives the same modes whichever model layer asks (1e-9); its film state is
  the curves' state (its static impedance, quasi-static THD, equals the curves' stiffness to the
  curves' interpolation, 1e-4).
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from support.coupled_rig import rig_collar_laws, rig_coupled
from thrustdyn.models.axial import OneMassAxialModel
from thrustdyn.models.coupled import coupled_modes
from thrustdyn.models.pad_stability import collar_impedance, modes_and_roots, pad_stability
from thrustdyn.solvers.linear import linear_modes, linear_modes_at, select_mode

SPEED_RPM = 9000.0
ROTOR_KG = 213.0


@pytest.fixture(scope="module")
def speed_case(tmp_path_factory):
    laws = rig_collar_laws(600.0, cache_dir=tmp_path_factory.mktemp("modal-consistency"),
                           n_positions=21, speed_rpm=SPEED_RPM, bearings=("decamillo-1",))
    one_mass = OneMassAxialModel(ROTOR_KG, tuple(c for _, c, _ in laws.values()))
    return laws, linear_modes_at(one_mass, np.array([one_mass.equilibrium_position_m]))


def _axial_mode(m):
    """Largest axial energy share; ties at round-off to the lowest natural frequency."""
    return select_mode(m.axial_energy_fraction, m.natural_frequency_Hz, largest=True)


def test_modes_and_coupled_agree_on_the_same_model_to_1e_9(speed_case):
    laws, one = speed_case
    assert one.n_modes == 1 and not one.overdamped[0]
    coupled = coupled_modes(rig_coupled(laws, speed_rpm=SPEED_RPM, axial_shaft="rigid"),
                            max_frequency_Hz=400.0)
    j = _axial_mode(coupled)
    assert coupled.kind[j] == "axial"
    for name in ("natural_frequency_Hz", "damped_frequency_Hz", "damping_ratio"):
        assert getattr(coupled, name)[j] == pytest.approx(getattr(one, name)[0], rel=1e-9), name
    # the one convention, in both: f_d = f_n·√(1 − ζ²)
    for f_n, f_d, z in ((one.natural_frequency_Hz[0], one.damped_frequency_Hz[0],
                         one.damping_ratio[0]),
                        (coupled.natural_frequency_Hz[j], coupled.damped_frequency_Hz[j],
                         coupled.damping_ratio[j])):
        assert f_d == pytest.approx(f_n * math.sqrt(1 - z * z), rel=1e-12)


def test_the_commands_87_and_71_8_Hz_are_natural_and_damped_frequency(speed_case):
    """The coupled command's default (axial bar shaft) is a slightly different model: the
    difference between the two reports is mostly natural vs damped frequency."""
    laws, one = speed_case
    bar = coupled_modes(rig_coupled(laws, speed_rpm=SPEED_RPM), max_frequency_Hz=400.0)
    j = _axial_mode(bar)
    assert round(float(one.natural_frequency_Hz[0]), 1) == 87.0
    assert round(float(bar.damped_frequency_Hz[j]), 1) == 71.8
    # the bar's axial flexibility: +0.12 % on f_n, −0.7 % on ζ (a series spring, not 1e-9)
    assert bar.natural_frequency_Hz[j] / one.natural_frequency_Hz[0] - 1 == pytest.approx(
        1.17e-3, rel=0.05)
    assert bar.damping_ratio[j] / one.damping_ratio[0] - 1 == pytest.approx(-6.8e-3, rel=0.05)


def test_pad_stability_modes_are_the_engines_modes_of_its_matrices(speed_case):
    laws, one = speed_case
    bearing = laws["decamillo-1"][0]
    r = pad_stability(bearing, rotor_mass_kg=ROTOR_KG, thermal_perturbation=True)
    found, roots = modes_and_roots(r.system)
    ref = linear_modes(r.system.mass, r.system.stiffness, r.system.damping)
    osc = ~ref.overdamped
    assert len(found) == int(osc.sum()) and len(roots) == ref.non_oscillating_decay_rate_1_s.size
    np.testing.assert_allclose(np.sort([m.natural_frequency_Hz for m in found]),
                               np.sort(ref.natural_frequency_Hz[osc]), rtol=1e-9)
    np.testing.assert_allclose(np.sort([m.damped_frequency_Hz for m in found]),
                               np.sort(ref.damped_frequency_Hz[osc]), rtol=1e-9)
    # the same film state as the curves of `modes` (quasi-static THD, massless free tilt) ...
    assert collar_impedance(r.system, 0.0).real == pytest.approx(one.stiffness_N_m[0, 0],
                                                                 rel=1e-4)
    # ... but a different model: the pads' inertia and finite tilt relaxation raise the mode
    j = select_mode([m.energy_fractions["collar axial"] for m in found],
                    [m.natural_frequency_Hz for m in found], largest=True)
    assert found[j].kind == "collar axial"
    assert 1.05 < found[j].natural_frequency_Hz / one.natural_frequency_Hz[0] < 1.10
