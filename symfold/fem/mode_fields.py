"""How far a shell buckling mode of the flat-folded origami is from developable (docs/buckling.md).

The strips lie flat in z = 0, so a linear buckling mode is the out-of-plane field w(x, y) of strip A
(and its in-plane part, which stretches the sheet at first order). Its curvatures are the Hessian of w:
developable at second order means det ∇∇w = 0, one principal curvature κ1 and a zero κ2 along the
rulings. The finite-width model (derivations/finite_width.py) assumes exactly that; these fields
measure it on the shell: the share of ∫κ2² in ∫(κ1² + κ2²) (0 for a developable mode), where it sits
along the crease, the rulings' cot β at the crease and the crease's normal curvature profile.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from symfold.errors import SpecError
from symfold.generated import finite_width as generated_finite_width
from symfold.results import Result

STENCIL = 5  # nodes of each one-dimensional derivative (exact for quartics)
END_FRACTION = 0.1  # each end band is this fraction of the arc length


def derivatives(values: np.ndarray, step: float, axis: int) -> tuple:
    """(first, second) derivatives along ``axis`` of a lattice of values, from a quartic through the
    STENCIL nearest lattice points (one-sided at the edges)."""
    values = np.moveaxis(np.asarray(values, dtype=float), axis, 0)
    count = values.shape[0]
    first, second = np.zeros_like(values), np.zeros_like(values)
    for k in range(count):
        lo = min(max(k - STENCIL // 2, 0), count - STENCIL)
        x = (np.arange(lo, lo + STENCIL) - k) * step
        inverse = np.linalg.inv(np.vander(x, STENCIL, increasing=True))  # coefficients of 1, x, x², ...
        coefficients = np.tensordot(inverse, values[lo:lo + STENCIL], axes=1)
        first[k], second[k] = coefficients[1], 2.0 * coefficients[2]
    return np.moveaxis(first, 0, axis), np.moveaxis(second, 0, axis)


def polar_hessian(w: np.ndarray, radii: np.ndarray, angles: np.ndarray) -> np.ndarray:
    """(i, j, 2, 2) Hessian of w on a polar lattice w[i, j] = w(radii[i], angles[j]) in the orthonormal
    (e_r, e_φ) frame: w_rr, w_rφ/r − w_φ/r², w_r/r + w_φφ/r²."""
    w_r, w_rr = derivatives(w, radii[1] - radii[0], 0)
    w_phi, w_phiphi = derivatives(w, angles[1] - angles[0], 1)
    w_rphi = derivatives(w_r, angles[1] - angles[0], 1)[0]
    r = radii[:, None]
    mixed = w_rphi / r - w_phi / r**2
    return np.stack([np.stack([w_rr, mixed], -1), np.stack([mixed, w_r / r + w_phiphi / r**2], -1)], -2)


@dataclass(frozen=True)
class ModeFields(Result):
    """Curvature fields of one shell mode on strip A's element-corner lattice (units κg = 1/R)."""

    kind: str
    width: float  # ω κg
    load_coefficient: float
    in_plane_share: float  # Σ|u_xy|² / Σ|u|² over strip A's nodes: first-order stretching of the mode
    non_developable_share: float  # ∫κ2² / ∫(κ1² + κ2²), |κ2| ≤ |κ1|: 0 for a developable mode
    end_share: float  # part of ∫κ2² within END_FRACTION of the arc length of either end
    end_area_share: float  # part of the area there (what end_share would be if κ2² were uniform)
    end_non_developable_share: float  # ∫κ2² / ∫(κ1² + κ2²) within the end bands only
    s: np.ndarray  # crease stations (arc length from the first end)
    normal_curvature: np.ndarray  # κn(s) = T·∇∇w·T on the crease, max |κn| = 1
    cot_beta: np.ndarray  # rulings (κ2's direction) at the crease: cot of their angle to the tangent
    width_factor: np.ndarray  # ∫₀^ω |∇∇w|² (r/R) dv / (ω |∇∇w|²(crease)) per station: the model's −log(1−a)/a
    far_edge_ratio: np.ndarray  # |∇∇w| at the far edge over |∇∇w| at the crease: the model's 1/(1 − a)


