"""The declared capabilities of a system (solvers/system.py): the optional members read in one
place, with the contract's defaults and checks."""

from __future__ import annotations

import numpy as np
import pytest

from thrustdyn.errors import InputError
from thrustdyn.solvers import system as contract


class _Bare:
    """The required members only (a 2-DOF linear spring pair)."""

    n_dof = 2
    mass_matrix = np.eye(2)
    static_force = np.array([1.0, 0.0])
    excitation = np.array([0.0, 3.0])

    def internal_force(self, x, v):
        S = x.shape[1]
        return x, np.repeat(np.eye(2)[:, :, None], S, 2), np.zeros((2, 2, S))

    def gaps(self, x):
        return np.zeros((0, x.shape[1]))


def test_defaults_of_a_system_that_declares_nothing():
    s = _Bare()
    assert contract.declared_capabilities(s) == frozenset()
    assert contract.reference_position(s).tolist() == [0.0, 0.0]
    assert contract.force_scale_N(s) == 0.0 and contract.static_load_N(s) == 0.0
    assert contract.excitation_cos(s).tolist() == [0.0, 0.0]
    assert contract.excitation_sin(s).tolist() == [0.0, 3.0]
    assert contract.nonlinear_dofs(s) is None and contract.dof_names(s) is None
    assert not contract.has_films(s) and not contract.is_load_controlled(s)
    assert contract.film_thicknesses(s, np.zeros((2, 4))).shape == (0, 4)  # the gaps


def test_declared_members_are_read_and_checked():
    s = _Bare()
    s.reference_position = [1e-6, 2e-6]
    s.nonlinear_dofs = [1, 1]
    s.dof_names = ("a", "b")
    s.films = lambda x: np.abs(x) + 1.0
    assert contract.declared_capabilities(s) == {"reference_position", "nonlinear_dofs",
                                                 "dof_names", "films"}
    assert contract.reference_position(s).tolist() == [1e-6, 2e-6]
    assert contract.nonlinear_dofs(s).tolist() == [1]
    assert contract.film_thicknesses(s, np.zeros((2, 3))).tolist() == [[1.0] * 3] * 2
    s.nonlinear_dofs = [2]
    with pytest.raises(InputError, match="nonlinear_dofs"):
        contract.nonlinear_dofs(s)
    s.reference_position = [0.0]
    with pytest.raises(InputError, match="reference_position"):
        contract.reference_position(s)
    s.dof_names = ("a",)
    with pytest.raises(InputError, match="dof_names"):
        contract.dof_names(s)


def test_an_unknown_member_is_a_typo_not_a_capability():
    with pytest.raises(KeyError, match="not an optional member"):
        contract.declared(_Bare(), "nonlinear_dof")


def test_a_partly_load_controlled_system_is_refused():
    s = _Bare()
    s.internal_force_at_load = lambda x, v, load_N, load_rate_N_s=0.0: s.internal_force(x, v)
    with pytest.raises(InputError, match="static_force_at_load, at_load"):
        contract.is_load_controlled(s)
    s.static_force_at_load = lambda load_N: s.static_force
    s.at_load = lambda load_N, load_rate_N_s=0.0: s
    assert contract.is_load_controlled(s)


def test_nonlinear_jacobians_default_is_the_sliced_block():
    """Without the member the accessor slices (c, c) out of internal_force's Jacobians; a
    declared member of the wrong shape is refused."""
    from thrustdyn.solvers.system import nonlinear_jacobians

    class Cubic:
        n_dof = 3
        nonlinear_dofs = (2,)

        def internal_force(self, x, v):
            k = np.repeat(np.diag([1.0, 2.0, 3.0])[:, :, None], x.shape[1], axis=2)
            k[2, 2] += 3.0 * x[2] ** 2
            f = np.einsum("ijs,js->is", k, x)
            return f, k, np.zeros_like(k)

    x = np.array([[0.1, 0.2], [0.3, 0.4], [2.0, 1.0]])
    kc, cc = nonlinear_jacobians(Cubic(), x, np.zeros_like(x))
    assert kc.shape == (1, 1, 2) and np.allclose(kc[0, 0], [3.0 + 12.0, 3.0 + 3.0])
    assert not cc.any()

    class Wrong(Cubic):
        def nonlinear_jacobians(self, x, v):
            return np.zeros((3, 3, x.shape[1])), np.zeros((3, 3, x.shape[1]))

    with pytest.raises(InputError):
        nonlinear_jacobians(Wrong(), x, np.zeros_like(x))
