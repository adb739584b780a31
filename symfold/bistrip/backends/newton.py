"""Damped Newton on the square bistrip collocation system (``method="newton"``, the polish after IPOPT and fatrop)."""
from __future__ import annotations

import numpy as np
from scipy.sparse import csc_matrix
from scipy.sparse.linalg import splu

from symfold.bistrip.equations import CollocationSystem
from symfold.numerics.deflation import fraction_to_boundary


def damped_newton(system: CollocationSystem, w0, p, lower, tol=1e-10, max_iterations=60, min_iterations=0):
    """Newton's method on g(w) = 0 with a backtracking line search on |g| that keeps w ≥ lower.

    Returns (w, iterations, status); status "Solve_Succeeded" when max|g| ≤ tol.
    """
    n = w0.size

    def residual(w):
        return np.asarray(system.residual(w, p)).ravel()

    w = np.array(w0, dtype=float)
    g = residual(w)
    norm = float(np.linalg.norm(g))
    for iteration in range(max_iterations + 1):
        if not np.isfinite(norm):
            return w, iteration, "Invalid_Number_Detected"
        if np.max(np.abs(g)) <= tol and iteration >= min_iterations:
            return w, iteration, "Solve_Succeeded"
        if iteration == max_iterations:
            break
        nonzeros = system.jacobian(w, p)
        matrix = csc_matrix((nonzeros, system.jacobian_indices, system.jacobian_pointers), shape=(n, n))
        try:
            with np.errstate(all="ignore"):
                # natural column order: the collocation Jacobian is nearly block-banded (little fill-in)
                step = splu(matrix, permc_spec="NATURAL").solve(-g)
        except RuntimeError:
            return w, iteration, "Singular_Jacobian"
        if not np.all(np.isfinite(step)):
            return w, iteration, "Singular_Jacobian"
        # the largest step keeping the bounded states (κ) inside κ ≥ lower (fraction to the boundary)
        t = fraction_to_boundary(w, step, lower)
        while t > 1e-6:
            trial = w + t * step
            trial_g = residual(trial)
            trial_norm = float(np.linalg.norm(trial_g))
            if np.isfinite(trial_norm) and trial_norm <= (1.0 - 1e-4 * t) * norm:
                break
            t *= 0.5
        else:
            return w, iteration, "Line_Search_Failed"
        w, g, norm = trial, trial_g, trial_norm
    return w, max_iterations, "Maximum_Iterations_Exceeded"
