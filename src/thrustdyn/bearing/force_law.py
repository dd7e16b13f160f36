"""What the axial models take from a bearing: its force law vs collar position.

Convention (paper eq. 2-7, guide section 3): the collar position x [m] is measured from the
direct side; the direct pivot film is x, the reverse one cl - x. The net film force on the collar,
positive towards +x (away from the direct pads), is F(x) = F_dir(x) - F_rev(cl - x): strictly
decreasing in x, so the stiffness k(x) = -dF/dx > 0. The squeeze-film force on the collar is
-C(x)·x' with C(x) = C_dir(x) + C_rev(cl - x) > 0.
"""

from __future__ import annotations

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
