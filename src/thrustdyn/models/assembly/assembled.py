"""The assembly of elements on free coordinates: matrices, held DOFs, forces and exact
Jacobians for N samples, gaps and films (the equations: package docstring).
"""

from __future__ import annotations

from functools import cached_property
from typing import NamedTuple, Sequence

import numpy as np

from thrustdyn.errors import InputError

from thrustdyn.models.assembly.elements import (
    GROUND, AxialFilm, CollarFilm, CubicSpring, HertzPivot, LinearElement, Loader, law_domain,
)


def collar_film_forces(maps, laws, z, zd, out=None, rates=None, jacobians: bool = True):
    """Σ_j of −B_jᵀQ_j(q_j, q_j') and its Jacobians, q_j = offset_j + B_j z (CollarFilm).

    Parameters
    ----------
    maps : sequence of (numpy.ndarray, numpy.ndarray)
        Per collar (B_j (3, n), offset_j (3,)).
    laws : sequence of CollarFilmLaw
        The collars' laws.
    z, zd : numpy.ndarray
        (n, N) coordinates [m, rad] and their rates.
    out : tuple of numpy.ndarray, optional
        (f (n, N), ∂f/∂z, ∂f/∂z' (n, n, N)) to add to (default zeros).
    rates : sequence of numpy.ndarray, optional
        q_j' at z' = 0 (held DOFs moving).
    jacobians : bool
        False: the forces alone (the laws' ``forces``, the same values), the Jacobians
        returned as None (``out`` then holds f only, if given).

    Returns
    -------
    tuple of numpy.ndarray
        (f [N], ∂f/∂z, ∂f/∂z').
    """
    n, S = z.shape
    if out is None:
        out = ((np.zeros((n, S)), np.zeros((n, n, S)), np.zeros((n, n, S))) if jacobians
               else (np.zeros((n, S)), None, None))
    f, dfdz, dfdv = out
    for j, ((B, off), law) in enumerate(zip(maps, laws)):
        q = _columns(off) + B @ z
        qd = B @ zd
        if rates is not None:
            qd = qd + _columns(rates[j])
        idx = np.flatnonzero(np.any(B != 0, axis=0))
        Bs = B[:, idx]
        if not jacobians:
            f[idx] -= Bs.T @ law.forces(q, qd)
            continue
        Q, J, D = law.generalised_forces(q, qd)
        f[idx] -= Bs.T @ Q
        dfdz[np.ix_(idx, idx)] -= np.einsum("ai,abs,bj->ijs", Bs, J, Bs)
        dfdv[np.ix_(idx, idx)] -= np.einsum("ai,abs,bj->ijs", Bs, D, Bs)
    return f, dfdz, dfdv


def collar_film_jacobians(maps, laws, z, zd, dofs):
    """The block on ``dofs`` of collar_film_forces' Jacobians, without the dense ones.

    −Σ_j B_j,dᵀ·(∂Q_j/∂q, ∂Q_j/∂q')·B_j,d with B_j,d the columns of B_j on ``dofs``: the
    (c, c, N) block that the dense (n, n, N) Jacobians would hold there, at the cost of the
    laws alone. Every collar's columns must lie in ``dofs`` (its nonlinear DOFs).

    Parameters
    ----------
    maps : sequence of (numpy.ndarray, numpy.ndarray)
        Per collar (B_j (3, n), offset_j (3,)).
    laws : sequence of CollarFilmLaw
        The collars' laws.
    z, zd : numpy.ndarray
        (n, N) coordinates [m, rad] and their rates.
    dofs : numpy.ndarray
        (c,) sorted coordinate indices holding every nonzero column of the maps.

    Returns
    -------
    tuple of numpy.ndarray
        (∂f/∂z, ∂f/∂z') on ``dofs``, each (c, c, N).

    Raises
    ------
    InputError
        If a map has a nonzero column outside ``dofs``.
    """
    dofs = np.asarray(dofs, dtype=int)
    S = z.shape[1]
    dfdz = np.zeros((dofs.size, dofs.size, S))
    dfdv = np.zeros_like(dfdz)
    zc, zdc = z[dofs], zd[dofs]
    for (B, off), law in zip(maps, laws):
        Bs = B[:, dofs]
        if np.any(np.delete(B, dofs, axis=1)):
            raise InputError("dofs", dofs.tolist(), "a collar map has columns outside them")
        _, J, D = law.generalised_forces(_columns(off) + Bs @ zc, Bs @ zdc)
        dfdz -= np.einsum("ai,abs,bj->ijs", Bs, J, Bs)
        dfdv -= np.einsum("ai,abs,bj->ijs", Bs, D, Bs)
    return dfdz, dfdv


