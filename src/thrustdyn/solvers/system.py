"""What the dynamic solvers take: a second-order mechanical system, never a bearing.

Equation of motion (n degrees of freedom, SI units):

    M·x''(t) + f(x, x') = f_static(t) + f_exc·sin(ω·t) + f_cos·cos(ω·t)

(f_cos, the optional ``excitation_cos`` member, is zero unless the system has one: a rotating
force such as an unbalance is f_exc and f_cos on two DOFs 90° apart), where f is the internal force (springs, films, dampers: everything that depends on the state),
moved to the left-hand side so that a restoring force has df/dx positive definite.

Any object with these attributes and methods is a system: the one-mass axial model of the paper,
the axial chain with housings and loader, or a Duffing oscillator in a test.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Protocol, runtime_checkable

import numpy as np

from thrustdyn.errors import InputError


@runtime_checkable
class MechanicalSystem(Protocol):
    """Second-order system M·x'' + f(x, x') = f_static + f_exc·sin(ωt) (the protocol every
    solver takes).

    Attributes
    ----------
    n_dof : int
        Number of degrees of freedom n.
    mass_matrix : numpy.ndarray
        M, shape (n, n) [kg] (symmetric positive definite).
    static_force : numpy.ndarray
        f_static, shape (n,) [N]: constant applied force (e.g. a thrust on the shaft).
    excitation : numpy.ndarray
        f_exc, shape (n,) [N]: amplitude vector of the harmonic excitation f_exc·sin(ωt).

    Methods
    -------
    internal_force(x, v)
        f(x, v) and its Jacobians, vectorised over samples.
    gaps(x)
        Distances that must stay > 0 [m].
    """

    n_dof: int
    """Number of degrees of freedom n."""

    mass_matrix: np.ndarray
    """M, shape (n, n), kg (symmetric positive definite)."""

    static_force: np.ndarray
    """f_static, shape (n,), N: constant applied force (e.g. a thrust on the shaft)."""

    excitation: np.ndarray
    """f_exc, shape (n,), N: amplitude vector of the harmonic excitation f_exc·sin(ωt)."""

    def internal_force(
        self, x: np.ndarray, v: np.ndarray
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """f(x, v) and its Jacobians, vectorised over samples.

        Parameters
        ----------
        x : numpy.ndarray
            Positions, shape (n, N) [m] (N time samples).
        v : numpy.ndarray
            Velocities, shape (n, N) [m/s].

        Returns
        -------
        f : numpy.ndarray
            (n, N) internal force [N].
        df_dx : numpy.ndarray
            (n, n, N) [N/m].
        df_dv : numpy.ndarray
            (n, n, N) [N·s/m].
        """
        ...

    def gaps(self, x: np.ndarray) -> np.ndarray:
        """Film thicknesses (or any distance that must stay > 0).

        Solvers keep every gap strictly positive: a Newton or continuation step that would close a
        film is shortened, never accepted. A system without films returns shape (0, N).

        Parameters
        ----------
        x : numpy.ndarray
            Positions, shape (n, N) [m].

        Returns
        -------
        numpy.ndarray
            (m, N) gaps [m].
        """
        ...


# -- declared capabilities: the optional members, read in one place ----------------------------
OPTIONAL_MEMBERS: dict[str, str] = {
    "reference_position": "(n,) [m]: start of the static-equilibrium Newton (default zeros)",
    "force_scale_N": "float [N]: force level of relative residual tolerances (default 0: the "
                     "solvers then take |f_ext|, else 1 N)",
    "excitation_cos": "(n,) [N]: f_cos of the cosine excitation f_cos·cos(ωt) (default zeros)",
    "nonlinear_dofs": "(c,) int: the DOFs the state-dependent part of f acts on and depends "
                      "on; outside them f = K x + C v with constant K, C (default: none "
                      "declared, every DOF may be nonlinear); lets the stability solver use "
                      "the condensed method",
    "nonlinear_jacobians": "nonlinear_jacobians(x, v) -> (∂f_c/∂x_c, ∂f_c/∂v_c), each (c, c, N): "
                           "the block of internal_force's Jacobians on the declared nonlinear "
                           "DOFs (rows and columns, in the order of ``nonlinear_dofs``) at N "
                           "samples, without the dense (n, n, N) ones (with "
                           "``nonlinear_dofs``; default: that block sliced out of "
                           "internal_force's)",
    "internal_force_values": "internal_force_values(x, v) -> (n, N) [N]: the forces of "
                             "internal_force alone, the same values, without its Jacobians "
                             "(what a time integration's right-hand side reads; default: "
                             "internal_force's first output)",
    "films": "films(x) -> (k, N) [m]: physical film thicknesses, reported as 'min film' "
             "(default: none, the gaps stand in)",
    "dof_names": "(n,) str: names of the DOFs for outputs (default none)",
    "static_load_N": "float [N]: the static load that static_force carries, the scale of a "
                     "load law on a system that is not load-controlled (default 0)",
    "first_order_dofs": "(r,) int: DOFs without inertia (zero rows and columns of M) whose "
                        "equations are first order, f_i = T_i·v_i + g_i(x, v_inertial) with "
                        "constant T_i > 0 (``first_order_rate_coefficients``); no other row "
                        "of f depends on their rates. The state is then (x, v_inertial), of "
                        "size 2n − r (FirstOrderForm, below; default: none, every DOF has "
                        "inertia)",
    "first_order_rate_coefficients": "(r,) [N·s per unit of the DOF]: the constant T_i of "
                                     "the first-order DOFs (with ``first_order_dofs``)",
    "force_jumps": "tuple of ForceJump (below): the surfaces of positions (one DOF's "
                   "position, or a linear combination such as x_i − x_j) where f jumps (a "
                   "starved side's dry end) and the jump there; the Floquet stability "
                   "multiplies the saltation matrix of each crossing into the monodromy "
                   "(solvers/saltation.py; default: none, f continuous in x)",
    "force_kinks": "tuple of ForceKink (below): the surfaces of positions (one DOF's "
                   "position, or a linear combination such as x_i − x_j) where f is continuous "
                   "but its Jacobian jumps (a contact that starts, a piecewise-linear "
                   "spring); the Magnus monodromy puts its steps' boundaries on the orbit's "
                   "crossings of them, so no step straddles a kink (default: none declared)",
    "static_force_at_load": "LoadControlledSystem (below)",
    "internal_force_at_load": "LoadControlledSystem (below)",
    "at_load": "LoadControlledSystem (below)",
}
"""The optional members of the system contract: name -> meaning, units and default.

