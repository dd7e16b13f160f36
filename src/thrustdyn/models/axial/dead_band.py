"""A chain's static state inside its bearings' dead bands: a set, and the faces it ends at.

Where a directed supply leaves a band of the float in which neither side of a bearing carries
a film (``BearingCurves.dead_band_m``, F = C = 0), a zero-load static state inside it is not a
point: the collar is free to move through the band. With every film of the chain inside its
band the static stiffness matrix K = ∂f/∂u at the state is singular along the collar's free
motion n (its null vector). Moving along u(t) = u_eq + t·n the film positions change
linearly, x_j(t) = x_j(0) + t·dx_j, and the set ends where the first film reaches an edge of
its band: that film's face (the direct side at the band's low edge, the reverse side at its
high edge) then starts to carry. The modes "with the collar resting on a face" are those of
the chain linearised at that end, with the face's law at its band edge: its side's one-sided
stiffness and damping there (``SideTable.values`` counts the edge node as wet), the other
films still dry.

Where several DOFs are free (K has a null space N of dimension k > 1, e.g. the rig chain's
housing on a constant-force loader floating with its film dry), the set is k-dimensional and
each face is reached separately: for each film and each edge of its band, a move in the null
space N that brings that film to the edge while holding the other films' positions (∇x_i·d = 0
for i ≠ j, when the free motions allow it; else the smallest move, d ∝ N Nᵀ ∇x_j, with ∇x_j the
film's position gradient); the face counts when every other film is still strictly inside its
band there.
The modes at a face depend only on which face carries (the laws are zero inside the bands and
the structure is linear), not on where in the set it is reached; the free motions left (k − 1
of them) are zero-frequency modes of that face's linearisation.
"""

from __future__ import annotations

import dataclasses

import numpy as np

from thrustdyn.units import m_to_um

NULL_RTOL = 1e-12
"""A singular value of K below NULL_RTOL·max(|K|, 1 N/m) counts as zero."""


@dataclasses.dataclass(frozen=True)
class BandFace:
    """One end of the dead-band set: the collar resting on a bearing's face.

    Attributes
    ----------
    face : {"direct", "reverse"}
        The side of ``bearing`` that carries there.
    bearing : str
        The film link (bearing) whose face it is.
    position_m : float
        That bearing's collar position x at the face (its band edge) [m].
    state_m : numpy.ndarray
        The chain's DOF displacements there [m], shape (n_dof,).
    """

    face: str
    bearing: str
    position_m: float
    state_m: np.ndarray

    @property
    def position_um(self) -> float:
        """:attr:`position_m` in µm."""
        return m_to_um(self.position_m)


@dataclasses.dataclass(frozen=True)
class DeadBandState:
    """A zero-load static state inside the bearings' dead bands.

    Attributes
    ----------
    bands_m : dict
        Bearing name -> its dead band (low, high) [m].
    faces : tuple of BandFace
        One free DOF: the two ends of the set, first with the free motion's largest DOF (the
        shaft) moving towards −u, then towards +u (each bearing's film moves with its
        orientation). Several: every face reachable in the set (film by film in the links'
        order, its direct face first; module docstring).
    """

    bands_m: dict
    faces: tuple

    @property
    def bands_um(self) -> dict:
        """Bearing name -> [low, high] [µm]."""
        return {k: [m_to_um(a), m_to_um(b)] for k, (a, b) in self.bands_m.items()}


def dead_band_state(chain) -> DeadBandState | None:
    """The dead-band set of a chain's static equilibrium, or None when it is a point.

    Parameters
    ----------
    chain : AxialChain
        With its static ``equilibrium_state`` (the solve of the chain; inside a band any point
        of the set has zero residual).

    Returns
    -------
    DeadBandState or None
        None unless every film link is inside its law's dead band at the equilibrium (zero
        film force there) and K is singular there (:func:`band_faces`).
    """
    return band_faces(chain, chain.film_links, chain.equilibrium_state)