class HeldState(NamedTuple):
    """What the held DOFs contribute to the free coordinates' forces.

    Attributes
    ----------
    force : numpy.ndarray
        Tᵀ(K_p h + C_p h') on the free coordinates [N], (n,).
    film_offsets : numpy.ndarray
        a_j = x_ref,j + s_j·(h_collar − h_pads) of the 1-DOF films [m], (n_films,).
    film_rates : numpy.ndarray or None
        h'_collar − h'_pads of the 1-DOF films [m/s] (None: at rest).
    positions : numpy.ndarray
        h, every physical DOF [m] (zero on the free rows).
    collar_offsets : tuple of numpy.ndarray
        q at z = 0 of each collar, (3,) each.
    collar_rates : tuple of numpy.ndarray or None
        q' at z' = 0 of each collar (None: at rest).
    """

    force: np.ndarray
    film_offsets: np.ndarray
    film_rates: np.ndarray | None
    positions: np.ndarray
    collar_offsets: tuple
    collar_rates: tuple | None


def _columns(a: np.ndarray) -> np.ndarray:
    """A held contribution as columns: (k,) -> (k, 1); (k, N), one per sample, as it is."""
    return a[:, None] if a.ndim == 1 else a


def _law_values(law, x: np.ndarray) -> tuple:
    """F, dF/dx, C, dC/dx of a 1-DOF film law at positions x: by its ``force_and_damping``
    when it has one (the same numbers as ``force`` and ``damping`` in one evaluation:
    bearing/force_law.py), else by the two calls."""
    both = getattr(law, "force_and_damping", None)
    if both is not None:
        return both(x)
    (F, dF), (C, dC) = law.force(x), law.damping(x)
    return F, dF, C, dC


def _scatter(index: dict, elements, attrs, n: int) -> tuple[np.ndarray, ...]:
    """Per attribute of ``attrs``, Σ_e P_eᵀ·A_e·P_e: each element's matrix added onto its
    DOFs' rows and columns, element by element (each element's rows found once)."""
    out = [np.zeros((n, n)) for _ in attrs]
    for e in elements:
        idx = np.array([index[d] for d in e.dofs])
        rows, cols = idx[:, None], idx[None, :]  # the block np.ix_(idx, idx)
        for k, attr in enumerate(attrs):
            mat = getattr(e, attr)
            if mat is not None:
                out[k][rows, cols] += mat
    return tuple(out)