A system declares a capability by having the member; the solvers never probe a system
themselves but read these members through :func:`declared` and the accessors below (one place
that applies the defaults and checks the values)."""

LOAD_CONTROL_MEMBERS = ("static_force_at_load", "internal_force_at_load", "at_load")
"""The members of :class:`LoadControlledSystem` beyond :class:`MechanicalSystem`."""


def declared(system, name: str):
    """The optional member ``name`` of a system, or None when the system does not declare it.

    Parameters
    ----------
    system : MechanicalSystem
        Any system of the contract.
    name : str
        A key of :data:`OPTIONAL_MEMBERS`.

    Returns
    -------
    object or None
        The member (a bound method for the methods), None if not declared.

    Raises
    ------
    KeyError
        For a name that is not an optional member of the contract (a typo, not a capability).
    """
    if name not in OPTIONAL_MEMBERS:
        raise KeyError(f"{name!r} is not an optional member of the system contract "
                       f"(solvers/system.py OPTIONAL_MEMBERS)")
    return getattr(system, name, None)


def declared_capabilities(system) -> frozenset[str]:
    """The optional members (:data:`OPTIONAL_MEMBERS`) a system declares.

    Parameters
    ----------
    system : MechanicalSystem
        Any system of the contract.

    Returns
    -------
    frozenset of str
    """
    return frozenset(name for name in OPTIONAL_MEMBERS if declared(system, name) is not None)


def reference_position(system) -> np.ndarray:
    """Start of the static Newton [m], shape (n,): ``reference_position`` or zeros.

    Parameters
    ----------
    system : MechanicalSystem
        Any system of the contract.

    Returns
    -------
    numpy.ndarray
        (n,) [m].

    Raises
    ------
    InputError
        If the declared value does not have n entries.
    """
    n = int(system.n_dof)
    value = declared(system, "reference_position")
    if value is None:
        return np.zeros(n)
    x = np.asarray(value, dtype=float)
    if x.size != n:
        raise InputError("reference_position", x.shape, f"must have {n} entries (n_dof)")
    return x.reshape(n)


def force_scale_N(system) -> float:
    """The declared force level of a system [N] (``force_scale_N``), 0 when none.

    Parameters
    ----------
    system : MechanicalSystem
        Any system of the contract.

    Returns
    -------
    float
        [N]; the solvers take max(this, |f_ext|, ...) and 1 N if that is zero.
    """
    value = declared(system, "force_scale_N")
    return 0.0 if value is None else float(value)


def static_load_N(system) -> float:
    """The static load the system's static force carries [N] (``static_load_N``), 0 when none.

    Parameters
    ----------
    system : MechanicalSystem
        Any system of the contract.

    Returns
    -------
    float
        [N].
    """
    value = declared(system, "static_load_N")
    return 0.0 if value is None else float(value)


def dof_names(system) -> tuple[str, ...] | None:
    """The DOF names of a system (``dof_names``), None when it declares none.

    Parameters
    ----------
    system : MechanicalSystem
        Any system of the contract.

    Returns
    -------
    tuple of str or None
        n names.

    Raises
    ------
    InputError
        If the declared names are not n.
    """
    value = declared(system, "dof_names")
    if value is None:
        return None
    names = tuple(str(v) for v in value)
    if len(names) != int(system.n_dof):
        raise InputError("dof_names", names, f"must name the {system.n_dof} DOFs")
    return names


def has_films(system) -> bool:
    """Whether a system (or an at-load view) declares ``films(x)``.

    Parameters
    ----------
    system : MechanicalSystem
        Any system of the contract, or an at-load view of one.

    Returns
    -------
    bool
    """
    return declared(system, "films") is not None


def film_thicknesses(system, x: np.ndarray) -> np.ndarray:
    """Film thicknesses [m] of states x (n, N): ``films(x)``, else the gaps (the default).

    Parameters
    ----------
    system : MechanicalSystem
        Any system of the contract (or an at-load view of one).
    x : numpy.ndarray
        Positions, shape (n, N) [m].

    Returns
    -------
    numpy.ndarray
        (k, N) [m].
    """
    films = declared(system, "films")
    return np.asarray(films(x) if films is not None else system.gaps(x))


def is_load_controlled(system) -> bool:
    """Whether a system is a :class:`LoadControlledSystem` (declares all its members).

    Parameters
    ----------
    system : MechanicalSystem
        Any system of the contract.

    Returns
    -------
    bool
        True when the system declares every member of :data:`LOAD_CONTROL_MEMBERS`, False when
        it declares none.

    Raises
    ------
    InputError
        When it declares only some of them (an incomplete load-controlled system).
    """
    present = [name for name in LOAD_CONTROL_MEMBERS if declared(system, name) is not None]
    if present and len(present) != len(LOAD_CONTROL_MEMBERS):
        missing = [name for name in LOAD_CONTROL_MEMBERS if name not in present]
        raise InputError("system", type(system).__name__,
                         f"a load-controlled system needs {', '.join(missing)} as well "
                         f"(solvers/system.py LoadControlledSystem)")
    return bool(present)


def excitation_sin(system) -> np.ndarray:
    """The sine excitation vector of a system (the required ``excitation``).

    Parameters
    ----------
    system : MechanicalSystem
        Any system of the contract.

    Returns
    -------
    numpy.ndarray
        f_exc [N], shape (n,), of f_exc·sin ωt.
    """
    n = int(system.n_dof)
    return np.asarray(system.excitation, dtype=float).reshape(n)


def excitation_cos(system) -> np.ndarray:
    """The cosine excitation vector of a system.

    Parameters
    ----------
    system : MechanicalSystem
        Any system of the contract.

    Returns
    -------
    numpy.ndarray
        f_cos [N], shape (n,): the system's ``excitation_cos`` or zeros (the contract's
        default), so f_ext(t) = f_static + f_exc·sin ωt + f_cos·cos ωt.
    """
    n = int(system.n_dof)
    value = declared(system, "excitation_cos")
    if value is None:
        return np.zeros(n)
    return np.asarray(value, dtype=float).reshape(n)


def nonlinear_dofs(system) -> np.ndarray | None:
    """The DOFs on which a system's internal force is nonlinear, if it declares them.

    Parameters
    ----------
    system : MechanicalSystem
        Any system of the contract.

    Returns
    -------
    numpy.ndarray or None
        Sorted unique indices of ``nonlinear_dofs``, or None when the system declares none
        (every DOF may then be nonlinear).

    Raises
    ------
    InputError
        If a declared index is outside [0, n).
    """
    return _declared_dof_indices(system, "nonlinear_dofs")


def nonlinear_jacobians(system, x: np.ndarray, v: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The Jacobians of the internal force on the declared nonlinear DOFs c only.

    ``nonlinear_jacobians`` when the system declares it (a structured system assembles
    the (c, c) block without the dense (n, n) Jacobians), else the block sliced out of
    ``internal_force``'s: (∂f/∂x)[c, c] and (∂f/∂v)[c, c] at every sample.

    Parameters
    ----------
    system : MechanicalSystem
        A system that declares ``nonlinear_dofs``.
    x, v : numpy.ndarray
        (n, N) positions [m] and velocities [m/s] at N samples.

    Returns
    -------
    tuple of numpy.ndarray
        (∂f_c/∂x_c [N/m], ∂f_c/∂v_c [N·s/m]), each (c, c, N).

    Raises
    ------
    InputError
        If the system declares no nonlinear DOFs, or a block of the wrong shape.
    """
    c = nonlinear_dofs(system)
    if c is None:
        raise InputError("nonlinear_dofs", None, "the system declares no nonlinear DOFs")
    member = declared(system, "nonlinear_jacobians")
    if member is None:
        _, kx, cv = system.internal_force(x, v)
        return kx[np.ix_(c, c)], cv[np.ix_(c, c)]
    kx, cv = member(x, v)
    shape = (c.size, c.size, np.shape(x)[1])
    if np.shape(kx) != shape or np.shape(cv) != shape:
        raise InputError("nonlinear_jacobians", (np.shape(kx), np.shape(cv)),
                         f"each block must be {shape}")
    return np.asarray(kx, dtype=float), np.asarray(cv, dtype=float)


