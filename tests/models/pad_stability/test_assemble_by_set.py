"""``assemble`` (one element per pad set) gives bit for bit the matrices of the pad-by-pad
element list (each pad's film, pivot spring and tilt dampers as elements of their own) through
the generic Assembly: rigid and compliant pivots, a held collar, and the collar tilt DOFs."""

from __future__ import annotations

import numpy as np
import pytest

from thrustdyn.bearing.collar_law import pad_plane_map
from thrustdyn.models.assembly import GROUND, Assembly, LinearElement, point_mass, spring
from thrustdyn.models.pad_stability import PadSet, assemble
from thrustdyn.models.pad_stability.linear import COLLAR_DOFS, CollarTilt, _dof_name


def _pad_by_pad(system, rotor_mass_kg, collar_tilt):
    """M, K, C from one element per pad film, pivot and tilt damper (the reference layout)."""
    dofs = system.dofs
    names = [_dof_name(d) for d in dofs]
    physical = list(dict.fromkeys(list(COLLAR_DOFS) + names))
    elements = [point_mass(name, d.mass) for name, d in zip(names, dofs)]
    collar = 0 if rotor_mass_kg is not None else None
    index = {(d.side, d.pad, d.coordinate): i for i, d in enumerate(dofs)}
    for ps in system.pad_sets:
        pivots = ps.pivot_points_m() if collar_tilt is not None else None
        for k in range(ps.n_pads):
            w = index.get((ps.side, k, "axial"))
            a, b = index[(ps.side, k, "pitch")], index[(ps.side, k, "roll")]
            if collar_tilt is None:
                local = [collar, w, a, b]
                keep = [i for i, j in enumerate(local) if j is not None]
                T = np.array([[ps.sign, -1.0, 0.0, 0.0], [0.0, 0.0, 1.0, 0.0],
                              [0.0, 0.0, 0.0, 1.0]])[:, keep]
            else:
                local = [0, 1, 2, w, a, b]
                keep = [i for i, j in enumerate(local) if j is not None]
                E = ps.sign * pad_plane_map(pivots[k], ps.pivot_radius_m)
                T = np.hstack([E, np.eye(3) * [-1.0, 1.0, 1.0]])[:, keep]
            rows = tuple(names[local[i]] for i in keep)
            elements.append(LinearElement(rows, stiffness=T.T @ ps.K @ T, damping=T.T @ ps.C @ T))
            if w is not None:
                elements.append(spring(names[w], GROUND, ps.pivot_stiffness_N_m,
                                       ps.pivot_damping_N_s_m))
            for tilt in (a, b):
                elements.append(spring(names[tilt], GROUND, 0.0, ps.tilt_damping_N_m_s_rad))
    if collar_tilt is not None:
        for i in (1, 2):
            elements.append(spring(names[i], GROUND, collar_tilt.stiffness_N_m_rad,
                                   collar_tilt.damping_N_m_s_rad))
    M, K, C, _ = Assembly(physical, elements, coordinates=[(n,) for n in names]).matrices
    return M, K, C


def _sets(compliant):
    rng = np.random.default_rng(7)
    out = []
    for side, sign, n in (("direct", 1.0, 6), ("reverse", -1.0, 8)):
        K = rng.standard_normal((3, 3)) * np.array([1e8, 1e6, 1e6])[:, None] * [1, 1e-2, 1e-2]
        C = rng.standard_normal((3, 3)) * 1e3
        extra = dict(pivot_stiffness_N_m=3e8, pad_mass_kg=0.4, pivot_damping_N_s_m=120.0) \
            if compliant else {}
        out.append(PadSet(side=side, n_pads=n, sign=sign, K=K, C=C,
                          pitch_inertia_kg_m2=1.3e-3 * (1 + 0.1 * sign),
                          roll_inertia_kg_m2=6.8e-4, tilt_damping_N_m_s_rad=0.37,
                          pivot_radius_m=0.05, pivot_angle_rad=0.2 * sign, **extra))
    return out


@pytest.mark.parametrize("compliant", [False, True])
@pytest.mark.parametrize("collar", ["axial", "held", "tilt"])
def test_same_bits_as_the_pad_by_pad_elements(compliant, collar):
    mass = None if collar == "held" else 213.0
    tilt = CollarTilt(2.1, 4.0e6, 35.0) if collar == "tilt" else None
    system = assemble(_sets(compliant), mass, collar_tilt=tilt)
    M, K, C = _pad_by_pad(system, mass, tilt)
    for got, ref in ((system.mass, M), (system.stiffness, K), (system.damping, C)):
        assert got.shape == ref.shape
        assert np.array_equal(got, ref)
