"""Collar tilt DOFs of the pad-stability linear model against the bearing layer's collar map.

References the tests check against (none produced by the model under test):
- bearing.collar_law: Z_c = Σ_k E_kᵀ·Z_eff,k(ω)·E_k with condensed_pad_impedance per pad;
- massless pads on rigid pivots: Z_eff = z(s)·e₀e₀ᵀ (z the reduced pad impedance), so the tilt
  block of N equally spaced pads is (N r_p²/2)·z(s)·I and the collar tilt obeys the scalar
  equation I·s² + k_t + Σ_sides (N r_p²/2)·z(s) = 0, a quartic in s after multiplying by the
  determinant of the pads' tilt block (numpy.roots).
"""

from __future__ import annotations

import numpy as np
import pytest
from numpy.polynomial import Polynomial

from thrustdyn.bearing.collar_law import condensed_pad_impedance, pad_plane_map
from thrustdyn.errors import InputError
from thrustdyn.models.pad_stability.linear import (
    KINDS, CollarTilt, PadSet, assemble, collar_impedance, collar_impedance_matrix, modes,
    modes_and_roots,
)

ROTOR_KG = 213.0


def _film(seed: int, light: bool = False):
    """A non-symmetric pad film (K, C) of realistic size, rows (W, M_pitch, M_roll)."""
    rng = np.random.default_rng(seed)
    scale_k = np.array([[2e8, 5e5, 1e5], [5e5, 3e3, 3e2], [1e5, 3e2, 2e3]])
    K = scale_k * (1.0 + 0.3 * rng.standard_normal((3, 3)))
    K[0, 0], K[1, 1], K[2, 2] = 2e8, 3e3, 2e3
    C = (1e-3 if light else 1e-2) * scale_k * (1.0 + 0.3 * rng.standard_normal((3, 3)))
    C[0, 0], C[1, 1], C[2, 2] = (abs(C[i, i]) for i in range(3))
    return K, C


def _sets(*, compliant=False, J=2e-4, light=False, aligned=False, n_reverse=5):
    Kd, Cd = _film(1, light)
    Kr, Cr = _film(1 if aligned else 2, light)
    extra = dict(pivot_stiffness_N_m=8e8, pad_mass_kg=0.4, pivot_damping_N_s_m=3e3) if compliant else {}
    direct = PadSet(side="direct", n_pads=6, sign=1.0, K=Kd, C=Cd, pitch_inertia_kg_m2=J,
                    roll_inertia_kg_m2=J, pivot_radius_m=0.1, pivot_angle_rad=0.3, **extra)
    reverse = PadSet(side="reverse", n_pads=6 if aligned else n_reverse, sign=-1.0, K=Kr, C=Cr,
                     pitch_inertia_kg_m2=J, roll_inertia_kg_m2=J,
                     pivot_radius_m=0.1 if aligned else 0.09,
                     pivot_angle_rad=0.3 if aligned else -0.2, **extra)
    return direct, reverse


TILT = CollarTilt(inertia_kg_m2=0.5, stiffness_N_m_rad=1e6, damping_N_m_s_rad=20.0)


def _bearing_layer_impedance(sets, omega):
    """Σ_k E_kᵀ Z_eff,k(ω) E_k of bearing.collar_law (E_k = ±pad_plane_map, + direct)."""
    Z = np.zeros((3, 3), dtype=complex)
    for ps in sets:
        n = ps.n_pads
        psi = 2 * np.pi * np.arange(n) / n + ps.pivot_angle_rad
        k_p = np.inf
        if np.isfinite(ps.pivot_stiffness_N_m):
            # the model's pad mass on the pivot: an effective spring k_p − ω²m_p (+ iωc_p)
            k_p = ps.pivot_stiffness_N_m - omega**2 * ps.pad_mass_kg
        for p in psi:
            E = ps.sign * pad_plane_map(ps.pivot_radius_m * np.array([np.cos(p), np.sin(p)]),
                                        ps.pivot_radius_m)
            if np.isfinite(k_p):
                Z_eff = _condensed_with_pivot_damping(ps.K, ps.C, omega, ps.pitch_inertia_kg_m2,
                                                      k_p, ps.pivot_damping_N_s_m)
            else:
                Z_eff = condensed_pad_impedance(ps.K, ps.C, omega, ps.pitch_inertia_kg_m2)
            Z += E.T @ Z_eff @ E
    return Z


def _condensed_with_pivot_damping(K, C, omega, J, k_p_eff, c_p):
    """Z_eff of a pad on a compliant pivot with pivot damping: condensed_pad_impedance's
    formula Z − Z·(Z + D)⁻¹·Z (all three pad DOFs move) with the complex pivot spring
    D_00 = k_p − ω²m_p + iωc_p; without damping the bearing layer's function itself."""
    if c_p == 0.0:
        return condensed_pad_impedance(K, C, omega, J, k_p_eff)
    Z = np.asarray(K, float) + 1j * omega * np.asarray(C, float)
    D = np.diag([k_p_eff + 1j * omega * c_p, -omega**2 * J, -omega**2 * J])
    return Z - Z @ np.linalg.solve(Z + D, Z)