def internal_force_values(system, x: np.ndarray, v: np.ndarray) -> np.ndarray:
    """The internal forces alone at N samples.

    ``internal_force_values`` when the system declares it (the same values as
    ``internal_force``'s first output, without computing the Jacobians), else the first output
    of ``internal_force``.

    Parameters
    ----------
    system : MechanicalSystem
        Any system of the contract.
    x, v : numpy.ndarray
        (n, N) positions [m] and velocities [m/s].

    Returns
    -------
    numpy.ndarray
        f [N], (n, N).
    """
    member = declared(system, "internal_force_values")
    if member is None:
        return system.internal_force(x, v)[0]
    return member(x, v)


class PositionSurface:
    """A surface of positions c·x = position_m, one DOF's (``dof`` d, c = e_d) or a linear
    combination of the DOFs (``normal`` c, e.g. x_i − x_j): what a force jump
    (:class:`ForceJump`) and a force kink (:class:`ForceKink`) lie on, and how both are located
    along an orbit (solvers.saltation)."""

    def surface_normal(self, n_dof: int) -> np.ndarray:
        """The surface's coefficients c (n,) [-]: e_dof for a one-DOF surface, else ``normal``.

        Parameters
        ----------
        n_dof : int
            The system's DOFs n.

        Returns
        -------
        numpy.ndarray
        """
        if self.normal is not None:
            return np.asarray(self.normal, float)
        c = np.zeros(int(n_dof))
        c[int(self.dof)] = 1.0
        return c

    def surface_series(self, values: np.ndarray) -> np.ndarray:
        """c·x of positions (or of any linear image of them, e.g. Fourier coefficients) whose
        last axis runs over the DOFs: (..., n) -> (...) [m]. A one-DOF surface's is that DOF's
        own column, exactly.

        Parameters
        ----------
        values : numpy.ndarray
            (..., n) positions [m] (or their coefficients).

        Returns
        -------
        numpy.ndarray
            (...) [m].
        """
        values = np.asarray(values, float)
        if self.normal is None:
            return values[..., int(self.dof)]
        return values @ np.asarray(self.normal, float)


