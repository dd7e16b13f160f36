"""modes_and_roots(classify="least damped") (a stability map's point) labels its one mode and
its non-decaying roots exactly as classifying every mode does."""

import numpy as np
import pytest

from thrustdyn.errors import InputError
from thrustdyn.models.pad_stability import PadSet, assemble, least_damped, modes_and_roots

N_PADS = 6
K = np.array([[2.0e8, 3.0e6, -1.0e6], [2.5e6, 4.0e4, 6.0e2], [-8.0e5, -5.0e2, 3.0e4]])
C = np.array([[4.0e4, 5.0e2, -1.0e2], [4.0e2, 9.0, 0.5], [-1.0e2, 0.4, 7.0]])


def _system(k_direct, k_reverse=K):
    """Six identical pads per side: degenerate clusters of the pad patterns n >= 1."""
    pads = [PadSet(side=side, n_pads=N_PADS, sign=sign, K=k, C=C, pitch_inertia_kg_m2=1.2e-3,
                   roll_inertia_kg_m2=0.9e-3)
            for side, sign, k in (("direct", 1.0, k_direct), ("reverse", -1.0, k_reverse))]
    return assemble(pads, 213.0)


def _label(mode):
    return (mode.eigenvalue, mode.kind, mode.side, mode.wave_number, mode.energy_fractions)


def _root_label(root):
    return (root.decay_rate_1_s, root.kind, root.side, root.energy_fractions)


@pytest.mark.parametrize("k_direct", [
    K,                                               # mirror sides: degenerate clusters
    K * np.array([[1.0], [1.3], [0.8]]),             # one side stiffer
    K * np.array([[1.0, 1.0, 1.0], [1.0, -1.0, 1.0], [1.0, 1.0, 1.0]]),  # pitch diverges
])
def test_least_damped_mode_and_growing_roots_as_among_all(k_direct):
    system = _system(k_direct)
    every, roots = modes_and_roots(system)
    one, growing = modes_and_roots(system, "least damped")
    assert len(one) == 1
    assert _label(one[0]) == _label(least_damped(every))
    assert [_root_label(r) for r in growing] == [
        _root_label(r) for r in roots if r.decay_rate_1_s <= 0.0]


def test_a_diverging_pad_is_kept_among_the_roots():
    """A negative pitch stiffness: a real root grows (the map's ζ = −1 stand-in needs it)."""
    diverging = K * np.array([[1.0, 1.0, 1.0], [1.0, -1.0, 1.0], [1.0, 1.0, 1.0]])
    _, growing = modes_and_roots(_system(diverging), "least damped")
    assert growing and all(r.decay_rate_1_s < 0.0 for r in growing)
    assert "pad pitch" in {r.kind for r in growing}


def test_unknown_classify_is_refused():
    with pytest.raises(InputError, match="classify"):
        modes_and_roots(_system(K), "some")