def mode_fields(xyz, u_a, kind: str, load_coefficient: float, radius: float, arc_angle_deg: float, width: float,
                mesh: tuple) -> ModeFields:
    """The fields of one mode from strip A's nodes ``xyz`` (n, 3) and displacements ``u_a`` (n, 3)."""
    xyz, u = np.asarray(xyz, dtype=float)[: len(u_a)], np.asarray(u_a, dtype=float)
    across, along = mesh
    theta = math.radians(arc_angle_deg)
    r = np.hypot(xyz[:, 0], xyz[:, 1])
    phi = np.arctan2(xyz[:, 0], xyz[:, 1])  # 0 at the apex (0, R), increasing towards the second end
    i = (r - (radius - width)) / (width / across)
    j = (phi + theta / 2) / (theta / along)
    corner = (np.abs(i - np.round(i)) < 1e-6) & (np.abs(j - np.round(j)) < 1e-6)
    w = np.full((across + 1, along + 1), np.nan)
    w[np.round(i[corner]).astype(int), np.round(j[corner]).astype(int)] = u[corner, 2]
    if np.isnan(w).any():
        raise SpecError("mesh", f"{across},{along} does not match the nodes: expected the structured annular "
                                "strip of symfold.fem.mesh")
    radii = np.linspace(radius - width, radius, across + 1)
    angles = np.linspace(-theta / 2, theta / 2, along + 1)
    hess = polar_hessian(w, radii, angles)
    values, vectors = np.linalg.eigh(hess)
    order = np.argsort(np.abs(values), axis=-1)
    k2 = np.take_along_axis(values, order[..., :1], axis=-1)[..., 0]
    k1 = np.take_along_axis(values, order[..., 1:], axis=-1)[..., 0]
    ruling = np.take_along_axis(vectors, order[..., None, :1], axis=-1)[..., 0]  # (e_r, e_φ) components
    area = np.repeat(radii[:, None], along + 1, axis=1)  # r dr dφ on an even lattice
    s = radius * (angles + theta / 2)
    ends = np.broadcast_to((s < END_FRACTION * radius * theta) | (s > (1 - END_FRACTION) * radius * theta),
                           area.shape)
    squared = k1**2 + k2**2
    weights = np.full(across + 1, 1.0)
    if across % 2:
        weights[[0, -1]] = 0.5  # trapezoid across the width
    else:
        weights[1:-1] = np.where(np.arange(1, across) % 2, 4.0, 2.0) / 3.0  # Simpson
        weights[[0, -1]] = 1.0 / 3.0
    width_factor = (weights[:, None] * squared * area / radius).sum(0) * (width / across) / (width * squared[-1])
    ruling_crease = ruling[-1]
    with np.errstate(divide="ignore", invalid="ignore"):
        cot = np.where(np.abs(ruling_crease[:, 0]) > 1e-12, -ruling_crease[:, 1] / ruling_crease[:, 0], np.inf)
    kn = hess[-1, :, 1, 1]
    return ModeFields(kind=kind, width=width / radius, load_coefficient=float(load_coefficient),
                      in_plane_share=float(np.sum(u[:, :2] ** 2) / np.sum(u**2)),
                      non_developable_share=float(np.sum(area * k2**2) / np.sum(area * squared)),
                      end_share=float(np.sum((area * k2**2)[ends]) / np.sum(area * k2**2)),
                      end_area_share=float(np.sum(area[ends]) / np.sum(area)),
                      end_non_developable_share=float(np.sum((area * k2**2)[ends]) / np.sum((area * squared)[ends])),
                      s=s, normal_curvature=kn / np.max(np.abs(kn)), cot_beta=cot, width_factor=width_factor,
                      far_edge_ratio=np.sqrt(squared[0] / squared[-1]))


@dataclass(frozen=True)
class FieldsAgainstModel(Result):
    """A shell mode's fields beside the finite-width model's (`symfold buckle --width`) at the same stations."""

    model_width_factor: np.ndarray  # −log(1 − a)/a, a the model's crossing ratio (eq:threshold)
    model_normal_curvature: np.ndarray  # the model's κn(s), max |κn| = 1, sign of the shell's
    model_cot_beta: np.ndarray
    end_layer: float  # arc length from an end to the first station where the shell's width factor is 95 % of the
    # model's
    energy_ratio: float  # Σ κn² F_model / Σ κn² F_shell on the shell's κn: the model's width law against the shell's
    energy_ratio_end_part: float  # part of that excess from the END_FRACTION bands


def against_model(fields: ModeFields, model) -> FieldsAgainstModel:
    """``fields`` beside ``model`` (a BucklingResult of the same mode, width and arc, units κg = 1).

    t' is the model's t differentiated by finite differences over its stations."""
    s = fields.s
    t = np.interp(s, model.s, model.generator_cot_beta)
    t_prime = np.interp(s, model.s, np.gradient(model.generator_cot_beta, model.s))
    a = np.array(generated_finite_width.finite_width_admissibility()(t, t_prime, 1.0, fields.width)[1]).ravel()
    factor = -np.log1p(-a) / a
    kn = np.interp(s, model.s, model.normal_curvature)
    kn = kn / np.max(np.abs(kn))
    kn = kn * np.sign(np.dot(kn, fields.normal_curvature))
    half = s <= 0.5 * s[-1]
    end_layer = float(s[half][np.argmax(fields.width_factor[half] >= 0.95 * factor[half])])
    squared = fields.normal_curvature**2
    excess = squared * (factor - fields.width_factor)
    ends = (s < END_FRACTION * s[-1]) | (s > (1 - END_FRACTION) * s[-1])
    return FieldsAgainstModel(model_width_factor=factor, model_normal_curvature=kn, model_cot_beta=t,
                              end_layer=end_layer,
                              energy_ratio=float(np.sum(squared * factor) / np.sum(squared * fields.width_factor)),
                              energy_ratio_end_part=float(excess[ends].sum() / excess.sum()))