class Assembly:
    """Elements on named physical DOFs, assembled on free coordinates (module docstring).

    Parameters
    ----------
    dofs : sequence of str
        The physical DOFs (``GROUND`` is appended as the last one).
    elements : sequence
        LinearElement, Loader, CubicSpring, HertzPivot, AxialFilm and CollarFilm elements.
    coordinates : sequence of sequence of str, optional
        The free coordinates, each the physical DOFs it moves together (default: one per
        physical DOF other than ground). Physical DOFs in none are held.
    speed_rad_s : float
        Spin speed Ω of the gyroscopic terms [rad/s].
    held_positions : numpy.ndarray, optional
        Positions of every physical DOF [m] (ground last), of which the held ones are read:
        the default held state ``held`` (default: every held DOF at rest at 0).

    Attributes
    ----------
    dof_names : tuple of str
        The physical DOFs, ground last.
    index : dict
        Physical DOF name -> row.
    T : numpy.ndarray
        (n_p, n) incidence of the free coordinates.
    held : HeldState
        The default held state of the calls.
    """

    def __init__(self, dofs: Sequence[str], elements, coordinates=None, speed_rad_s: float = 0.0,
                 held_positions=None):
        names = tuple(dofs) + (GROUND,)
        if len(set(names)) != len(names):
            raise ValueError("the DOF names of an assembly must be unique (ground is implicit)")
        self.dof_names = names
        self.index = {name: i for i, name in enumerate(names)}
        if coordinates is None:
            coordinates = [(d,) for d in dofs]
        T = np.zeros((len(names), len(coordinates)))
        for j, group in enumerate(coordinates):
            for d in group:
                T[self.index[d], j] = 1.0
        self.T = T
        self.held_rows = np.flatnonzero(~np.any(T != 0, axis=1))
        self.speed_rad_s = float(speed_rad_s)
        elements = tuple(elements)
        self.elements = elements
        linear = [e for e in elements if isinstance(e, LinearElement)]
        linear += [s for s in (e.spring() for e in elements if isinstance(e, Loader)) if s]
        self._linear_elements = tuple(linear)
        self.loaders = tuple(e for e in elements if isinstance(e, Loader))
        self.films = tuple(e for e in elements if isinstance(e, AxialFilm))
        self.collars = tuple(e for e in elements if isinstance(e, CollarFilm))
        self.cubic = tuple(e for e in elements if isinstance(e, (CubicSpring, HertzPivot)))
        self._build_films()
        self.held = self.held_state(np.zeros(len(names)) if held_positions is None
                                    else held_positions)

    @property
    def n_dof(self) -> int:
        """Number of free coordinates n."""
        return self.T.shape[1]

    # -- linear part ---------------------------------------------------------------------------
    @cached_property
    def physical_matrices(self) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """(M_p, K_p, C_p, G_p) on the physical DOFs (ground last)."""
        n = len(self.dof_names)
        return _scatter(self.index, self._linear_elements,
                        ("mass", "stiffness", "damping", "gyroscopic"), n)

    @cached_property
    def matrices(self) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """(M, K, C, G) = Tᵀ(M_p, K_p, C_p, G_p)T on the free coordinates."""
        T = self.T
        return tuple(T.T @ A @ T for A in self.physical_matrices)

    @cached_property
    def _has_linear(self) -> bool:
        """Whether any constant stiffness, damping or gyroscopic term acts on the free
        coordinates or couples them to the held DOFs."""
        return bool(any(A.any() for A in self.matrices[1:]) or any(
            A.any() for A in self._held_coupling))

    @cached_property
    def _held_coupling(self):
        """(Tᵀ K_p[:, held], Tᵀ C_p[:, held])."""
        _, K, C, _ = self.physical_matrices
        h = self.held_rows
        return self.T.T @ K[:, h], self.T.T @ C[:, h]

    def load_vector(self, scale: dict | None = None) -> np.ndarray:
        """Tᵀ·p: the loaders' loads on the free coordinates [N] (reactions on held DOFs
        dropped).

        Parameters
        ----------
        scale : dict, optional
            Loader name -> factor on its load (default 1).

        Returns
        -------
        numpy.ndarray
            (n,) [N].
        """
        p = np.zeros(len(self.dof_names))
        for e in self.loaders:
            load = e.load_N * (1.0 if scale is None else scale.get(e.name, 1.0))
            p[self.index[e.node]] += load
            p[self.index[e.reference]] -= load
        return self.T.T @ p

    # -- held DOFs ---------------------------------------------------------------------------------
    def held_state(self, positions, rates=None) -> HeldState:
        """The held DOFs' contribution at positions h (and velocities h').

        Parameters
        ----------
        positions : numpy.ndarray
            h on every physical DOF [m], (n_p,) or (n_p, N) for one held state per sample
            (only the held rows are read).
        rates : numpy.ndarray, optional
            h' [m/s] (default at rest), of the shape of positions.

        Returns
        -------
        HeldState
        """
        positions = np.asarray(positions, dtype=float)
        samples = positions.shape[1:]  # () or (N,): one held state per sample
        h = np.zeros((len(self.dof_names),) + samples)
        rows = self.held_rows
        h[rows] = positions[rows]
        k_h, c_h = self._held_coupling
        force = k_h @ h[rows]
        film_rates = collar_rates = None
        if rates is not None:
            hd = np.zeros_like(h)
            hd[rows] = np.broadcast_to(np.asarray(rates, dtype=float), h.shape)[rows]
            force = force + c_h @ hd[rows]
            film_rates = self._film_held @ hd
            collar_rates = tuple(Bp @ hd for Bp in self._collar_held)
        shape = (-1,) + (1,) * len(samples)
        offsets = self._film_ref.reshape(shape) + self._s.reshape(shape) * (self._film_held @ h)
        collar_offsets = tuple(off.reshape(shape) + Bp @ h
                               for off, Bp in zip(self._collar_ref, self._collar_held))
        return HeldState(force, offsets, film_rates, h, collar_offsets, collar_rates)

    def _build_films(self):
        n_phys = len(self.dof_names)
        held = np.zeros(n_phys)
        held[self.held_rows] = 1.0
        # 1-DOF films: incidence rows (+1 collar, −1 pads), free part d = D_p T, held part
        nf = len(self.films)
        D = np.zeros((nf, n_phys))
        for j, film in enumerate(self.films):
            D[j, self.index[film.collar]] += 1.0
            D[j, self.index[film.pads]] -= 1.0
        d = D @ self.T
        s = np.array([float(f.orientation) for f in self.films])
        self.d, self._s, self.sd = d, s, s[:, None] * d
        self._film_held = D * held[None, :]
        self._film_ref = np.array([float(f.x_ref_m) for f in self.films])
        self._laws = tuple((f.law, float(f.orientation)) for f in self.films)
        n = self.n_dof
        self._ddt = (d[:, :, None] * d[:, None, :]).reshape(nf, n * n).T  # columns d_j·d_jᵀ
        # 3-DOF collars: q = q_ref + B_p u
        maps, held_maps, refs = [], [], []
        for c in self.collars:
            s_c = float(c.orientation)
            Bp = np.zeros((3, n_phys))
            Bp[0, self.index[c.axial]] += s_c
            Bp[0, self.index[c.pads]] -= s_c
            Bp[1, self.index[c.theta_x]] += s_c
            Bp[2, self.index[c.theta_y]] += s_c
            B = Bp @ self.T
            idx = np.flatnonzero(np.any(B != 0, axis=0))
            maps.append((B, idx, B[:, idx]))
            held_maps.append(Bp * held[None, :])
            refs.append(np.array([float(c.x_ref_m), 0.0, 0.0]))
        self._collar_maps = tuple(maps)
        self._collar_held = tuple(held_maps)
        self._collar_ref = tuple(refs)
        self._cubic = tuple(((self.T[self.index[c.a]] - self.T[self.index[c.b]]),
                             self.index[c.a], self.index[c.b], c.law)
                            for c in self.cubic)

    def collar_maps(self, held: HeldState | None = None) -> list[tuple[np.ndarray, np.ndarray]]:
        """Per collar (B_j (3, n), offset_j (3,)): q_j = offset_j + B_j z."""
        held = self.held if held is None else held
        return [(B, off) for (B, _, _), off in zip(self._collar_maps, held.collar_offsets)]

    # -- state-dependent part ----------------------------------------------------------------------
    def internal_force(self, z, zd, held: HeldState | None = None, *, linear: bool = True):
        """f, ∂f/∂z, ∂f/∂z' on the free coordinates for N samples.

        Parameters
        ----------
        z, zd : numpy.ndarray
            (n, N) positions [m] and velocities [m/s].
        held : HeldState, optional
            The held DOFs (default: at their positions given at construction, at rest).
        linear : bool
            Include the linear part K z + (C + ΩG) z' + Tᵀ(K_p h + C_p h').

        Returns
        -------
        f : numpy.ndarray
            (n, N) [N].
        dfdz, dfdv : numpy.ndarray
            (n, n, N) [N/m], [N·s/m].
        """
        held = self.held if held is None else held
        if self._films_on_one is not None:
            return self._one_coordinate_film_force(z, zd, held)
        n, n_samples = z.shape
        with_linear = linear and self._has_linear
        if with_linear:
            _, K, C, G = self.matrices
            Cs = C + self.speed_rad_s * G if self.speed_rad_s else C
            f = K @ z + Cs @ zd + _columns(held.force)
        else:
            K = Cs = self._zero_matrix
            f = None
        if self._laws:
            d = self.d
            xf, w = self._film_motion(z, zd, held)
            F, dF, C_f, dC = self._film_laws(xf)
            s = self._s[:, None]
            g = C_f * w - s * F
            kc = np.empty((len(self._laws), 2 * n_samples))  # [∂g/∂u_collar | C] per film
            np.multiply(s * dC, w, out=kc[:, :n_samples])
            kc[:, :n_samples] -= dF
            kc[:, n_samples:] = C_f
            f = d.T @ g if f is None else f + d.T @ g
            jac = self._ddt @ kc  # (n², 2N): Σ_j d_j·d_jᵀ·[∂g_j/∂u_collar | C_j]
            if with_linear:
                jac[:, :n_samples] += K.reshape(-1, 1)
                jac[:, n_samples:] += Cs.reshape(-1, 1)
            dfdz = jac[:, :n_samples].reshape(n, n, n_samples)
            dfdv = jac[:, n_samples:].reshape(n, n, n_samples)
        else:
            if f is None:
                f = np.zeros((n, n_samples))
            dfdz = np.empty((n, n, n_samples))
            dfdz[:] = K[:, :, None]
            dfdv = np.empty((n, n, n_samples))
            dfdv[:] = Cs[:, :, None]
        if self.collars:
            maps = [(B, off) for (B, _, _), off in zip(self._collar_maps, held.collar_offsets)]
            collar_film_forces(maps, [c.law for c in self.collars], z, zd, (f, dfdz, dfdv),
                               held.collar_rates)
        h = held.positions
        for t, ra, rb, law in self._cubic:  # two-DOF nonlinear springs g(u_a − u_b)
            gc, k_e = law(t @ z + (h[ra] - h[rb]))
            idx = np.flatnonzero(t)
            ts = t[idx]
            f[idx] += ts[:, None] * gc[None, :]
            dfdz[np.ix_(idx, idx)] += (ts[:, None] * ts[None, :])[:, :, None] * k_e[None, None, :]
        return f, dfdz, dfdv

    @cached_property
    def _films_on_one(self):
        """(s, unit, s_row, ones) for an assembly of one free coordinate acted on by 1-DOF
        films alone (no linear part, collars or springs: the one-mass model), s the films'
        orientations as a column (n_films, 1), unit whether every film's collar is that
        coordinate (d_j = 1), s_row and ones the orientations and ones as rows (1, n_films)
        (the sums over the films as one product each), else None: :meth:`internal_force` then
        takes :meth:`_one_coordinate_film_force`."""
        if (self.n_dof != 1 or not self._laws or self.collars or self._cubic
                or self._has_linear or not np.all(np.abs(self.d) == 1.0)):
            return None
        s = self._s[:, None].copy()
        return s, bool(np.all(self.d == 1.0)), s.T.copy(), np.ones((1, s.size))

    @cached_property
    def _faces_on_one(self):
        """(face_values, tau, ones, A, cl) when the one-coordinate films (every collar on the
        coordinate) share one law with ``face_values`` (bearing/force_law.py) and no table
        bank, else None: the films' faces h = A·z + B, A (2, n_films, 1) = (s; −s), B the
        direct datums a_j and cl − a_j, evaluated in one call; tau = (s; −s) and ones as rows
        (1, 2·n_films), the face sums each one product."""
        one = self._films_on_one
        if one is None or not one[1] or len(self._films_by_law) != 1 or self._film_bank:
            return None
        law = self._films_by_law[0][0]
        face_values = getattr(law, "face_values", None)
        if face_values is None:
            return None
        s = one[0]
        A = np.stack([s, -s])
        return (face_values, A.reshape(1, -1), np.ones((1, A.size)), A,
                float(law.clearance_m))

    def _face_offsets(self, held: HeldState) -> np.ndarray:
        """B (2, n_films, 1) of :attr:`_faces_on_one` at a held state (at rest, one state for
        every sample): the last one kept, so a model's own held state forms it once."""
        last = self.__dict__.get("_face_offsets_last")
        if last is not None and last[0] is held:
            return last[1]
        a = np.asarray(held.film_offsets, dtype=float)
        B = np.stack([a, self._faces_on_one[4] - a])[:, :, None]
        self.__dict__["_face_offsets_last"] = (held, B)  # one tuple: read and set at once
        return B

    def _film_motion(self, z, zd, held):
        """(x, w): every film's gap coordinate x_j = s_j·d_j·z + a_j and rate w_j = d_j·z'
        (+ the held rates), one row per film, one column per sample."""
        xf = self.sd @ z + _columns(held.film_offsets)
        w = self.d @ zd
        if held.film_rates is not None:
            w = w + _columns(held.film_rates)
        return xf, w

    def _one_coordinate_film_force(self, z, zd, held: HeldState):
        """:meth:`internal_force` of a one-coordinate assembly of 1-DOF films, each moved by
        the coordinate (d_j = ±1): the same equations with fewer array operations.

        x_j = s_j·d_j·z + a_j, w_j = d_j·z' (+ the held rates), g_j = C_j·w_j − s_j·F_j;
        f = Σ_j d_j·g_j, ∂f/∂z = Σ_j (s_j·C'_j·w_j − F'_j), ∂f/∂z' = Σ_j C_j (d_j² = 1), every
        film law evaluated once on all samples (:meth:`_film_laws`). With every collar on the
        coordinate and the housings at rest (w_j = z'), f = z'·Σ_j C_j − Σ_j s_j·F_j and
        ∂f/∂z = z'·Σ_j s_j·C'_j − Σ_j F'_j: each sum over the films one product with a row.
        """
        faces = self._faces_on_one
        if faces is not None and held.film_rates is None and held.film_offsets.ndim == 1:
            # every face of every film in one call: f = z'·Σ C − Σ τ·W, ∂f/∂z = z'·Σ τ·C' − Σ W'
            face_values, tau, ones, A, _ = faces
            W, dW, C_f, dC = face_values(A * z + self._face_offsets(held))
            rows = (tau.size, z.shape[1])
            # ndarray.dot: numpy.dot's product without its dispatch (0.7 against 1.0 µs here)
            dfdv = ones.dot(C_f.reshape(rows))
            f = dfdv * zd - tau.dot(W.reshape(rows))
            dfdz = tau.dot(dC.reshape(rows)) * zd - ones.dot(dW.reshape(rows))
            return f, dfdz[None], dfdv[None]
        s, unit, s_row, ones = self._films_on_one
        if unit:
            xf = s * z + _columns(held.film_offsets)
        else:
            xf, w = self._film_motion(z, zd, held)
        F, dF, C_f, dC = self._film_laws(xf)
        dfdv = np.dot(ones, C_f)  # (1, N): Σ_j C_j
        if unit and held.film_rates is None:  # every film moving at z'
            f = dfdv * zd - np.dot(s_row, F)
            dfdz = np.dot(s_row, dC) * zd - np.dot(ones, dF)
        else:
            if unit:
                w = zd + _columns(held.film_rates)
            g = C_f * w - s * F
            f = np.dot(ones, g) if unit else self.d.T @ g
            dfdz = np.dot(ones, (s * dC) * w - dF)
        return f, dfdz[None], dfdv[None]

    @cached_property
    def _zero_matrix(self) -> np.ndarray:
        """The (n, n) zero stiffness and damping of an assembly without a linear part."""
        return np.zeros((self.n_dof, self.n_dof))

    @cached_property
    def _film_bank(self):
        """Every 1-DOF film's side interpolants in one LogLogBank, or None unless every law is
        a tabulated BearingCurves: rows W_dir then C_dir of every film (at x), then W_rev and
        C_rev (at cl − x), so that the positions are two blocks and each of F, dF/dx, C,
        dC/dx one operation on two of them."""
        if not self.films or not all(hasattr(f.law, "film_curves") for f in self.films):
            return None
        from thrustdyn.bearing.interpolation import LogLogBank

        cl = np.array([float(f.law.clearance_m) for f in self.films])[:, None]
        lo, hi = self._domains[:, 0:1], self._domains[:, 1:2]
        slack = 1e-12 * cl
        curves = [f.law.film_curves for f in self.films]  # (W_dir, W_rev, C_dir, C_rev) each
        rows = [c[k] for k in (0, 2, 1, 3) for c in curves]
        return LogLogBank(rows), cl, lo, hi, lo - slack, hi + slack

    def _film_laws(self, xf):
        """F, dF/dx, C, dC/dx of every 1-DOF film at positions xf (n_films, N).

        Tabulated laws are evaluated together (the LogLogBank gives exactly what each law's
        ``force`` and ``damping`` give, F = W_dir(x) − W_rev(cl − x), C = C_dir + C_rev);
        a position outside a table takes the per-law path, which raises.
        """
        if self._film_bank is not None:
            bank, cl, lo, hi, lo_slack, hi_slack = self._film_bank
            if (xf >= lo_slack).all() and (xf <= hi_slack).all():
                X = np.minimum(np.maximum(xf, lo), hi)
                nf, n_samples = X.shape
                S = np.empty((2, 2, nf, n_samples))  # (x, cl − x) × (W, C) × films
                S[0] = X
                S[1] = cl - X
                y, dy = bank(S.reshape(4 * nf, n_samples))
                y = y.reshape(4, nf, n_samples)  # W_dir, C_dir, W_rev, C_rev
                dy = dy.reshape(4, nf, n_samples)
                return y[0] - y[2], dy[0] + dy[2], y[1] + y[3], dy[1] - dy[3]
        if len(self._films_by_law) == 1:  # one law object for every film: no scatter
            # one call on the (n_films, N) positions (a law takes positions of any shape)
            F, dF, C, dC = _law_values(self._films_by_law[0][0], xf)
            shape = xf.shape
            if (type(F) is type(dF) is type(C) is type(dC) is np.ndarray
                    and F.shape == dF.shape == C.shape == dC.shape == shape):
                return F, dF, C, dC
            return tuple(np.broadcast_to(v, shape) for v in (F, dF, C, dC))
        out = np.empty((4,) + xf.shape)
        for law, rows in self._films_by_law:
            # films of one law object: one call on all their positions, (n_rows, N)
            values = _law_values(law, xf[rows])
            for k in range(4):
                out[k, rows] = values[k]  # a law's constant (a scalar) broadcast
        return out[0], out[1], out[2], out[3]

    @cached_property
    def _films_by_law(self) -> tuple:
        """(law, film rows) per distinct law object of the 1-DOF films, in first-use order:
        a law is a function of the position alone, so the films that share one are evaluated
        in one call."""
        groups: dict[int, tuple] = {}
        for j, (law, _) in enumerate(self._laws):
            groups.setdefault(id(law), (law, []))[1].append(j)
        return tuple((law, np.array(rows)) for law, rows in groups.values())

    @cached_property
    def nonlinear_dofs(self) -> np.ndarray:
        """The free coordinates the films and cubic springs act on and depend on."""
        cols = set(np.flatnonzero(np.any(self.d != 0, axis=0)).tolist())
        for _, idx, _ in self._collar_maps:
            cols.update(idx.tolist())
        for t, _, _, _ in self._cubic:
            cols.update(np.flatnonzero(t).tolist())
        return np.array(sorted(cols), dtype=int)

    # -- films and gaps ----------------------------------------------------------------------------
    def film_positions(self, z, held: HeldState | None = None) -> np.ndarray:
        """x_j of the 1-DOF films [m], (n_films, N)."""
        held = self.held if held is None else held
        return self.sd @ z + held.film_offsets[:, None]

    @cached_property
    def _domains(self) -> np.ndarray:
        return np.array([law_domain(f.law) for f in self.films]).reshape(-1, 2)

    def gap_map(self, held: HeldState | None = None) -> tuple[np.ndarray, np.ndarray]:
        """The 1-DOF films' margins x_j − lo_j, hi_j − x_j as one affine map G·z + g0."""
        a = (self.held if held is None else held).film_offsets
        lo, hi = self._domains[:, 0], self._domains[:, 1]
        return np.vstack([self.sd, -self.sd]), np.concatenate([a - lo, hi - a])[:, None]

    def gaps(self, z, held: HeldState | None = None) -> np.ndarray:
        """Margins to the ends of every film law's positions [m], (m, N): the 1-DOF films'
        lower then upper margins, then each collar's ``margins``."""
        held = self.held if held is None else held
        parts = []
        if self.films:
            G, g0 = self.gap_map(held)
            parts.append(G @ z + g0)
        for (B, off), c in zip(self.collar_maps(held), self.collars):
            parts.append(c.law.margins(off[:, None] + B @ z))
        return np.concatenate(parts, axis=0) if parts else np.zeros((0, z.shape[1]))

    def film_thicknesses(self, z, held: HeldState | None = None) -> np.ndarray:
        """Films [m], (k, N): the 1-DOF films' direct x_j then reverse cl_j − x_j, then each
        collar's ``films`` (pivot films of its pads)."""
        held = self.held if held is None else held
        parts = []
        if self.films:
            xf = self.film_positions(z, held)
            cl = np.array([float(f.law.clearance_m) for f in self.films])[:, None]
            parts += [xf, cl - xf]
        for (B, off), c in zip(self.collar_maps(held), self.collars):
            parts.append(c.law.films(off[:, None] + B @ z))
        return np.concatenate(parts, axis=0) if parts else np.zeros((0, z.shape[1]))
