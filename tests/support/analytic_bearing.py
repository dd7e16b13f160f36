"""Test support: an analytic double-sided bearing law, the isoviscous free-tilt pad scalings.

For an isoviscous rigid tilting pad in free-tilt equilibrium the load scales exactly as 1/h²
and the squeeze damping as 1/h³ (guide §3, §5). Per side, with a reference film h0:

    W(h) = W0·(h0/h)²,   C(h) = C0·(h0/h)³

and on the collar (direct film x, reverse film cl − x; bearing/force_law.py convention)

    F(x) = W(x) − W(cl − x),   C(x) = C(x) + C(cl − x).

Stiffening without bound and singular at both films, like the real curves: the dynamic solvers
and the axial models are tested on it against exact results (and the benchmarks time them on
it). It is an AxialForceLaw (thrustdyn.bearing.force_law), so it stands in for BearingCurves.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property

import numpy as np

from thrustdyn.errors import FilmClosureError, InputError


@dataclass(frozen=True)
class InverseSquareBearing:
    """Double-sided bearing with W ∝ 1/h² and C ∝ 1/h³ on each side (an AxialForceLaw).

    clearance_m: total float cl [m]; reference_film_m: h0 [m]; reference_load_N: W0 = W(h0) [N];
    reference_damping_N_s_m: C0 = C(h0) [N·s/m]. The zero-load position is cl/2.
    """

    clearance_m: float
    reference_film_m: float
    reference_load_N: float
    reference_damping_N_s_m: float = 0.0

    def __post_init__(self):
        for name in ("clearance_m", "reference_film_m", "reference_load_N"):
            v = getattr(self, name)
            if not (np.isfinite(v) and v > 0):
                raise InputError(name, v, "must be finite and > 0")
        if not (np.isfinite(self.reference_damping_N_s_m) and self.reference_damping_N_s_m >= 0):
            raise InputError("reference_damping_N_s_m", self.reference_damping_N_s_m, "must be >= 0")

    @classmethod
    def from_centred_stiffness(cls, clearance_m: float, stiffness_N_m: float,
                               damping_N_s_m: float = 0.0) -> "InverseSquareBearing":
        """The law whose centred (x = cl/2) net stiffness and damping are the given values.

        k(cl/2) = 2·(2W0/h0) with h0 = cl/2, so W0 = k·h0/4; C(cl/2) = 2·C0.
        """
        h0 = clearance_m / 2
        return cls(clearance_m, h0, stiffness_N_m * h0 / 4, damping_N_s_m / 2)

    def _films(self, x_m):
        x = np.asarray(x_m, dtype=float)
        h_dir, h_rev = x, self.clearance_m - x
        if not (x.min() > 0 and x.max() < self.clearance_m):
            bad = float(np.min(np.minimum(h_dir, h_rev)))
            raise FilmClosureError("film thickness [m]", bad, 0.0,
                                   f"collar position outside (0, {self.clearance_m:g}) m")
        return h_dir, h_rev

    def side_load(self, h_m):
        """One side's load W(h) = W0·(h0/h)² [N] and dW/dh [N/m] at its film h [m]."""
        h = np.asarray(h_m, dtype=float)
        w = self.reference_load_N * (self.reference_film_m / h) ** 2
        return w, -2.0 * w / h

    def side_damping(self, h_m):
        """One side's damping C(h) = C0·(h0/h)³ [N·s/m] and dC/dh [N·s/m²] at its film h [m]."""
        h = np.asarray(h_m, dtype=float)
        r = self.reference_film_m / h
        c = self.reference_damping_N_s_m * (r * r * r)  # as force_and_damping: r·r·r, not pow
        return c, -3.0 * c / h

    def side_laws(self):
        """((W, C) direct, (W, C) reverse, None): both sides' laws of their own film (equal
        sides), no pads per side carried (studies.chain_stiffness.side_curves)."""
        return (self.side_load, self.side_damping), (self.side_load, self.side_damping), None

    def force(self, x_m):
        """F(x) [N] and dF/dx [N/m]."""
        h1, h2 = self._films(x_m)
        (w1, dw1), (w2, dw2) = self.side_load(h1), self.side_load(h2)
        return w1 - w2, dw1 + dw2

    def damping(self, x_m):
        """C(x) [N·s/m] and dC/dx [N·s/m²]."""
        h1, h2 = self._films(x_m)
        (c1, dc1), (c2, dc2) = self.side_damping(h1), self.side_damping(h2)
        return c1 + c2, dc1 - dc2

    def force_and_damping(self, x_m):
        """F(x) [N], dF/dx [N/m], C(x) [N·s/m], dC/dx [N·s/m²] in one evaluation: the numbers
        of :meth:`force` and :meth:`damping` (the same side formulas on both films at once,
        :meth:`face_values`, the films' check on the films themselves: cl − x > 0 exactly
        when x < cl)."""
        x = np.asarray(x_m, dtype=float)
        h = np.empty((2,) + x.shape)
        h[0] = x
        h[1] = self._constants[0] - x
        w, dw, c, dc = self.face_values(h)
        return w[0] - w[1], dw[0] + dw[1], c[0] + c[1], dc[0] - dc[1]

    def face_values(self, h_m):
        """Each side's W [N], dW/dh [N/m], C [N·s/m], dC/dh [N·s/m²] at its own film
        (bearing/force_law.py): h_m (2, ...) [m], the direct films then the reverse ones.

        Raises
        ------
        FilmClosureError
            If a film is not > 0.
        """
        h = np.asarray(h_m, dtype=float)
        bad = h.min()
        if not bad > 0:
            raise FilmClosureError("film thickness [m]", float(bad), 0.0,
                                   f"collar position outside (0, {self.clearance_m:g}) m")
        _, h0, W0, C0, m2, m3 = self._constants
        r = h0 / h
        r2 = r * r
        w = W0 * r2
        c = C0 * (r2 * r)  # r·r·r: a tenth of pow's cost
        return w, m2 * w / h, c, m3 * c / h

    @cached_property
    def _constants(self) -> tuple:
        """(cl, h0, W0, C0, −2, −3) as 0-d arrays: an array operand costs a ufunc less than a
        Python float converted on every call (the same products, bit for bit)."""
        return tuple(np.array(float(v)) for v in (
            self.clearance_m, self.reference_film_m, self.reference_load_N,
            self.reference_damping_N_s_m, -2.0, -3.0))

    def side_films(self, x_m) -> np.ndarray:
        """Direct and reverse films [m], shape (2, ...)."""
        x = np.asarray(x_m, dtype=float)
        return np.stack([x, self.clearance_m - x])

    def zero_load_position_m(self) -> float:
        return self.clearance_m / 2
