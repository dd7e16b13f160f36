"""The noise-floor helper (solvers/noise_floor.py): what is floored, what is kept."""

from __future__ import annotations

import numpy as np
import pytest

from thrustdyn.solvers.noise_floor import (
    BELOW_FLOOR, ENERGY_SHARE, LINEAR_RESPONSE, NoiseFloor, harmonic_balance_floor,
    masked_phase, reported, reported_text, spectrum_floor,
)


def test_values_at_or_below_the_floor_become_exact_zeros_and_the_rest_is_kept():
    floor = NoiseFloor("test", 1e-12, "why")
    scale = np.array([1.0, 1.0, 2.0, 0.0])
    values = np.array([1e-12, 1.1e-12 + 0j, -2e-12, 1e-300], dtype=complex)
    out = floor.masked(values, scale)
    assert out.dtype == values.dtype
    assert out[0] == 0 and out[2] == 0 and out[3] == 1e-300  # a zero scale floors only 0
    assert out[1] == values[1]  # above: the value, not a rounded one
    assert np.isnan(masked_phase(out, out == 0)[0]) and masked_phase(out, out == 0)[1] == 0.0


def test_attributes_and_summary_entries_say_below_the_floor():
    a = ENERGY_SHARE.attrs(1.0)
    assert a["noise_floor"] == pytest.approx(1e-12) and a["noise_floor_kind"]
    assert "noise_floor" not in LINEAR_RESPONSE.attrs()  # its scale is per frequency
    assert reported(2.5e-30, True) == BELOW_FLOOR and reported(2.5, False) == 2.5
    assert reported_text(BELOW_FLOOR, str) == "below the floor"
    assert reported_text(0.5, lambda v: f"{v:.1f} m") == "0.5 m"


def test_solver_floors_follow_their_tolerances():
    assert harmonic_balance_floor(1e-10).relative == 1e-10
    assert spectrum_floor(1e-6, 2.5e-4).relative == 2.5e-4
    assert spectrum_floor(1e-6, 0.0).relative == 1e-6
