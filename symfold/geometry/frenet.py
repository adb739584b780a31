"""Space curves from curvature and torsion: integration of the Frenet–Serret equations (eq:frenet).

Shared by the fold builder (a crease given as κ(s), τ(s)), the buckling and bistrip solvers
(reconstructing the crease from the solved κ, τ, and initial guesses) and the path tracer. Methods:

* ``exponential``: fixed substeps, each an exact rotation of the frame for κ, τ frozen at the
  substep's midpoint (second order, exact for helices, vectorised);
* ``extrapolated``: the exponential method on 1, 2 and 4 substeps per interval combined by Richardson
  extrapolation (the method is symmetric, so its error expands in even powers of the step: sixth
  order), the substeps doubled until the difference of the last two extrapolations is below the
  tolerance; vectorised and without SciPy (so ``symfold fold`` does not import it);
* ``adaptive``: SciPy's DOP853 to a tolerance (for callables that accept only scalars);
* ``auto`` (the default): ``extrapolated`` when κ and τ can be evaluated on arrays, else ``adaptive``.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from symfold.errors import GeometryError


@dataclass(frozen=True)
class FrenetCurve:
    """A space curve sampled at arclength stations ``s`` with its Frenet frame (rows are vectors)."""

    s: np.ndarray
    position: np.ndarray  # (n, 3)
    tangent: np.ndarray  # (n, 3)
    normal: np.ndarray  # (n, 3)
    binormal: np.ndarray  # (n, 3)
    curvature: np.ndarray  # (n,)
    torsion: np.ndarray  # (n,)


def _as_function(s, values, name):
    if callable(values):
        return values
    values = np.asarray(values, dtype=float)
    if values.shape != s.shape:
        raise GeometryError(f"{name} has {values.size} samples but there are {s.size} stations", field=name)
    if not np.all(np.isfinite(values)):
        bad = int(np.flatnonzero(~np.isfinite(values))[0])
        raise GeometryError(f"{name} is not finite", station=float(s[bad]), field=name)
    from scipy.interpolate import CubicSpline  # imported when needed: 0.5 s

    return CubicSpline(s, values)


METHODS = ("auto", "extrapolated", "adaptive", "exponential")


def _vectorised(function, s) -> bool:
    """Whether a callable evaluates element-wise on an array of stations."""
    try:
        with np.errstate(all="ignore"):
            values = np.asarray(function(s[:3]), dtype=float)
    except (TypeError, ValueError):
        return False
    return values.shape == (3,)


def integrate_frenet(s, curvature, torsion, position0=(0.0, 0.0, 0.0), frame0=None, rtol=1e-11, atol=1e-12,
                     method: str = "auto", substeps: int = 4) -> FrenetCurve:
    """Integrate r' = t, t' = κ n, n' = −κ t + τ b, b' = −τ n (eq:frenet) over stations ``s``.

    ``curvature`` and ``torsion`` are callables of s or samples at ``s`` (interpolated by a cubic
    spline). ``frame0`` is the 3×3 matrix whose rows are t, n, b at s[0] (default: the identity).
    ``method``: see the module's docstring; ``rtol``, ``atol`` are the tolerances of "extrapolated" and
    "adaptive" (positions relative to the length of the curve), ``substeps`` those of "exponential".
    """
    s = np.asarray(s, dtype=float)
    if s.ndim != 1 or s.size < 2 or not np.all(np.diff(s) > 0):
        raise GeometryError("arclength stations must be an increasing sequence of at least two values", field="s")
    kappa = _as_function(s, curvature, "curvature")
    tau = _as_function(s, torsion, "torsion")
    frame0 = np.eye(3) if frame0 is None else np.asarray(frame0, dtype=float)
    if frame0.shape != (3, 3) or not np.allclose(frame0 @ frame0.T, np.eye(3), atol=1e-9):
        raise GeometryError("frame0 must be a 3x3 orthonormal matrix (rows t, n, b)", field="frame0")

    if method not in METHODS:
        raise GeometryError(f"method must be one of {', '.join(METHODS)}, got {method!r}", field="method")
    if method == "auto":
        method = "extrapolated" if _vectorised(kappa, s) and _vectorised(tau, s) else "adaptive"
    if method == "exponential":
        return _exponential(s, kappa, tau, np.asarray(position0, dtype=float), frame0, int(substeps))
    if method == "extrapolated":
        return _extrapolated(s, kappa, tau, np.asarray(position0, dtype=float), frame0, rtol, atol)

    def rhs(si, y):
        t, n, b = y[3:6], y[6:9], y[9:12]
        k, w = float(kappa(si)), float(tau(si))
        return np.concatenate([t, k * n, -k * t + w * b, -w * n])

    from scipy.integrate import solve_ivp

    y0 = np.concatenate([np.asarray(position0, dtype=float), frame0.ravel()])
    sol = solve_ivp(rhs, (s[0], s[-1]), y0, t_eval=s, method="DOP853", rtol=rtol, atol=atol)
    if not sol.success:
        raise GeometryError(f"Frenet–Serret integration failed: {sol.message}")
    y = sol.y.T
    return FrenetCurve(
        s=s,
        position=y[:, 0:3],
        tangent=y[:, 3:6],
        normal=y[:, 6:9],
        binormal=y[:, 9:12],
        curvature=np.array([float(kappa(si)) for si in s]),
        torsion=np.array([float(tau(si)) for si in s]),
    )


def _stacked_product(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """a_k b_k for stacks (n, 3, 3): each entry a_i0 b_0l + a_i1 b_1l + a_i2 b_2l summed left to right, as
    ``np.einsum("kij,kjl->kil", a, b)`` sums them (the same values), without einsum's generic loop."""
    return ((a[:, :, 0, None] * b[:, None, 0, :] + a[:, :, 1, None] * b[:, None, 1, :])
            + a[:, :, 2, None] * b[:, None, 2, :])


