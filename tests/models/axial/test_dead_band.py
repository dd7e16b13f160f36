"""A one-mass chain whose bearings float in dead bands at zero load (issue 20, item 3): the
static state is a set; its faces are where the first film engages, and the modes there use
that face's law at its band edge (closed form for one DOF: ω² = k_face/m)."""

import numpy as np
import pytest

from thrustdyn.bearing import BearingCurves, SideTable
from thrustdyn.case.axial import one_mass_chain
from thrustdyn.models.axial.dead_band import dead_band_state
from thrustdyn.solvers.linear import linear_modes_at

CL = 260e-6
MASS = 213.0


def _table(end_m):
    s = np.geomspace(8e-6, end_m, 12)
    w, c = 1e5 * (50e-6 / s) ** 2, 1e5 * (50e-6 / s) ** 3
    return SideTable(position_m=s, film_m=s, load_N=w, damping_N_s_m=c, damping_frozen_N_s_m=c,
                     damping_free_N_s_m=c, h_min_m=0.8 * s, p_max_Pa=1e6 + 0 * s,
                     T_max_K=330.0 + 0 * s, n_pads=6, dry_beyond=True)


def _law(direct_end, reverse_end):
    return BearingCurves(clearance_m=CL, direct=_table(direct_end), reverse=_table(reverse_end),
                         position_m=np.linspace(8e-6, CL - 8e-6, 9))


def test_zero_load_in_the_bands_is_a_set_ending_at_the_first_faces():
    laws = {"bearing-1": _law(60e-6, 90e-6), "bearing-2": _law(80e-6, 70e-6)}
    chain = one_mass_chain(laws, shaft_mass_kg=MASS, static_load_N=0.0)
    state = dead_band_state(chain)
    assert state is not None
    assert state.bands_um["bearing-1"] == pytest.approx([60.0, 170.0])
    low, high = state.faces
    # bearing-2 faces the other way (x = x_ref − u): with the shaft moving −u bearing-1's x
    # falls towards its direct edge (70 µm away) and bearing-2's rises to its reverse edge
    # (60 µm away), which engages first
    assert (low.face, low.bearing, low.position_um) == ("reverse", "bearing-2",
                                                        pytest.approx(190.0))
    assert low.state_m == pytest.approx([-60e-6])
    # shaft +u: bearing-1's reverse edge (40 µm) before bearing-2's direct edge (50 µm)
    assert (high.face, high.bearing, high.position_um) == ("reverse", "bearing-1",
                                                           pytest.approx(170.0))
    assert high.state_m == pytest.approx([40e-6])
    for face, end in ((low, 70e-6), (high, 90e-6)):  # the reverse sides' own positions
        modes = linear_modes_at(chain, face.state_m)
        k_face = 2e5 * 50e-6 ** 2 / end ** 3  # −dW/ds of W = 1e5 (50 µm/s)² at the edge
        assert modes.undamped_frequency_Hz[0] == pytest.approx(
            np.sqrt(k_face / MASS) / (2 * np.pi), rel=1e-6)


def test_a_static_load_puts_the_state_back_on_a_point():
    laws = {"bearing-1": _law(60e-6, 90e-6), "bearing-2": _law(80e-6, 70e-6)}
    chain = one_mass_chain(laws, shaft_mass_kg=MASS, static_load_N=2e5)
    assert dead_band_state(chain) is None
    eq = chain.equilibrium
    # the load passes from the loader through bearing-1's film and the shaft to bearing-2's:
    # both carry it, each on one face, out of its band
    np.testing.assert_allclose(np.abs(eq.film_force_N), 2e5, rtol=1e-9)
    for name, x in zip(eq.film_names, eq.film_position_m):
        low, high = laws[name].dead_band_m
        assert not low < x < high


def test_the_one_mass_model_declares_its_laws_jumps_at_the_shaft_positions():
    """OneMassAxialModel.force_jumps: where each collar reaches its law's dry end, the jump of
    f(u, v) there equals the model's own internal force a hair above minus a hair below (at two
    velocities: the damping's jump is the velocity term)."""
    from thrustdyn.models.axial import OneMassAxialModel
    from thrustdyn.solvers.system import force_jumps

    law = _law(60e-6, 90e-6)
    model = OneMassAxialModel(MASS, (law,), static_load_N=2e4, load_mode="shaft")
    jumps = force_jumps(model)
    assert len(jumps) == 2
    eps = 1e-15
    for j in jumps:
        for v in (0.0, 0.01):
            u = np.array([[j.position_m - eps, j.position_m + eps]])
            f = model.internal_force(u, np.full((1, 2), v))[0][0]
            assert j.jump_N(np.array([v]))[0] == pytest.approx(f[1] - f[0], rel=1e-6)