def _check_surface(item, n: int, field: str) -> None:
    """InputError unless ``item`` (a PositionSurface) names a DOF in [0, n) or a finite non-zero
    (n,) normal, not both."""
    if item.normal is None:
        if item.dof is None or not 0 <= int(item.dof) < n:
            raise InputError(f"{field}.dof", item.dof, f"must be a DOF index in [0, {n})")
        return
    c = np.asarray(item.normal, float)
    if item.dof is not None:
        raise InputError(f"{field}.normal", item.dof,
                         "give either a DOF or a surface normal, not both")
    if c.shape != (n,) or not np.all(np.isfinite(c)) or not np.any(c != 0.0):
        raise InputError(f"{field}.normal", c.shape, f"must be ({n},), finite and not all zero")


@dataclass(frozen=True)
class ForceJump(PositionSurface):
    """A jump of the internal force where the state crosses a surface of positions (a force
    law that ends, e.g. a starved side's film at its dry end, where the side's load drops to
    zero).

    The surface is c·x = position_m, a linear combination of the DOFs: one DOF's position
    (``dof`` d, c = e_d: a film between a mass and ground or a held node) or, with ``normal``
    c, a relative position (a film between two moving masses, c·x = x_i − x_j). Crossing it
    upwards (c·x increasing, the state otherwise the same),

        f(x⁺, v) − f(x⁻, v) = force_N + damping_N_s_m · v,

    so the jump of a damping that also ends there is the velocity term.

    Attributes
    ----------
    dof : int or None
        The DOF d whose position crosses [-]; None for a surface given by ``normal``.
    position_m : float
        Where it crosses: the value of c·x on the surface [m].
    force_N : numpy.ndarray
        (n,) jump of f at zero velocity [N].
    damping_N_s_m : numpy.ndarray
        (n, n) jump of ∂f/∂v across the surface [N·s/m].
    normal : numpy.ndarray or None
        (n,) the surface's coefficients c [-] when ``dof`` is None (default None: c = e_dof).
    """

    dof: int | None
    position_m: float
    force_N: np.ndarray
    damping_N_s_m: np.ndarray
    normal: np.ndarray | None = None

    @classmethod
    def on_surface(cls, normal, position_m: float, force_N, damping_N_s_m) -> "ForceJump":
        """A jump on the surface normal·x = position_m (a relative position of DOFs).

        Parameters
        ----------
        normal : array_like
            (n,) coefficients c of the DOFs [-].
        position_m : float
            The value of c·x on the surface [m].
        force_N, damping_N_s_m : array_like
            (n,) and (n, n): the jumps crossing it upwards (class docstring) [N], [N·s/m].

        Returns
        -------
        ForceJump
        """
        return cls(None, float(position_m), np.asarray(force_N, float),
                   np.asarray(damping_N_s_m, float), np.asarray(normal, float))

    def jump_N(self, v: np.ndarray) -> np.ndarray:
        """f(x⁺, v) − f(x⁻, v) at velocities v (n,) [m/s] -> (n,) [N]."""
        return np.asarray(self.force_N, float) + np.asarray(self.damping_N_s_m, float) @ v


