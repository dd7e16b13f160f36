"""The tests' own grouping of equal eigenvalues (independent of solvers.linear's clusters)."""

from __future__ import annotations

import numpy as np


def equal_eigenvalue_groups(lam: np.ndarray, rtol: float = 1e-8) -> list[list[int]]:
    """Groups of indices of eigenvalues equal within rtol·|λ_i|, linked pairwise.

    Parameters
    ----------
    lam : numpy.ndarray
        Eigenvalues, shape (n,).
    rtol : float
        Relative tolerance.

    Returns
    -------
    list of list of int
        Every index in exactly one group, groups in order of their first index.
    """
    groups: list[list[int]] = []
    for j in range(lam.size):
        for g in groups:
            if any(abs(lam[j] - lam[i]) <= rtol * abs(lam[i]) for i in g):
                g.append(j)
                break
        else:
            groups.append([j])
    return groups
