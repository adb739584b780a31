"""Which buckling mode a shell mode is: the two strips' displacements equal, mirrored, or neither (Sec. 2.4).

Overlaid mode: D_R = D_L, so the two coincident strips move together, u_B = u_A at every pair of
coincident nodes. Symmetric mode: D_R − r = (I − 2b⊗b)(D_L − r) with b the normal of the sheet's
plane (z), so strip B is strip A's mirror image, u_B = M u_A with M = diag(1, 1, −1). A mode is
given the kind whose relative residual is below ``tolerance``, else ``other``; a mode that passes
both tests has no out-of-plane motion (an in-plane mode of the arch) and is ``other`` too.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from symfold.results import Result

KINDS = ("overlaid", "symmetric", "other")
MIRROR = np.diag([1.0, 1.0, -1.0])
DEFAULT_TOLERANCE = 1e-2


@dataclass(frozen=True)
class Classification(Result):
    kind: str
    overlaid_residual: float  # |u_B − u_A| / (|u_A| + |u_B|)
    symmetric_residual: float  # |u_B − M u_A| / (|u_A| + |u_B|)

def classify(u_a, u_b, tolerance: float = DEFAULT_TOLERANCE) -> Classification:
    """Classify a mode from the displacements (n × 3) of strip A's nodes and of their partners in B."""
    u_a = np.asarray(u_a, dtype=float).reshape(-1, 3)
    u_b = np.asarray(u_b, dtype=float).reshape(-1, 3)
    if u_a.shape != u_b.shape:
        raise ValueError(f"strip displacements differ in shape: {u_a.shape} and {u_b.shape}")
    scale = np.linalg.norm(u_a) + np.linalg.norm(u_b)
    if not np.isfinite(scale) or scale == 0.0:
        return Classification("other", float("nan"), float("nan"))
    overlaid = float(np.linalg.norm(u_b - u_a) / scale)
    symmetric = float(np.linalg.norm(u_b - u_a @ MIRROR) / scale)
    if overlaid < tolerance and symmetric < tolerance:
        kind = "other"
    elif overlaid < tolerance:
        kind = "overlaid"
    elif symmetric < tolerance:
        kind = "symmetric"
    else:
        kind = "other"
    return Classification(kind, overlaid, symmetric)