def force_jumps(system) -> tuple[ForceJump, ...]:
    """The declared jumps of a system's internal force (``force_jumps``), () when none.

    Parameters
    ----------
    system : MechanicalSystem
        Any system of the contract.

    Returns
    -------
    tuple of ForceJump

    Raises
    ------
    InputError
        If a jump names a DOF outside [0, n), gives neither a DOF nor a finite non-zero
        normal (or both), or its sizes do not have the system's shape.
    """
    value = declared(system, "force_jumps")
    if not value:
        return ()
    n = int(system.n_dof)
    out = []
    for jump in value:
        _check_surface(jump, n, "force_jumps")
        if np.shape(jump.force_N) != (n,) or np.shape(jump.damping_N_s_m) != (n, n):
            raise InputError("force_jumps", (np.shape(jump.force_N),
                                             np.shape(jump.damping_N_s_m)),
                             f"force_N must be ({n},) and damping_N_s_m ({n}, {n})")
        out.append(jump)
    return tuple(out)


@dataclass(frozen=True)
class ForceKink(PositionSurface):
    """A kink of the internal force where the state crosses a surface of positions: f is
    continuous there but its Jacobians ∂f/∂x, ∂f/∂v jump (a contact spring that starts
    pushing, the end of a piece of a piecewise-linear law, a starved side's onset of
    starvation).

    The surface is c·x = position_m as for :class:`ForceJump`: one DOF's position (``dof`` d,
    c = e_d) or, with ``normal`` c (:meth:`on_surface`), a relative position (a film between
    two moving masses, c·x = x_i − x_j).

    A sixth-order Magnus step that straddles such a surface has a local error ∝ ΔK·h² (the
    rule's Gauss nodes integrate a discontinuous coefficient); steps whose boundaries lie on the
    crossings keep their order (solvers.stability, the Magnus monodromy).

    Attributes
    ----------
    dof : int or None
        The DOF d whose position crosses [-]; None for a surface given by ``normal``.
    position_m : float
        Where it crosses: the value of c·x on the surface [m].
    normal : numpy.ndarray or None
        (n,) the surface's coefficients c [-] when ``dof`` is None (default None: c = e_dof).
    """

    dof: int | None
    position_m: float
    normal: np.ndarray | None = None

    @classmethod
    def on_surface(cls, normal, position_m: float) -> "ForceKink":
        """A kink on the surface normal·x = position_m (a relative position of DOFs).

        Parameters
        ----------
        normal : array_like
            (n,) coefficients c of the DOFs [-].
        position_m : float
            The value of c·x on the surface [m].

        Returns
        -------
        ForceKink
        """
        return cls(None, float(position_m), np.asarray(normal, float))


