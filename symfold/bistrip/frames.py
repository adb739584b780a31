"""The fixed-frame kinematics' layout and the frame guess along a crease (below the model, the ends and the guess).

The frame (D1, D2, D3) = (n, b, t) and the position r of the crease in the fixed frame are 12 states
(``generated.bistrip_ends``, ``FRAME_NAMES``); pinned and clamped ends carry them as unknowns
(``symfold.bistrip.ends``), and a solution of the paper's ends rebuilds them by Frenet–Serret integration.
"""
from __future__ import annotations

import numpy as np

from symfold.generated import bistrip_ends as generated_ends
from symfold.geometry.frenet import integrate_frenet

FRAME_NAMES = generated_ends.ELEMENTS["frame"]
FRAME_SIZE = len(FRAME_NAMES)
_FRAME = {name: k for k, name in enumerate(FRAME_NAMES)}
NORMAL = [_FRAME[f"normal_{a}"] for a in "xyz"]
BINORMAL = [_FRAME[f"binormal_{a}"] for a in "xyz"]
TANGENT = [_FRAME[f"tangent_{a}"] for a in "xyz"]
POSITION = [_FRAME[f"position_{a}"] for a in "xyz"]


def frame_guess(stations, curvature, torsion) -> np.ndarray:
    """(12, m) frame and position along a guessed κ(s), τ(s) (exponential Frenet integrator)."""
    order = np.argsort(stations)
    s = np.asarray(stations, dtype=float)[order]
    unique, index = np.unique(s, return_inverse=True)
    if unique.size < 2:
        unique = np.array([0.0, 1.0])
    curve = integrate_frenet(unique, np.interp(unique, s, np.asarray(curvature)[order]),
                             np.interp(unique, s, np.asarray(torsion)[order]), method="exponential", substeps=8)
    out = np.zeros((FRAME_SIZE, s.size))
    out[NORMAL], out[BINORMAL] = curve.normal[index].T, curve.binormal[index].T
    out[TANGENT], out[POSITION] = curve.tangent[index].T, curve.position[index].T
    result = np.empty_like(out)
    result[:, order] = out
    return result


def frenet_components(vector_fixed, frame) -> np.ndarray:
    """Components (on D1, D2, D3) of fixed vectors (3, m) for frames (12, m)."""
    return np.vstack([np.sum(frame[rows] * vector_fixed, axis=0) for rows in (NORMAL, BINORMAL, TANGENT)])