def _cumulative_products(matrices: np.ndarray) -> np.ndarray:
    """P_k = M_k M_(k−1) … M_0 for a stack of 3×3 matrices, by a parallel prefix scan (log2 n batched products).

    The scan runs on the entries as rows (3, 3, n), so that each product is 27 multiplications of contiguous
    arrays, every entry summed left to right as a stacked product (:func:`_stacked_product`) sums it."""
    out = np.ascontiguousarray(matrices.transpose(1, 2, 0))
    shift, n = 1, out.shape[2]
    product = np.empty_like(out)
    while shift < n:
        a, b, into = out[:, :, shift:], out[:, :, :-shift], product[:, :, : n - shift]
        for i in range(3):
            for col in range(3):
                np.add(a[i, 0] * b[0, col] + a[i, 1] * b[1, col], a[i, 2] * b[2, col], out=into[i, col])
        out[:, :, shift:] = into
        shift *= 2
    return np.ascontiguousarray(out.transpose(2, 0, 1))


def _exponential(s, kappa, tau, position0, frame0, substeps) -> FrenetCurve:
    """Frenet–Serret by exact rotations: on each substep of width h the frame F (rows t, n, b) obeys F' = A F
    with A = [[0, κ, 0], [−κ, 0, τ], [0, −τ, 0]] frozen at the midpoint, so F(s + h) = exp(hA) F(s) and
    r(s + h) = r(s) + e1ᵀ (∫0^h exp(σA) dσ) F(s), both in closed form (Rodrigues)."""
    if substeps < 1:
        raise GeometryError(f"substeps must be at least 1, got {substeps}", field="substeps")
    fraction = (np.arange(substeps) + 0.5) / substeps
    h = np.repeat(np.diff(s) / substeps, substeps)
    middle = (s[:-1, None] + np.diff(s)[:, None] * fraction[None, :]).ravel()
    k = np.asarray(kappa(middle), dtype=float).reshape(-1)
    w = np.asarray(tau(middle), dtype=float).reshape(-1)
    if not (np.all(np.isfinite(k)) and np.all(np.isfinite(w))):
        bad = int(np.flatnonzero(~(np.isfinite(k) & np.isfinite(w)))[0])
        raise GeometryError("curvature or torsion is not finite", station=float(middle[bad]), field="curvature")
    A = np.zeros((k.size, 3, 3))
    A[:, 0, 1], A[:, 1, 0], A[:, 1, 2], A[:, 2, 1] = k, -k, w, -w
    theta = np.sqrt(k * k + w * w)  # |A| as a rotation rate
    x = h * theta
    small = x < 1e-4
    safe = np.where(small, 1.0, theta)
    # exp(hA) = I + sin(x)/θ A + (1 − cos x)/θ² A², ∫0^h exp(σA) dσ = h I + (1 − cos x)/θ² A + (x − sin x)/θ³ A²
    a1 = np.where(small, h * (1 - x * x / 6), np.sin(x) / safe)
    a2 = np.where(small, h * h * (0.5 - x * x / 24), (1 - np.cos(x)) / safe**2)
    b2 = np.where(small, h**3 * (1 / 6 - x * x / 120), (x - np.sin(x)) / safe**3)
    A2 = _stacked_product(A, A)
    eye = np.eye(3)[None]
    step = eye + a1[:, None, None] * A + a2[:, None, None] * A2
    integral = h[:, None, None] * eye + a2[:, None, None] * A + b2[:, None, None] * A2
    products = _cumulative_products(step)  # F_(j+1) = products[j] F_0
    before = np.concatenate([eye, products[:-1]])  # F_j = before[j] F_0
    first = integral[:, 0, :]  # e1ᵀ G_j F_j, summed left to right as np.einsum("kj,kjl->kl") sums it
    advance = ((first[:, 0, None] * before[:, 0] + first[:, 1, None] * before[:, 1]) + first[:, 2, None] * before[:, 2]
               ) @ frame0
    positions = position0[None, :] + np.concatenate([np.zeros((1, 3)), np.cumsum(advance, axis=0)])
    frames = np.concatenate([eye, products]) @ frame0
    pick = np.arange(0, k.size + 1, substeps)
    frames, positions = frames[pick], positions[pick]
    return FrenetCurve(s=s, position=positions, tangent=frames[:, 0], normal=frames[:, 1], binormal=frames[:, 2],
                       curvature=np.asarray(kappa(s), dtype=float).reshape(-1),
                       torsion=np.asarray(tau(s), dtype=float).reshape(-1))