# (a) tilts off: the axial-only model is today's
def test_tilts_off_is_the_axial_model():
    sets = _sets(compliant=True)
    plain = assemble(sets, ROTOR_KG)
    assert plain.collar_tilt is None and plain.n_collar == 1
    tilted = assemble(sets, ROTOR_KG, TILT)
    assert tilted.n_collar == 3 and [d.coordinate for d in tilted.dofs[:3]] == [
        "axial", "tilt_x", "tilt_y"]
    # the tilted system with its tilt rows and columns removed is the axial-only one
    keep = [0] + list(range(3, len(tilted.dofs)))
    for a, b in ((plain.mass, tilted.mass), (plain.damping, tilted.damping),
                 (plain.stiffness, tilted.stiffness)):
        np.testing.assert_allclose(a, b[np.ix_(keep, keep)], rtol=1e-14, atol=0.0)
    assert plain.dofs == tuple(tilted.dofs[i] for i in keep)
    # the axial collar DOF: the axial entry of the 3x3 impedance (tilts held)
    omega = np.array([0.0, 300.0, 3000.0])
    np.testing.assert_allclose(collar_impedance(tilted, omega),
                               collar_impedance_matrix(tilted, omega)[:, 0, 0], rtol=0, atol=0)
    np.testing.assert_allclose(collar_impedance(plain, omega),
                               collar_impedance_matrix(tilted, omega)[:, 0, 0], rtol=1e-10)
    np.testing.assert_allclose(collar_impedance(plain, omega),
                               collar_impedance_matrix(plain, omega)[:, 0, 0], rtol=1e-12)
    # mode kinds and energy groups of the axial-only model are today's six
    assert KINDS[:6] == ("collar axial", "pad axial", "pad pitch", "pad roll",
                         "pad pitch-roll", "coupled")
    for m in modes(plain):
        assert m.kind != "collar tilt" and "collar tilt" not in m.energy_fractions


# (b) the assembled 3x3 collar impedance is the bearing layer's Σ E_kᵀ Z_eff,k E_k
@pytest.mark.parametrize("compliant, n_reverse", [(False, 5), (True, 5), (False, 1), (True, 2)])
def test_collar_impedance_matrix_matches_bearing_layer(compliant, n_reverse):
    """N = 1 and 2 reverse pads break the N-fold symmetry: axial–tilt coupling and an
    anisotropic tilt block that depends on the pivot angles."""
    sets = _sets(compliant=compliant, n_reverse=n_reverse)
    system = assemble(sets, ROTOR_KG, TILT)
    omega = np.array([0.0, 150.0, 2500.0])
    Z = collar_impedance_matrix(system, omega)
    assert Z.shape == (3, 3, 3)
    for i, w in enumerate(omega):
        ref = _bearing_layer_impedance(sets, w)
        scale = np.sqrt(np.outer(np.abs(np.diag(ref)), np.abs(np.diag(ref))))
        assert np.max(np.abs(Z[i] - ref) / scale) < 1e-8
        assert np.all(np.abs(np.diag(ref)) > 0)


# (c) aligned, symmetric pads: decoupled blocks; the collar tilt mode's closed form
def test_symmetric_pads_decouple_axial_and_tilt():
    system = assemble(_sets(aligned=True), ROTOR_KG, TILT)
    for Z in collar_impedance_matrix(system, np.array([0.0, 400.0, 4000.0])):
        diag = np.abs(np.diag(Z))
        for i, j in ((0, 1), (0, 2), (1, 0), (2, 0)):
            assert abs(Z[i, j]) < 1e-10 * np.sqrt(diag[i] * diag[j])
        # N-fold symmetry: the tilt block is isotropic plus skew, [[A, B], [-B, A]]
        assert abs(Z[1, 1] - Z[2, 2]) < 1e-10 * diag[1]
        assert abs(Z[1, 2] + Z[2, 1]) < 1e-10 * diag[1]