def force_kinks(system) -> tuple[ForceKink, ...]:
    """The declared kinks of a system's internal force (``force_kinks``), () when none.

    Parameters
    ----------
    system : MechanicalSystem
        Any system of the contract.

    Returns
    -------
    tuple of ForceKink

    Raises
    ------
    InputError
        If a kink names a DOF outside [0, n), gives neither a DOF nor a finite non-zero normal
        (or both), or a position that is not finite.
    """
    value = declared(system, "force_kinks")
    if not value:
        return ()
    n = int(system.n_dof)
    out = []
    for kink in value:
        _check_surface(kink, n, "force_kinks")
        if not np.isfinite(float(kink.position_m)):
            raise InputError("force_kinks.position_m", kink.position_m, "must be finite")
        out.append(kink)
    return tuple(out)


def _declared_dof_indices(system, name: str) -> np.ndarray | None:
    """The sorted unique DOF indices a system declares under ``name`` (None if it does not),
    each checked to lie in [0, n)."""
    value = declared(system, name)
    if value is None:
        return None
    c = np.unique(np.asarray(value, dtype=int).ravel())
    n = int(system.n_dof)
    if c.size and (c.min() < 0 or c.max() >= n):
        raise InputError(name, c.tolist(), f"must be DOF indices in [0, {n})")
    return c