_FIELDS = ("position", "tangent", "normal", "binormal")


def _extrapolated(s, kappa, tau, position0, frame0, rtol, atol, max_substeps=256) -> FrenetCurve:
    """Richardson extrapolation of :func:`_exponential` on 1, 2, 4 (then 2, 4, 8, …) substeps per interval."""
    scale = max(float(s[-1] - s[0]), float(np.max(np.abs(position0))), 1e-300)
    runs = [_exponential(s, kappa, tau, position0, frame0, n) for n in (1, 2)]
    substeps, previous = 2, None
    while True:
        substeps *= 2
        runs.append(_exponential(s, kappa, tau, position0, frame0, substeps))
        a, b, c = runs[-3:]
        fourth = {f: (4 * getattr(c, f) - getattr(b, f)) / 3 for f in _FIELDS}  # h² eliminated
        sixth = {f: (16 * fourth[f] - (4 * getattr(b, f) - getattr(a, f)) / 3) / 15 for f in _FIELDS}  # and h⁴
        error = max(float(np.max(np.abs(sixth["position"] - fourth["position"]))) / scale,
                    max(float(np.max(np.abs(sixth[f] - fourth[f]))) for f in _FIELDS[1:]))
        if error <= max(rtol, atol) or substeps >= max_substeps or (previous is not None and error >= previous):
            break
        previous = error
    if not np.all(np.isfinite(sixth["position"])):
        raise GeometryError("Frenet–Serret integration produced non-finite values", field="curvature")
    return FrenetCurve(s=s, curvature=c.curvature, torsion=c.torsion, **sixth)