def test_collar_tilt_eigenvalue_closed_form_massless_pads():
    J = 1e-10                       # massless pads: ω²J ≪ the pads' film tilt stiffness
    sets = _sets(aligned=True, light=True, J=J)
    tilt = CollarTilt(inertia_kg_m2=0.5, stiffness_N_m_rad=1e6)
    system = assemble(sets, ROTOR_KG, tilt)
    found, non_oscillating = modes_and_roots(system)
    tilt_modes = [m for m in found if m.kind == "collar tilt"]
    tilt_roots = [-r.decay_rate_1_s for r in non_oscillating if r.kind == "collar tilt"]
    # closed form: (I s² + k_t)·det Z_PP(s) + a·num(s) = 0, z = num/det, a = Σ N r_p²/2
    K, C = np.asarray(sets[0].K), np.asarray(sets[0].C)
    Zp = [[Polynomial([K[i, j], C[i, j]]) for j in range(3)] for i in range(3)]
    det = Zp[1][1] * Zp[2][2] - Zp[1][2] * Zp[2][1]
    num = Zp[0][0] * det - (Zp[0][1] * (Zp[2][2] * Zp[1][0] - Zp[1][2] * Zp[2][0])
                            + Zp[0][2] * (Zp[1][1] * Zp[2][0] - Zp[2][1] * Zp[1][0]))
    a = sum(ps.n_pads * ps.pivot_radius_m**2 / 2 for ps in sets)
    char = Polynomial([tilt.stiffness_N_m_rad, 0.0, tilt.inertia_kg_m2]) * det + a * num
    roots = char.roots()
    assert char.degree() == 4
    # each root (one of a conjugate pair) is a collar tilt mode twice (a_x and a_y), and the
    # massless pads' relaxation (the real roots) carries the collar tilt too
    real = np.abs(roots.imag) <= 1e-9 * np.abs(roots)
    kept = roots[(roots.imag > 0) & ~real]
    assert len(tilt_modes) == 2 * kept.size
    for r in kept:
        close = [m for m in tilt_modes if abs(m.eigenvalue - r) < 1e-5 * abs(r)]
        assert len(close) == 2
    # the real roots are non-oscillating roots, not modes (each twice, too)
    assert len(tilt_roots) == 2 * int(real.sum())
    for r in roots[real].real:
        assert len([x for x in tilt_roots if abs(x - r) < 1e-5 * abs(r)]) == 2
    oscillatory = [m for m in tilt_modes if m.frequency_Hz > 10.0]
    assert len(oscillatory) == 2
    for m in oscillatory:
        assert m.energy_fractions["collar tilt"] > 0.99
    tilt_modes = oscillatory
    # the assembled pencil is singular at λ, and λ solves the condensed scalar equation
    lam = tilt_modes[0].eigenvalue
    P = system.mass * lam**2 + system.damping * lam + system.stiffness
    s = np.linalg.svd(P, compute_uv=False)
    assert s[-1] < 1e-9 * s[0]
    z = num(lam) / det(lam)
    assert abs(tilt.inertia_kg_m2 * lam**2 + tilt.stiffness_N_m_rad + a * z) < 1e-4 * (
        tilt.inertia_kg_m2 * abs(lam) ** 2)


def test_collar_tilt_eigenvalue_solves_condensed_equation_with_pad_inertia():
    """With real pad inertia: λ of a collar tilt mode solves I s² + c_t s + k_t + A ± iB = 0,
    A, B of the bearing layer's tilt block continued to complex frequency (ω = −i·s)."""
    sets = _sets(aligned=True, J=2e-4)
    system = assemble(sets, ROTOR_KG, TILT)
    tilt_modes = [m for m in modes(system) if m.kind == "collar tilt"]
    assert tilt_modes
    for m in tilt_modes:
        lam = m.eigenvalue
        Z = _bearing_layer_impedance(sets, -1j * lam)
        own = TILT.inertia_kg_m2 * lam**2 + TILT.damping_N_m_s_rad * lam + TILT.stiffness_N_m_rad
        residual = min(abs(own + Z[1, 1] + 1j * Z[1, 2]), abs(own + Z[1, 1] - 1j * Z[1, 2]))
        assert residual < 1e-8 * TILT.inertia_kg_m2 * abs(lam) ** 2


# (d) bad input
@pytest.mark.parametrize("kwargs, field", [
    (dict(inertia_kg_m2=0.0, stiffness_N_m_rad=1e6), "collar_tilt_inertia_kg_m2"),
    (dict(inertia_kg_m2=-1.0, stiffness_N_m_rad=1e6), "collar_tilt_inertia_kg_m2"),
    (dict(inertia_kg_m2=float("nan"), stiffness_N_m_rad=1e6), "collar_tilt_inertia_kg_m2"),
    (dict(inertia_kg_m2=0.5, stiffness_N_m_rad=-1.0), "collar_tilt_stiffness_N_m_rad"),
    (dict(inertia_kg_m2=0.5, stiffness_N_m_rad=1e6, damping_N_m_s_rad=-2.0),
     "collar_tilt_damping_N_m_s_rad"),
])
def test_bad_collar_tilt_input(kwargs, field):
    with pytest.raises(InputError) as info:
        CollarTilt(**kwargs)
    assert info.value.field == field


def test_tilts_need_pivots_and_the_collar():
    import dataclasses

    direct, reverse = _sets()
    with pytest.raises(InputError) as info:
        assemble([dataclasses.replace(direct, pivot_radius_m=None), reverse], ROTOR_KG, TILT)
    assert info.value.field == "pivot_radius_m"
    with pytest.raises(InputError) as info:
        assemble([direct, reverse], None, TILT)
    assert info.value.field == "collar_tilt"
