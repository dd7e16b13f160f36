"""The collar with every pad of both sides as a nonlinear MechanicalSystem (solvers/system.py).

Degrees of freedom (absolute, SI), in this order:

- x: collar axial position [m] from the direct pads' pivot plane, +x towards the reverse side
  (rotor mass m_r);
- optionally (``collar_tilt``) the collar tilts a_x, a_y [rad] (inertia I_c, rotor restraint
  k_t, damping c_t; linear.py's frame);
- per pad k of each side: pitch α_k and roll β_k [rad] about its pivot (inertias J_p, J_r)
  and, on a compliant pivot, the pad's axial displacement w_k [m] towards the collar (pad
  mass m_p, pivot spring of the pivot model).

Pad k's film coordinates q_k = (h_p, α, β) follow linear.py's map, with absolute positions:

    q_k = s·E_k·(x, a_x, a_y) + (c_s − w_k, α_k, β_k),   c_s = 0 (direct), cl (reverse),

s = +1 direct, −1 reverse, E_k = ``pad_plane_map`` at the pad's pivot (the identity's first
column without collar tilts). The film's generalised forces Q_k(q_k, q̇_k) do the virtual work
Q·δq, so the internal force (M·x'' + f = f_static) is

    f = −Σ_k T_kᵀ·Q_k(q_k, q̇_k) + f_pivot + f_collar,   T_k = ∂q_k/∂u,

with Q from the pad's film table (film_table.py: frozen temperature, the side's supply,
forces linear in the rates at each tabulated state, the dead band as zero force). f_static is
−L on x (the net thrust L > 0 carried by the direct side). The pivots (each pad, both tilts):
viscous damping c_t·α̇ and a regularised Coulomb friction torque

    T_f = μ_a·W·tanh(α̇/ω_ε),

μ_a = μ·r_c [m] the friction arm of a rocker or spherical pivot (friction coefficient times
contact radius), W the pad's film load (the pivot's normal force) and ω_ε the regularisation
rate [rad/s] (below it the torque is viscous, μ_a·W/ω_ε per rad/s). On a compliant pivot a
linear spring of the pivot's tangent stiffness at the static pad load carries k_p·δ at the
deflection δ = −w (a Hertz pivot linearised: stated) and c_p·ẇ damps it.

Defaults (assumptions, no measured value for the rig's pivots): c_t = 0, μ_a = 0 (the film's
own damping alone, the linear model's default), ω_ε = 10⁻³ rad/s.

Meniscus lag (``meniscus_lag_scale``; pad.dynamics.FillLag): optionally each pad of a
starved side has its inlet fill as a first-order state. Its inlet void σ follows the
quasi-static void σ_qs = σ₀ + a_K·(q − q₀) + a_C·q̇ through τ·σ̇ + σ = σ_qs, τ = 2(2π/N − φ_w)/Ω
times the scale, and the film's generalised forces are the table's (quasi-static fill) plus
the forces of the void's departure from its quasi-static value,

    Q = Q_table(q, q̇) + m·(σ − σ_qs),

m = Q_u/σ_u the forces per unit void (pad.dynamics.FillLag, the linear model's lag exactly:
its linearisation is Z(ω) = K + iωC + L(ω)·m ⊗ (a_K + iω a_C), L = iωτ/(1 + iωτ)). The state
is carried in metres, ζ = σ/a_h (a_h = ∂σ_qs/∂h, so ζ is the pivot-film change that gives
that void quasi-statically), and its equation is scaled to a force by k_ζ = |m_W·a_h|:

    k_ζ·(τ·ζ̇ + ζ − g·(q − q₀) − g_c·q̇) = 0,     g = a_K/a_h,  g_c = a_C/a_h,

a first-order DOF of the solvers' contract (solvers.system ``first_order_dofs``, no inertia,
``first_order_rate_coefficients`` k_ζ·τ). That is the film-fraction inlet. A uniform-thickness
inlet's fill (pad.dynamics.InletStripLag) has n states per pad, the voids y of its starved
strip, T ẏ + y = y_qs with a full matrix T, and Q = Q_table + F·(y − y_qs); carried the same
way in metres (ζ = y/a_h per node, T̃ = diag(a_h)⁻¹·T·diag(a_h)), its equations are written
k_ζ·(D ζ̇ + R·(ζ − ζ_qs)) = 0 with D = diag(T̃), R = D·T̃⁻¹, so that the rate coefficients stay
diagonal (k_ζ·D, the contract) and the coupling sits in R (``fill_coupling``; k_ζ the pad's
largest abs(p_W), one scale for its states; for one state R = 1 and this is the equation
above). Stated approximations: m, a_K, a_C and τ (or F, T) are the static state's (the lag's correction is linear in the state; the films' nonlinearity stays
the table's; so the correction does not vanish in the dead band, and a cycle that reaches it
is outside the lagged model's validity), and the pivot friction's normal force is the
table's W (the quasi-static fill).
With the lag off (None, the default) the system has no fill DOFs and is the quasi-static
model unchanged; sides that are not starved have no fill to lag.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np

from thrustdyn.bearing.collar_law import pad_plane_map
from thrustdyn.errors import InputError
from thrustdyn.models.pad_stability.film_table import PadFilmTable, build_pad_film_table

DEFAULT_FRICTION_RATE_RAD_S = 1.0e-3
"""ω_ε of the regularised Coulomb pivot torque [rad/s] (assumption: below the tilt rates of
the cycles of interest, a 10⁻⁵ rad tilt at 150 Hz moving at ~10⁻² rad/s, so the torque is
nearly Coulomb there; smaller widths stiffen the Newton)."""


@dataclasses.dataclass(frozen=True)
class PivotDissipation:
    """Pivot damping and friction of every pad (module docstring), inputs with defaults.

    Attributes
    ----------
    tilt_damping_N_m_s_rad : float
        c_t on pitch and roll [N·m·s/rad] (>= 0; default 0: assumption).
    friction_arm_m : float
        μ_a = μ·r_c [m] (>= 0; default 0: assumption).
    friction_rate_rad_s : float
        ω_ε [rad/s] (> 0).
    pivot_damping_N_s_m : float
        c_p of a compliant pivot's translation [N·s/m] (>= 0).

    Raises
    ------
    InputError
        Naming the field for a negative or non-finite value.
    """

    tilt_damping_N_m_s_rad: float = 0.0
    friction_arm_m: float = 0.0
    friction_rate_rad_s: float = DEFAULT_FRICTION_RATE_RAD_S
    pivot_damping_N_s_m: float = 0.0

    def __post_init__(self):
        for name in ("tilt_damping_N_m_s_rad", "friction_arm_m", "pivot_damping_N_s_m"):
            v = getattr(self, name)
            if not (isinstance(v, (int, float)) and math.isfinite(v) and v >= 0):
                raise InputError(name, v, "must be finite and >= 0")
        v = self.friction_rate_rad_s
        if not (isinstance(v, (int, float)) and math.isfinite(v) and v > 0):
            raise InputError("friction_rate_rad_s", v, "must be finite and > 0")


@dataclasses.dataclass(frozen=True, eq=False)
class PadSide:
    """One side's pads in the nonlinear model.

    Attributes
    ----------
    side : str
        'direct' or 'reverse'.
    n_pads : int
        Physical pads N.
    table : PadFilmTable
        The pad's film forces.
    pitch_inertia_kg_m2, roll_inertia_kg_m2 : float
        J_p, J_r [kg·m²].
    pivot_angles_rad : numpy.ndarray
        ψ_k of each pad's pivot [rad].
    pivot_radius_m : float
        r_p [m].
    pivot_stiffness_N_m : float
        Linear pivot stiffness per pad [N/m] (inf: rigid, no axial pad DOF).
    pad_mass_kg : float or None
        m_p with a compliant pivot (the pivot unloaded at w = 0: the static deflection is
        part of w, the film c_s + s·x − w).
    fill_lag : FillLag, InletStripLag or None
        The lagged fill of each pad, its times already scaled (pad.dynamics.FillLag, the
        film-fraction inlet: one first-order DOF per pad; pad.dynamics.InletStripLag, the
        uniform-thickness inlet: one per strip node and pad; module docstring); None: the
        quasi-static fill.
    """

    side: str
    n_pads: int
    table: PadFilmTable
    pitch_inertia_kg_m2: float
    roll_inertia_kg_m2: float
    pivot_angles_rad: np.ndarray
    pivot_radius_m: float
    pivot_stiffness_N_m: float = math.inf
    pad_mass_kg: float | None = None
    fill_lag: object = None

    @property
    def sign(self) -> float:
        return 1.0 if self.side == "direct" else -1.0

    @property
    def compliant(self) -> bool:
        return math.isfinite(self.pivot_stiffness_N_m)


@dataclasses.dataclass(frozen=True, eq=False)
class FillCoupling:
    """The lagged fill of one side's pads in the model's units (module docstring), n states
    per pad (1 for the film-fraction inlet's void, the strip's nodes for a uniform layer).

    Attributes
    ----------
    forces_N_m : numpy.ndarray
        p = F·diag(a_h) (3, n): the forces per metre of ζ − ζ_qs [N/m, N·m/m, N·m/m].
    stiffness : numpy.ndarray
        g = a_K/a_h (n, 3) [-, m/rad, m/rad] (g[:, 0] = 1).
    damping_s : numpy.ndarray
        g_c = a_C/a_h (n, 3) [s, m·s/rad, m·s/rad].
    time_constants_s : numpy.ndarray
        D = diag(T̃) (n,) [s], T̃ = diag(a_h)⁻¹·T·diag(a_h) the lag's times on ζ.
    relaxation : numpy.ndarray
        R = D·T̃⁻¹ (n, n) [-]: the fill's equations k_ζ·(D ζ̇ + R (ζ − ζ_qs)) = 0 (the identity
        for one state).
    scale_N_m : numpy.ndarray
        k_ζ = max abs(p[0]) (n,) [N/m], the scale of the fill's equations (one value per pad).
    reference : numpy.ndarray
        q₀ (3,) [m, rad]: where ζ_qs = 0 (the tables' static state).
    """

    forces_N_m: np.ndarray
    stiffness: np.ndarray
    damping_s: np.ndarray
    time_constants_s: np.ndarray
    relaxation: np.ndarray
    scale_N_m: np.ndarray
    reference: np.ndarray

    @property
    def n_states(self) -> int:
        """States per pad."""
        return self.stiffness.shape[0]


def fill_coupling(lag, reference) -> FillCoupling:
    """The :class:`FillCoupling` of a pad's lag (FillLag or InletStripLag; module docstring).

    Parameters
    ----------
    lag : FillLag or InletStripLag
        The pad's lagged fill (``pad.dynamics.pad_fill_lag``), its times already scaled.
    reference : array_like
        q₀ (3,) [m, rad], where ζ_qs = 0 (the tables' static state).

    Returns
    -------
    FillCoupling

    Raises
    ------
    InputError
        A state with ∂σ/∂h = 0, no load per unit void, or no lag time.
    """
    from thrustdyn.pad.dynamics import FillLag

    if isinstance(lag, FillLag):
        F, aK, aC = lag.force_per_void[:, None], lag.void_stiffness[None], lag.void_damping[None]
        T = np.array([[float(lag.time_constant_s)]])
    else:
        F, aK, aC = lag.force_per_void, lag.void_stiffness, lag.void_damping
        T = np.asarray(lag.time_constants_s, float)
    a_h = np.asarray(aK[:, 0], float)
    # one scale for a pad's states: the largest load per metre of ζ (a strip node the oil
    # only crosses moves no load itself, its departure reaches the film downstream)
    k_zeta = np.full(a_h.shape, float(np.max(np.abs(F[0] * a_h))))
    if not (np.all(a_h != 0.0) and k_zeta[0] > 0.0 and np.all(np.diag(T) > 0.0)):
        raise InputError("fill lag", (a_h.tolist(), float(k_zeta[0]), np.diag(T).tolist()),
                         "needs ∂σ/∂h ≠ 0 for every state, a load per unit void ≠ 0 and τ > 0")
    if T.shape == (1, 1):  # one state: T̃ = τ, R = 1
        D, R = np.diag(T).copy(), np.eye(1)
    else:
        T_zeta = T * a_h[None, :] / a_h[:, None]
        D = np.diag(T_zeta).copy()
        R = np.linalg.solve(T_zeta.T, np.diag(D)).T
    return FillCoupling(forces_N_m=np.asarray(F, float) * a_h[None, :],
                        stiffness=np.asarray(aK, float) / a_h[:, None],
                        damping_s=np.asarray(aC, float) / a_h[:, None],
                        time_constants_s=D, relaxation=R, scale_N_m=k_zeta,
                        reference=np.asarray(reference, float))


class CollarPadsSystem:
    """M·x'' + f(x, x') = f_static of the collar and every pad (module docstring).

    Parameters
    ----------
    sides : sequence of PadSide
        Direct and reverse.
    rotor_mass_kg : float
        m_r [kg] (> 0).
    clearance_m : float
        Total float cl [m] (> 0).
    load_N : float
        Net thrust L [N].
    dissipation : PivotDissipation
        Pivot damping and friction.
    collar_tilt : CollarTilt, optional
        The collar's tilts as DOFs (linear.py's CollarTilt).
    reference_position : array_like, optional
        Start of the static Newton [m, rad].
    added_tilt_damping_N_m_s_rad : float
        Tilt damping added to ``dissipation``'s on every pad tilt [N·m·s/rad], unchecked: the
        pivot damping as a continuation parameter, whose finite difference in p may step
        just below 0 (users give the damping through ``dissipation``, checked >= 0).
    """

    def __init__(self, sides, rotor_mass_kg: float, clearance_m: float, load_N: float,
                 dissipation: PivotDissipation | None = None, collar_tilt=None,
                 reference_position=None, added_tilt_damping_N_m_s_rad: float = 0.0):
        if not (math.isfinite(rotor_mass_kg) and rotor_mass_kg > 0):
            raise InputError("rotor_mass_kg", rotor_mass_kg, "must be finite and > 0")
        if not (math.isfinite(clearance_m) and clearance_m > 0):
            raise InputError("clearance_m", clearance_m, "must be finite and > 0")
        if not math.isfinite(load_N):
            raise InputError("load_N", load_N, "must be finite")
        self.sides = tuple(sides)
        self.rotor_mass_kg = float(rotor_mass_kg)
        self.clearance_m = float(clearance_m)
        self.load_N = float(load_N)
        self.dissipation = dissipation or PivotDissipation()
        self.collar_tilt = collar_tilt
        self.tilt_damping_N_m_s_rad = (self.dissipation.tilt_damping_N_m_s_rad
                                       + float(added_tilt_damping_N_m_s_rad))
        names = ["collar.axial"]
        masses = [self.rotor_mass_kg]
        if collar_tilt is not None:
            names += ["collar.tilt_x", "collar.tilt_y"]
            masses += [collar_tilt.inertia_kg_m2] * 2
        nc = len(names)
        self.n_collar = nc
        # per side: index arrays (n_pads,) of pitch, roll, axial (or -1) DOFs, and E_k (N, 3, nc)
        self._layout = []
        for ps in self.sides:
            idx = {"pitch": [], "roll": [], "axial": []}
            for k in range(ps.n_pads):
                for coordinate in ("pitch", "roll") + (("axial",) if ps.compliant else ()):
                    idx[coordinate].append(len(names))
                    names.append(f"{ps.side}[{k}].{coordinate}")
                    masses.append({"pitch": ps.pitch_inertia_kg_m2, "roll": ps.roll_inertia_kg_m2,
                                   "axial": ps.pad_mass_kg}[coordinate])
            psi = np.asarray(ps.pivot_angles_rad, float)
            E = np.zeros((ps.n_pads, 3, nc))
            E[:, 0, 0] = 1.0
            if collar_tilt is not None:
                r = ps.pivot_radius_m
                E[:] = [pad_plane_map(r * np.array([np.cos(a), np.sin(a)]), r) for a in psi]
            self._layout.append((ps, {k: np.array(v, int) for k, v in idx.items()}, ps.sign * E))
        # the fill DOFs after every mechanical one (the lag-off DOFs keep their indices)
        self._fills = []
        rate_coefficients = []
        for (ps, idx, _) in self._layout:
            lag = ps.fill_lag
            if lag is None:
                continue
            try:
                fc = fill_coupling(lag, ps.table.reference)
            except InputError as error:
                raise InputError(f"{ps.side} fill lag", error.value, error.reason) from None
            n_states = fc.n_states
            fill = []
            for k in range(ps.n_pads):
                for j in range(n_states):
                    fill.append(len(names))
                    names.append(f"{ps.side}[{k}].fill" + ("" if n_states == 1 else f"[{j}]"))
                    masses.append(0.0)
                    rate_coefficients.append(fc.scale_N_m[j] * fc.time_constants_s[j])
            idx["fill"] = np.array(fill, int).reshape(ps.n_pads, n_states)
            self._fills.append((ps, idx, fc))
        if rate_coefficients:
            self.first_order_dofs = np.concatenate([idx["fill"].ravel() for _, idx, _ in self._fills])
            self.first_order_rate_coefficients = np.array(rate_coefficients)
        self.dof_names = tuple(names)
        self.n_dof = len(names)
        if self._fills:
            self._fill_matrices()
        self.mass_matrix = np.diag(np.array(masses, float))
        self.static_force = np.zeros(self.n_dof)
        self.static_force[0] = -self.load_N
        self.excitation = np.zeros(self.n_dof)
        self.static_load_N = abs(self.load_N)
        self.force_scale_N = max(abs(self.load_N), max(
            float(np.max(np.abs(ps.table.values[..., 0]))) * ps.n_pads for ps in self.sides))
        if reference_position is not None:
            self.reference_position = np.asarray(reference_position, float)

    # -- kinematics ------------------------------------------------------------------------
    def film_coordinates(self, x: np.ndarray, v: np.ndarray):
        """Per side: (q, q̇) of every pad, shapes (3, N_pads, S), and the layout entry."""
        x = np.asarray(x, float)
        v = np.asarray(v, float)
        nc = self.n_collar
        out = []
        for ps, idx, E in self._layout:
            offset = 0.0 if ps.side == "direct" else self.clearance_m
            q = np.einsum("kic,cs->iks", E, x[:nc])
            qd = np.einsum("kic,cs->iks", E, v[:nc])
            q[0] += offset
            q[1] += x[idx["pitch"]]
            q[2] += x[idx["roll"]]
            qd[1] += v[idx["pitch"]]
            qd[2] += v[idx["roll"]]
            if ps.compliant:
                q[0] -= x[idx["axial"]]
                qd[0] -= v[idx["axial"]]
            out.append((ps, idx, E, q, qd))
        return out

    def films(self, x: np.ndarray) -> np.ndarray:
        """Pivot films of every pad [m], shape (Σ N_pads, S)."""
        x = np.asarray(x, float)
        return np.concatenate([q[0] for *_, q, _ in self.film_coordinates(x, np.zeros_like(x))])

    def gaps(self, x: np.ndarray) -> np.ndarray:
        """Each pad's pivot film and its distance to the table's film range (both > 0 inside).

        Parameters
        ----------
        x : numpy.ndarray
            (n, S) [m, rad].

        Returns
        -------
        numpy.ndarray
            (3·Σ N_pads, S) [m]: h, h − h_lo, h_hi − h.
        """
        x = np.asarray(x, float)
        rows = []
        for ps, _, _, q, _ in self.film_coordinates(x, np.zeros_like(x)):
            lo, hi = ps.table.film_range_m
            rows += [q[0], q[0] - lo, hi - q[0]]
        return np.concatenate(rows)

    def table_use(self, x: np.ndarray) -> np.ndarray:
        """Largest tilt offset of any pad over its table's half span, per sample (> 1: outside
        the tables' tilts, film_table.PadFilmTable.table_use; the films are kept inside their
        range by :meth:`gaps`).

        Parameters
        ----------
        x : numpy.ndarray
            (n, S) [m, rad].

        Returns
        -------
        numpy.ndarray
            (S,) [-].
        """
        x = np.atleast_2d(np.asarray(x, float))
        use = np.zeros(x.shape[1])
        for ps, _, _, q, _ in self.film_coordinates(x, np.zeros_like(x)):
            use = np.maximum(use, ps.table.table_use(q.reshape(3, -1)).reshape(q.shape[1:]).max(0))
        return use

    # -- forces --------------------------------------------------------------------------
    def internal_force(self, x: np.ndarray, v: np.ndarray):
        """f(x, v), ∂f/∂x, ∂f/∂v (module docstring), vectorised over the S samples.

        Parameters
        ----------
        x, v : numpy.ndarray
            (n, S) positions [m, rad] and velocities.

        Returns
        -------
        f : numpy.ndarray
            (n, S) [N, N·m].
        df_dx, df_dv : numpy.ndarray
            (n, n, S).
        """
        x = np.atleast_2d(np.asarray(x, float))
        v = np.atleast_2d(np.asarray(v, float))
        n, S = x.shape
        f = np.zeros((n, S))
        kx = np.zeros((n, n, S))
        cv = np.zeros((n, n, S))
        d = self.dissipation
        if self.collar_tilt is not None:
            for i in (1, 2):
                f[i] += self.collar_tilt.stiffness_N_m_rad * x[i] + \
                    self.collar_tilt.damping_N_m_s_rad * v[i]
                kx[i, i] += self.collar_tilt.stiffness_N_m_rad
                cv[i, i] += self.collar_tilt.damping_N_m_s_rad
        for ps, idx, E, q, qd in self.film_coordinates(x, v):
            N = ps.n_pads
            Q, dQ, dQv = ps.table.evaluate(q.reshape(3, -1), qd.reshape(3, -1))
            Q = Q.reshape(3, N, S)
            dQ = dQ.reshape(3, 3, N, S)
            dQv = dQv.reshape(3, 3, N, S)
            cols = [idx["pitch"], idx["roll"]]
            for k in range(N):
                dofs, T = self._pad_map(ps, idx, E, k)
                f[dofs] -= T.T @ Q[:, k]
                kx[np.ix_(dofs, dofs)] -= np.einsum("ia,ijs,jb->abs", T, dQ[:, :, k], T)
                cv[np.ix_(dofs, dofs)] -= np.einsum("ia,ijs,jb->abs", T, dQv[:, :, k], T)
            # pivot damping and regularised friction on both tilts of every pad
            W, dW, dWv = Q[0], dQ[0], dQv[0]   # (N, S), (3, N, S)
            for j, rows in enumerate(cols):
                rate = v[rows]
                f[rows] += self.tilt_damping_N_m_s_rad * rate
                cv[rows, rows] += self.tilt_damping_N_m_s_rad
                if d.friction_arm_m > 0:
                    th = np.tanh(rate / d.friction_rate_rad_s)
                    f[rows] += d.friction_arm_m * W * th
                    cv[rows, rows] += d.friction_arm_m * W * (1 - th**2) / d.friction_rate_rad_s
                    for k in range(N):
                        dofs, T = self._pad_map(ps, idx, E, k)
                        scale = d.friction_arm_m * th[k]
                        kx[rows[k], dofs] += scale * (dW[:, k].T @ T).T
                        cv[rows[k], dofs] += scale * (dWv[:, k].T @ T).T
            if ps.compliant:
                w = idx["axial"]
                f[w] += ps.pivot_stiffness_N_m * x[w] + d.pivot_damping_N_s_m * v[w]
                kx[w, w] += ps.pivot_stiffness_N_m
                cv[w, w] += d.pivot_damping_N_s_m
        if self._fills:
            self._add_fill_forces(x, v, f, kx, cv)
        return f, kx, cv

    def _pad_map(self, ps, idx, E, k):
        """Pad k's film coordinates as a map of the DOFs it involves: q_k = T·u[dofs], the
        collar DOFs' columns E_k, then the pad's pitch and roll (+1) and, on a compliant
        pivot, its axial DOF (−1)."""
        nc = self.n_collar
        dofs = np.concatenate([np.arange(nc), [idx["pitch"][k], idx["roll"][k]]]
                              + ([[idx["axial"][k]]] if ps.compliant else []))
        T = np.zeros((3, dofs.size))
        T[:, :nc] = E[k]
        T[1, nc] = T[2, nc + 1] = 1.0
        if ps.compliant:
            T[0, nc + 2] = -1.0
        return dofs, T

    def _fill_matrices(self):
        """The constant maps of the lagged fills (module docstring), with q_k = T_k·u + c_k:
        P (n, r), column k = T_kᵀ·p (∂f/∂e_k = −P_k); G, G_c (r, n), row k = g·T_k, g_c·T_k
        (ζ_qs,k = G_k·u + G_c,k·u̇ + const); and P·G, P·G_c (n, n)."""
        n = self.n_dof
        fill = self.first_order_dofs
        P = np.zeros((n, fill.size))
        G = np.zeros((fill.size, n))
        Gc = np.zeros((fill.size, n))
        R = np.zeros((fill.size, fill.size))
        scale = np.zeros(fill.size)
        where = {int(z): j for j, z in enumerate(fill)}
        E_of = {id(ps): E for ps, _, E in self._layout}
        for ps, idx, fc in self._fills:
            E = E_of[id(ps)]
            for k in range(ps.n_pads):
                dofs, T = self._pad_map(ps, idx, E, k)
                js = [where[int(z)] for z in idx["fill"][k]]
                for state, j in enumerate(js):
                    P[dofs, j] = T.T @ fc.forces_N_m[:, state]
                    G[j, dofs] = fc.stiffness[state] @ T
                    Gc[j, dofs] = fc.damping_s[state] @ T
                    scale[j] = fc.scale_N_m[state]
                R[np.ix_(js, js)] = fc.relaxation
        self._fill_P, self._fill_G, self._fill_Gc = P, G, Gc
        self._fill_PG, self._fill_PGc = P @ G, P @ Gc
        self._fill_R = R
        self._fill_RG, self._fill_RGc = R @ G, R @ Gc
        self._fill_scale = scale
        self._fill_rate = np.asarray(self.first_order_rate_coefficients, float)

    def _add_fill_forces(self, x, v, f, kx, cv):
        """The lagged fill's forces m·(σ − σ_qs) on the pads and the fills' own first-order
        equations (module docstring), added in place."""
        coords = {id(ps): (q, qd) for ps, _, _, q, qd in self.film_coordinates(x, v)}
        fill = self.first_order_dofs
        # e = ζ − ζ_qs, ζ_qs = g·(q − q₀) + g_c·q̇, per fill (r, S)
        e = np.concatenate([self._fill_departure(x, idx, fc, *coords[id(ps)])
                            for ps, idx, fc in self._fills])
        k = self._fill_scale
        f -= self._fill_P @ e
        f[fill] += k[:, None] * (self._fill_R @ e) + self._fill_rate[:, None] * v[fill]
        kx += self._fill_PG[:, :, None]
        cv += self._fill_PGc[:, :, None]
        kx[:, fill] -= self._fill_P[:, :, None]
        kx[fill] -= (k[:, None] * self._fill_RG)[:, :, None]
        cv[fill] -= (k[:, None] * self._fill_RGc)[:, :, None]
        kx[np.ix_(fill, fill)] += (k[:, None] * self._fill_R)[:, :, None]
        cv[fill, fill] += self._fill_rate[:, None]

    @staticmethod
    def _fill_departure(x, idx, fc, q, qd):
        """ζ − ζ_qs of one side's fills, (N·n, S) in the order of ``idx["fill"]``."""
        if fc.n_states == 1:
            return (x[idx["fill"][:, 0]]
                    - np.einsum("i,iks->ks", fc.stiffness[0], q - fc.reference[:, None, None])
                    - np.einsum("i,iks->ks", fc.damping_s[0], qd))
        e = (x[idx["fill"]] - np.einsum("ji,iks->kjs", fc.stiffness, q - fc.reference[:, None, None])
             - np.einsum("ji,iks->kjs", fc.damping_s, qd))
        return e.reshape(-1, e.shape[-1])


def collar_pads_system(bearing, operating_point, *, rotor_mass_kg: float, pad_sets,
                       load_N: float | None = None, clearance_m: float | None = None,
                       dissipation: PivotDissipation | None = None, collar_tilt=None,
                       tables=None, film_range_m=None, tilt_span_rad=None,
                       n_film: int = 9, n_tilt: int = 7,
                       meniscus_lag_scale: float | None = None,
                       added_tilt_damping_N_m_s_rad: float = 0.0) -> CollarPadsSystem:
    """The nonlinear collar + pads system about a bearing's static state.

    Parameters
    ----------
    bearing : DoubleSidedBearing
        The bearing (oil, speed, supply per side, pad options).
    operating_point : OperatingPoint
        Its static state (pad_stability's ``result.operating_point``): the tables' frozen
        temperature fields, their reference states and the start of the static Newton.
    rotor_mass_kg : float
        m_r [kg].
    pad_sets : (PadSet, PadSet)
        The linear model's pad sets (inertias, pivot, pad masses) of the same state.
    load_N, clearance_m : float, optional
        L [N] and cl [m] of this system (default the operating point's): the tables do not
        depend on them.
    dissipation : PivotDissipation, optional
        Pivot damping and friction.
    collar_tilt : CollarTilt, optional
        The collar tilts as DOFs.
    tables : (PadFilmTable, PadFilmTable), optional
        Tables already built for this bearing (reused across load, clearance and dissipation).
    film_range_m : dict of side to (lo, hi), optional
        Film ranges of the tables (default ±12 % of each side's static film).
    tilt_span_rad : dict of side to (pitch, roll), optional
        Half spans of the tables' tilt offsets [rad] (default film_table's).
    n_film, n_tilt : int
        Table nodes.
    added_tilt_damping_N_m_s_rad : float
        See :class:`CollarPadsSystem` (the pivot damping as a continuation parameter).
    meniscus_lag_scale : float, optional
        With a value, each starved pad's inlet fill is a first-order state lagged by
        τ = scale·2(2π/N − φ_w)/Ω (module docstring; > 0); None: the quasi-static fill (no
        fill DOFs, the model as without the lag).

    Returns
    -------
    CollarPadsSystem

    Raises
    ------
    InputError
        For a scale that is not finite and > 0.
    """
    lags = {}
    if meniscus_lag_scale is not None:
        scale = meniscus_lag_scale
        if not (isinstance(scale, (int, float)) and math.isfinite(scale) and scale > 0):
            raise InputError("meniscus_lag_scale", scale, "must be finite and > 0 (None: the "
                             "quasi-static fill)")
        from thrustdyn.pad.dynamics import pad_fill_lag

        for st in operating_point.sides:
            lag = pad_fill_lag(st.geometry, bearing.lubricant, st.solution, bearing.pad_options)
            if lag is not None:
                lags[st.side] = lag.scaled(scale)
    sets = {ps.side: ps for ps in pad_sets}
    if tables is None:
        built = []
        for st in operating_point.sides:
            rng = (film_range_m or {}).get(st.side, (0.88 * st.film_m, 1.12 * st.film_m))
            built.append(build_pad_film_table(bearing, st, rng, n_film=n_film, n_tilt=n_tilt,
                                              tilt_span_rad=(tilt_span_rad or {}).get(st.side)))
        tables = tuple(built)
    by_side = {t.side: t for t in tables}
    sides = []
    x0 = [operating_point.x_m]
    if collar_tilt is not None:
        x0 += [0.0, 0.0]
    for st in operating_point.sides:
        ps = sets[st.side]
        psi = 2.0 * np.pi * np.arange(st.n_pads) / st.n_pads + ps.pivot_angle_rad
        sides.append(PadSide(side=st.side, n_pads=st.n_pads, table=by_side[st.side],
                             pitch_inertia_kg_m2=ps.pitch_inertia_kg_m2,
                             roll_inertia_kg_m2=ps.roll_inertia_kg_m2, pivot_angles_rad=psi,
                             pivot_radius_m=float(ps.pivot_radius_m or 0.0),
                             pivot_stiffness_N_m=ps.pivot_stiffness_N_m,
                             pad_mass_kg=ps.pad_mass_kg, fill_lag=lags.get(st.side)))
        for k in range(st.n_pads):
            x0 += [st.solution.pitch_rad, st.solution.roll_rad]
            if ps.axial_dof:
                x0 += [-st.pad_load_N / ps.pivot_stiffness_N_m]  # w = −δ = −W/k_p
    x0 += [0.0] * sum(st.n_pads * lags[st.side].n_states for st in operating_point.sides
                      if st.side in lags)
    return CollarPadsSystem(sides, rotor_mass_kg, operating_point.clearance_m
                            if clearance_m is None else clearance_m,
                            operating_point.load_N if load_N is None else load_N,
                            dissipation, collar_tilt, reference_position=np.array(x0),
                            added_tilt_damping_N_m_s_rad=added_tilt_damping_N_m_s_rad)