def band_faces(system, film_links, u_m) -> DeadBandState | None:
    """The dead-band set through a state u of a system of films, or None when u is not in one.

    Parameters
    ----------
    system : object
        With ``internal_force(x, v)`` (f, ∂f/∂x, ∂f/∂v for (n, N) samples) and
        ``film_positions(u)`` ((n_films, N) collar positions of ``film_links``).
    film_links : sequence of FilmLink
        The films (their ``name`` and ``law``).
    u_m : array_like
        DOF displacements [m], shape (n_dof,).

    Returns
    -------
    DeadBandState or None
    """
    links = tuple(film_links)
    if not links:
        return None
    u = np.asarray(u_m, dtype=float)
    x = np.asarray(system.film_positions(u[:, None]), dtype=float)[:, 0]
    bands = {}
    for link, xj in zip(links, x):
        band = getattr(link.law, "dead_band_m", None)
        if band is None or not band[0] < xj < band[1]:
            return None
        bands[link.name] = band
    n = u.size
    _, kx, _ = system.internal_force(u[:, None], np.zeros((n, 1)))
    K = np.asarray(kx, dtype=float)[:, :, 0]
    _, sv, vt = np.linalg.svd(K)
    null = sv <= NULL_RTOL * max(float(np.max(np.abs(K))), 1.0)
    if not null.any():
        return None
    if np.count_nonzero(null) != 1:
        return DeadBandState(bands_m=bands,
                             faces=_faces_of_a_set(system, links, u, x, bands, vt[null]))
    direction = vt[np.flatnonzero(null)[0]]
    dx = np.asarray(system.film_positions((u + direction)[:, None]), dtype=float)[:, 0] - x
    if direction[np.argmax(np.abs(direction))] < 0:  # its largest DOF moving towards +u
        direction, dx = -direction, -dx
    ends = []
    for sign in (-1.0, 1.0):
        best = None
        for link, xj, dxj in zip(links, x, dx):
            if dxj == 0.0:
                continue
            for k, side in ((0, "direct"), (1, "reverse")):
                t = (bands[link.name][k] - xj) / dxj
                if sign * t > 0 and (best is None or abs(t) < abs(best[0])):
                    best = (t, link.name, side, bands[link.name][k])
        if best is None:
            return DeadBandState(bands_m=bands, faces=())
        t, name, side, position = best
        ends.append(BandFace(face=side, bearing=name, position_m=float(position),
                             state_m=u + t * direction))
    return DeadBandState(bands_m=bands, faces=tuple(ends))


def _faces_of_a_set(system, links, u, x, bands, null) -> tuple:
    """The faces of a dead-band set with several free DOFs (module docstring): (k, n) rows of
    ``null`` span the free motions."""
    # film positions are linear in u: their gradients, (n_films, n) and in null coordinates
    grads = np.array([np.asarray(system.film_positions((u + e)[:, None]), dtype=float)[:, 0] - x
                      for e in np.eye(u.size)]).T
    A = grads @ null.T
    faces = []
    for j, link in enumerate(links):
        target = np.zeros(len(links))
        target[j] = 1.0
        c = np.linalg.lstsq(A, target, rcond=None)[0]  # film j moves, the others held if they can
        if not np.allclose(A @ c, target, atol=1e-9):
            c = A[j]  # else the smallest move of film j: its gradient in the null space
        d = null.T @ c
        rate = float(grads[j] @ d)
        if not rate > 0.0:
            continue
        for k, side in ((0, "direct"), (1, "reverse")):
            state = u + (bands[link.name][k] - x[j]) / rate * d
            xs = np.asarray(system.film_positions(state[:, None]), dtype=float)[:, 0]
            if all(bands[other.name][0] < xo < bands[other.name][1]
                   for i, (other, xo) in enumerate(zip(links, xs)) if i != j):
                faces.append(BandFace(face=side, bearing=link.name,
                                      position_m=float(bands[link.name][k]), state_m=state))
    return tuple(faces)


def loaded_face_start(system, film_links, u_m, static_force_N) -> np.ndarray | None:
    """The state a static load pushes a system onto from inside its films' dead bands.

    From u, while the stiffness K = ∂f/∂u is singular (films dry), the load's part in K's
    null space, d = N Nᵀ f_static, moves the free DOFs until the first dry film reaches the
    band edge ahead of it (its face then carries, with its law at the edge); repeated until K
    is regular or the load has no part in the null space. That state is where Newton's method
    starts for the loaded static equilibrium, which is a point again, on the loaded faces.

    Parameters
    ----------
    system, film_links
        As :func:`band_faces`.
    u_m : array_like
        Start [m], shape (n_dof,).
    static_force_N : array_like
        f_static [N], shape (n_dof,).

    Returns
    -------
    numpy.ndarray or None
        The start [m], or None when u is not inside the bands or the load does not push
        the free DOFs.
    """
    links = tuple(film_links)
    u = np.asarray(u_m, dtype=float).copy()
    f = np.asarray(static_force_N, dtype=float)
    moved = False
    for _ in range(2 * len(links) + 1):
        n = u.size
        _, kx, _ = system.internal_force(u[:, None], np.zeros((n, 1)))
        K = np.asarray(kx, dtype=float)[:, :, 0]
        _, sv, vt = np.linalg.svd(K)
        null = vt[sv <= NULL_RTOL * max(float(np.max(np.abs(K))), 1.0)]
        if null.size == 0:
            return u if moved else None
        d = null.T @ (null @ f)
        if not np.any(d):
            return None
        x = np.asarray(system.film_positions(u[:, None]), dtype=float)[:, 0]
        dx = np.asarray(system.film_positions((u + d)[:, None]), dtype=float)[:, 0] - x
        step = None
        for link, xj, dxj in zip(links, x, dx):
            band = getattr(link.law, "dead_band_m", None)
            if band is None or dxj == 0.0 or not band[0] - 1e-12 * band[1] <= xj <= band[1] * (
                    1 + 1e-12):
                continue
            t = (band[0] - xj) / dxj if dxj < 0 else (band[1] - xj) / dxj
            if t > 1e-12 * abs(band[1] / dxj) and (step is None or t < step):
                step = t
        if step is None:
            return None
        u = u + step * d
        moved = True
    return u
