"""What the axial models take from a bearing: its force law vs collar position.

Convention (paper eq. 2-7, guide section 3): the collar position x [m] is measured from the
direct side; the direct pivot film is x, the reverse one cl - x. The net film force on the collar,
positive towards +x (away from the direct pads), is F(x) = F_dir(x) - F_rev(cl - x): strictly
decreasing in x, so the stiffness k(x) = -dF/dx > 0. The squeeze-film force on the collar is
-C(x)·x' with C(x) = C_dir(x) + C_rev(cl - x) > 0.

A law whose F and C jump at some positions (a directed supply's side that is dry beyond its
table) declares them with ``force_jumps()`` (LawJump), which the stability of periodic orbits
needs (solvers/saltation.py). A law that is continuous but whose slopes dF/dx, dC/dx jump at
some positions (a supplied side's onset of starvation, where its table's interpolants are
joined) declares them with ``force_kinks()``, which the Magnus monodromy needs to keep its
order (its steps are split at an orbit's crossings of them: solvers.stability.kink_split_edges).
A law may also offer ``force_and_damping(x)`` returning (F, dF/dx, C, dC/dx): the numbers of
``force`` and ``damping`` in one evaluation (shared film checks and powers), which the
assembly's films call when it is there (models/assembly/assembled.py). A law may offer
``face_values(h)`` too: each side's load W, dW/dh, damping C and dC/dh at its own film, for
films h of shape (2, ...) (h[0] direct, h[1] reverse: F(x) = W[0] − W[1], dF/dx = W'[0] + W'[1],
C = C[0] + C[1], dC/dx = C'[0] − C'[1] at h = (x, cl − x)), raising as ``force`` does for a
closed film; the assembly's one-coordinate films then sum the faces of every film at once.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Protocol, runtime_checkable

import numpy as np


@runtime_checkable
class AxialForceLaw(Protocol):
    """Net axial stiffness force F(x) and squeeze damping C(x) of one double-sided bearing.

    x from the direct side; F(x) = F_dir(x) − F_rev(cl − x) strictly decreasing, the damping
    force −C(x)·x' with C(x) = C_dir(x) + C_rev(cl − x) > 0 (paper eq. 2-7).

    Attributes
    ----------
    clearance_m : float
        Total axial float cl [m]; the law is defined on the open interval (0, cl).
    """

    clearance_m: float
    """Total axial float cl [m]; the law is defined on the open interval (0, cl)."""

    def force(self, x_m: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Net film force and its slope.

        Parameters
        ----------
        x_m : numpy.ndarray
            Collar positions [m] (any shape).

        Returns
        -------
        f, df_dx : numpy.ndarray
            F [N] and dF/dx [N/m].
        """
        ...

    def damping(self, x_m: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Squeeze damping and its slope.

        Parameters
        ----------
        x_m : numpy.ndarray
            Collar positions [m] (any shape).

        Returns
        -------
        c, dc_dx : numpy.ndarray
            C [N·s/m] and dC/dx [N·s/m²].
        """
        ...


@dataclass(frozen=True)
class LawJump:
    """A jump of a force law at a collar position (a starved side's film ends at its fold
    there: README "Oil supply"), declared by a law's optional ``force_jumps()``.

    Attributes
    ----------
    position_m : float
        x_j [m].
    force_N : float
        F(x_j⁺) − F(x_j⁻) [N] (the ending side's load there, with the sign of its push).
    damping_N_s_m : float
        C(x_j⁺) − C(x_j⁻) [N·s/m] (the ending side's squeeze damping there, with its sign).
    """

    position_m: float
    force_N: float
    damping_N_s_m: float


def law_jumps(law) -> tuple[LawJump, ...]:
    """The jumps a force law declares (its ``force_jumps()``), () for a continuous law.

    Parameters
    ----------
    law : AxialForceLaw

    Returns
    -------
    tuple of LawJump
        By increasing position.
    """
    declare = getattr(law, "force_jumps", None)
    return () if declare is None else tuple(sorted(declare(), key=lambda j: j.position_m))


def law_kinks(law) -> tuple[float, ...]:
    """The kinks a force law declares (its ``force_kinks()``): collar positions where F and C
    are continuous but dF/dx, dC/dx jump; () for a law that declares none.

    Parameters
    ----------
    law : AxialForceLaw

    Returns
    -------
    tuple of float
        Positions x [m], increasing.
    """
    declare = getattr(law, "force_kinks", None)
    return () if declare is None else tuple(sorted(float(x) for x in declare()))