@runtime_checkable
class LoadControlledSystem(MechanicalSystem, Protocol):
    """A system whose static load can vary in time (time integration with a load law).

    The load may enter as a force (a thrust on the shaft) or kinematically (a loader offsetting
    a housing, with the housing velocity in the squeeze terms): the system decides.

    Attributes
    ----------
    n_dof, mass_matrix, static_force, excitation
        As in :class:`MechanicalSystem` (M [kg], forces [N]).

    Methods
    -------
    static_force_at_load(load_N)
        f_static [N] at that load.
    internal_force_at_load(x, v, load_N, load_rate_N_s)
        internal_force with that load applied.
    at_load(load_N, load_rate_N_s)
        The system held at that load (or one load per sample): ``internal_force``,
        ``gaps`` and (if the system has films) ``films`` where that load puts the parts it
        moves (a loader's housing): what the time integrators check the films with.
    """

    def static_force_at_load(self, load_N: float | np.ndarray) -> np.ndarray:
        """f_static when the static load is load_N.

        Parameters
        ----------
        load_N : float or numpy.ndarray
            Static load [N], or (N,) loads (one per sample).

        Returns
        -------
        numpy.ndarray
            (n,) [N], or (n, N) for an array of loads.
        """
        ...

    def internal_force_at_load(
        self, x: np.ndarray, v: np.ndarray, load_N: float | np.ndarray,
        load_rate_N_s: float | np.ndarray = 0.0,
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """internal_force with the static load load_N applied, changing at load_rate_N_s.

        Parameters
        ----------
        x, v : numpy.ndarray
            Positions [m] and velocities [m/s], shape (n, N).
        load_N : float or numpy.ndarray
            Static load [N]: one for every sample, or (N,) one per sample (the trapezoidal
            integrator evaluates a window of times in one call).
        load_rate_N_s : float or numpy.ndarray
            Its rate of change [N/s] (a kinematic loader moves a housing at a velocity), of
            the shape of load_N.

        Returns
        -------
        tuple of numpy.ndarray
            f (n, N) [N], df/dx (n, n, N) [N/m], df/dv (n, n, N) [N·s/m].
        """
        ...

    def at_load(self, load_N: float | np.ndarray, load_rate_N_s: float | np.ndarray = 0.0):
        """The system held at static load load_N: its load-dependent parts computed once.

        A loader moves parts of the system with the load (a housing), so the gaps and the
        films depend on it as the internal force does; the time integrators evaluate the
        forces, gaps and films of a grid of times through this view, built once per grid.

        Parameters
        ----------
        load_N : float or numpy.ndarray
            Static load [N], or (N,) loads, one per sample of the states the view is given.
        load_rate_N_s : float or numpy.ndarray
            Its rate of change [N/s], of the shape of load_N.

        Returns
        -------
        object
            With ``internal_force(x, v)`` (as ``internal_force_at_load`` at those loads),
            ``gaps(x)`` and, for a system with films, ``films(x)`` at those loads (shapes as
            the system's); with a float load a MechanicalSystem at that load.
        """
        ...


def first_order_dofs(system) -> np.ndarray | None:
    """The DOFs of a system whose equations are first order (``first_order_dofs``), if any.

    Parameters
    ----------
    system : MechanicalSystem
        Any system of the contract.

    Returns
    -------
    numpy.ndarray or None
        Sorted unique indices, or None when the system declares none (or an empty set):
        every DOF then has inertia and the solvers' second-order paths apply unchanged.

    Raises
    ------
    InputError
        If an index is outside [0, n).
    """
    c = _declared_dof_indices(system, "first_order_dofs")
    return None if c is None or c.size == 0 else c


class FirstOrderForm:
    """A system with first-order DOFs (``first_order_dofs``) as the first-order ODE
    y' = F(y) of its state y = (x, v_I), the positions of all n DOFs and the velocities of
    the n_I = n − r inertial ones.

    With I the inertial DOFs and R the first-order ones (M_RR = 0, M_IR = 0), the equations

        M_II·v_I' + f_I(x, v_I) = f_ext,I,     T·x_R' + g_R(x, v_I) = f_ext,R,

    (f_R = T·v_R + g_R, and f_I independent of v_R) give

        x_I' = v_I,   x_R' = v_R = T⁻¹(f_ext,R − g_R),   v_I' = M_II⁻¹(f_ext,I − f_I),

    that is G·r = f_ext − f(x, (v_I, 0)) for the rates r (v_I' on I's rows, x_R' on R's),
    G = M + diag(T) on R. The Jacobian of F is [[0, S_I], −G⁻¹[K, C_{:,I}]] with the rows of
    the lower block placed as r, K = ∂f/∂x and C = ∂f/∂v.

    Parameters
    ----------
    system : MechanicalSystem
        A system that declares ``first_order_dofs`` and ``first_order_rate_coefficients``.

    Raises
    ------
    InputError
        If it declares no first-order DOFs, if the rate coefficients are not r finite
        positive numbers, or if M does not vanish on the first-order rows and columns.
    """

    def __init__(self, system):
        first = first_order_dofs(system)
        if first is None:
            raise InputError("system", type(system).__name__, "declares no first_order_dofs")
        n = int(system.n_dof)
        T = np.asarray(declared(system, "first_order_rate_coefficients"), float).ravel() \
            if declared(system, "first_order_rate_coefficients") is not None else None
        if T is None or T.size != first.size or not np.all(np.isfinite(T) & (T > 0)):
            raise InputError("first_order_rate_coefficients", None if T is None else T.tolist(),
                             f"must be {first.size} finite numbers > 0 (one per first-order DOF)")
        M = np.asarray(system.mass_matrix, float).reshape(n, n)
        if np.any(M[first]) or np.any(M[:, first]):
            raise InputError("mass_matrix", "first-order rows", "M must vanish on the rows and "
                             "columns of the first-order DOFs")
        self.system = system
        self.n_dof = n
        self.first = first
        self.inertial = np.setdiff1d(np.arange(n), first)
        self.rate_coefficients = T
        G = M.copy()
        G[first, first] = T
        self.rate_matrix = G
        self.rate_matrix_inverse = np.linalg.inv(G)
        self.n_state = n + self.inertial.size
        # where each DOF's rate row sits in y' = (x', v_I'): x_R' rows for R, v_I' rows for I
        rows = np.empty(n, int)
        rows[first] = first
        rows[self.inertial] = n + np.arange(self.inertial.size)
        self.rate_rows = rows

    def velocities(self, y: np.ndarray) -> np.ndarray:
        """v of every DOF with v_R = 0 (the rates g_R is evaluated at), shape (n, S)."""
        y = np.asarray(y, float).reshape(self.n_state, -1)
        v = np.zeros((self.n_dof, y.shape[1]))
        v[self.inertial] = y[self.n_dof:]
        return v

    def rates(self, y: np.ndarray, f_ext: np.ndarray):
        """(r, f, ∂f/∂x, ∂f/∂v) at the states y (N_state, S): r = G⁻¹(f_ext − f(x, (v_I, 0)))
        of every DOF's row (module docstring), f_ext (n,) or (n, S)."""
        y = np.asarray(y, float).reshape(self.n_state, -1)
        x = y[:self.n_dof]
        f, kx, cv = self.system.internal_force(x, self.velocities(y))
        fe = np.asarray(f_ext, float)
        fe = fe.reshape(self.n_dof, -1) if fe.ndim > 1 else fe.reshape(self.n_dof, 1)
        return self.rate_matrix_inverse @ (fe - f), f, kx, cv

    def full_velocities(self, y: np.ndarray, f_ext: np.ndarray) -> np.ndarray:
        """v of every DOF (n, S): v_I from y, v_R = x_R' from the first-order equations."""
        r = self.rates(y, f_ext)[0]
        v = self.velocities(y)
        v[self.first] = r[self.first]
        return v

    def vector_field(self, y: np.ndarray, f_ext: np.ndarray):
        """F(y) (N_state, S) and its Jacobian (N_state, N_state, S) (class docstring), the
        external force f_ext (n,) or (n, S)."""
        y = np.asarray(y, float).reshape(self.n_state, -1)
        r, _, kx, cv = self.rates(y, f_ext)
        F = np.zeros((self.n_state, y.shape[1]))
        F[self.inertial] = y[self.n_dof:]
        F[self.rate_rows] = r
        return F, self.jacobian(kx, cv)

    def jacobian(self, kx: np.ndarray, cv: np.ndarray) -> np.ndarray:
        """∂F/∂y (N_state, N_state, S) from K = ∂f/∂x and C = ∂f/∂v, each (n, n, S)."""
        kx = np.asarray(kx, float)
        cv = np.asarray(cv, float)
        n, nI = self.n_dof, self.inertial.size
        S = kx.shape[2]
        J = np.zeros((self.n_state, self.n_state, S))
        J[self.inertial, n + np.arange(nI)] = 1.0
        lower = -np.einsum("ab,bcs->acs", self.rate_matrix_inverse,
                           np.concatenate([kx, cv[:, self.inertial]], axis=1))
        J[self.rate_rows] = lower
        return J

    def state(self, x: np.ndarray, v: np.ndarray) -> np.ndarray:
        """y = (x, v_I) of positions x and velocities v of every DOF, each (n,) or (n, S)."""
        x = np.asarray(x, float)
        v = np.asarray(v, float)
        return np.concatenate([x, v[self.inertial]], axis=0)
