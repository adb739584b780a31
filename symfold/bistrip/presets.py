"""The six modes of Fig. 6: the paper's forces and end conditions; the rest are documented choices.

Nothing is solved at import: a preset's initial guess holds its curvature relative to the
unloaded uniform state (``InitialGuess.curvature_factor``), computed when the guess is used.
"""
from __future__ import annotations

import dataclasses
from dataclasses import dataclass

import numpy as np

from symfold import validate
from symfold.bistrip.guess import InitialGuess, uniform_state_curvature
from symfold.bistrip.model import BistripParameters, BistripResult
from symfold.bistrip.solve import LEGACY_KEYWORDS, solve_bistrip
from symfold.errors import SpecError
from symfold.numerics import strategy
from symfold.numerics.strategy import Collocation, SolverOptions


# --------------------------------------------------------------------------------------------
# the six modes of Fig. 6: the paper's forces and end conditions; the rest are documented choices
# --------------------------------------------------------------------------------------------
@dataclass(frozen=True)
class ModePreset:
    """One mode of Fig. 6: the paper's N0 and end condition, and the (undocumented in the paper) rest."""

    number: int
    applied_force: tuple  # N0 in the crease frame
    torsion_ends: str
    paper_feature: str
    parameters: BistripParameters
    guess: InitialGuess
    nodes: int = 40
    degree: int = 5
    grading: float = 0.0  # Mesh.grading: mesh points clustered towards the free ends' layers


def mode_features(result: BistripResult) -> dict:
    """The qualitative features Fig. 6 names: torsion sign, S-shape, intersection, size of the deformation."""
    kappa, tau = result.curvature, result.torsion
    reference = uniform_state_curvature(result.parameters)
    scale = max(abs(reference), 1e-12)
    return {
        "torsion_min": float(tau.min()), "torsion_max": float(tau.max()),
        "max_abs_torsion_over_curvature": float(np.max(np.abs(tau)) / scale),
        # within the solution's own accuracy (field_error, else round-off) τ counts as zero
        "torsion_changes_sign": bool(result.report.get("torsion_changes_sign",
                                                       tau.min() < -1e-6 * scale and tau.max() > 1e-6 * scale)),
        "torsion_free": bool(result.report.get("torsion_free", np.max(np.abs(tau)) < 1e-6 * scale)),
        "projected_inflections": int(result.report["projected_inflections"]),
        "s_shaped": bool(result.report["projected_inflections"] == 1),  # an S: exactly one inflection
        "surfaces_intersect": bool(result.surfaces_intersect),
        "max_relative_curvature_change": float(np.max(np.abs(kappa - reference)) / scale),
        "small_deformation": bool(np.max(np.abs(kappa - reference)) / scale < 0.1),
    }


#: The features of Fig. 6's text, per mode, as predicates on mode_features().
PAPER_FEATURES = {
    1: ("small deformation, non-zero torsion", lambda f: f["small_deformation"] and not f["torsion_free"]),
    2: ("small deformation, zero torsion", lambda f: f["small_deformation"] and f["torsion_free"]),
    3: ("tau_a = tau_b, S-shaped", lambda f: f["s_shaped"]),
    4: ("tau_a = tau_b, S-shaped", lambda f: f["s_shaped"]),
    5: ("torsion-free, surfaces intersect", lambda f: f["torsion_free"] and f["surfaces_intersect"]),
    6: ("tau_a = -tau_b, torsion changes sign", lambda f: f["torsion_changes_sign"]),
}


def feature_check(number: int, features: dict) -> bool:
    """Whether the solved mode shows the feature the paper names for it."""
    return bool(PAPER_FEATURES[number][1](features))


BASE = BistripParameters()


#: Slightly unequal geodesic curvatures (a non-Euclidean pair): no planar solution, so torsion appears.
ASYMMETRIC = dataclasses.replace(BASE, geodesic_curvatures=(0.3, -0.27), length=8.26)


#: A longer crease (about 2.1 half-turns of the unloaded crease): the ring closes over itself under load.
LONG = dataclasses.replace(BASE, length=16.6)


#: Collocation meshes (degree 5, order 10 at the mesh points) chosen by the convergence study in
#: docs/bistrip.md: each mode's κ, τ within about 1e-9 of a 4x finer mesh at the mesh points and
#: 1e-7 between them. The modes vary fastest near the free ends: meshes graded towards both ends
#: (grading 0.5-0.7) reach that with half the intervals a uniform mesh needs for modes 4 and 5.
#: Modes 3 and 4 (S-shapes) need a softer crease spring with a positive rest angle: found by a scan
#: over length, κg, K, θ0 and initial guesses (docs/bistrip.md). With K = 1, θ0 = −π/2 every
#: mesh-converged solution found was C-shaped or coiled; continuation from these sets towards those
#: values loses the single inflection.
S_SHAPE_MODE3 = dataclasses.replace(BASE, length=8.733431266, geodesic_curvatures=(0.3109943908, -0.2743455588),
                                    crease_stiffness=0.4811352373, crease_rest_angle=0.7285256409)


S_SHAPE_MODE4 = dataclasses.replace(BASE, length=9.248093331, geodesic_curvatures=(0.2870903931, -0.2511442750),
                                    crease_stiffness=0.3210210157, crease_rest_angle=2.865976522)


MODES = {
    1: ModePreset(1, (-0.05, 0.0, 0.0), "same", PAPER_FEATURES[1][0], ASYMMETRIC, InitialGuess(), nodes=12,
                  grading=0.5),
    2: ModePreset(2, (-0.08, 0.0, 0.0), "same", PAPER_FEATURES[2][0], BASE, InitialGuess(), nodes=12, grading=0.5),
    3: ModePreset(3, (0.1, 0.01, 0.0), "same", PAPER_FEATURES[3][0], S_SHAPE_MODE3,
                  InitialGuess(curvature_factor=1.0224658398,
                               curvature_amplitude=-0.1319414959, torsion=0.2053533200), nodes=24, grading=0.5),
    4: ModePreset(4, (-0.12, -0.01, -0.02), "same", PAPER_FEATURES[4][0], S_SHAPE_MODE4,
                  InitialGuess(curvature_factor=0.9, curvature_amplitude=-0.15,
                               torsion=-0.2, torsion_amplitude=-0.3), nodes=24, grading=0.5),
    5: ModePreset(5, (0.08, 0.0, 0.0), "same", PAPER_FEATURES[5][0], LONG, InitialGuess(), nodes=40, grading=0.7),
    6: ModePreset(6, (0.23, 0.0, 0.02), "opposite", PAPER_FEATURES[6][0], ASYMMETRIC,
                  InitialGuess(torsion_amplitude=0.05), nodes=40, grading=0.7),
}


#: Modes whose feature these presets do not reproduce, with the reason (reported, tested as xfail).
NOT_REPRODUCED: dict = {}



def solve_mode(number: int, *, collocation: Collocation | None = None, solver: SolverOptions | None = None,
               **options) -> BistripResult:
    """Solve the preset of Fig. 6's mode ``number`` (1–6) on its mesh; the fields ``collocation`` sets override
    the preset's (intervals, degree, grading), ``solver`` and ``options`` are ``solve_bistrip``'s. The old loose
    keywords (``nodes``, ``degree``, ``grading``, ``method``, ``tol``, ``field_error``, …) still work for one
    release (DeprecationWarning naming the new spelling)."""
    if number not in MODES:
        raise SpecError("mode", f"must be one of {sorted(MODES)}, got {number!r}")
    preset = MODES[number]
    legacy = {name: options.pop(name) for name in list(options) if name in LEGACY_KEYWORDS}
    collocation, solver = strategy.from_keywords("solve_mode", collocation, solver, legacy, LEGACY_KEYWORDS)
    unset = Collocation()
    mesh = {name: getattr(collocation, name) for name in ("intervals", "degree", "scheme", "grading")
            if getattr(collocation, name) != getattr(unset, name)}
    collocation = Collocation(intervals=preset.nodes, degree=preset.degree, grading=preset.grading).replace(**mesh)
    arguments = {"initial_guess": preset.guess, "collocation": collocation, "solver": solver, **options}
    return solve_bistrip(preset.applied_force, preset.torsion_ends, preset.parameters, **arguments)


def configure(mode=None, applied_force=None, torsion_ends=None, parameter_changes=None, guess_changes=None,
              mesh_changes=None, ends: str = "paper"):
    """(applied force, torsion ends, parameters, solve options) from a preset (``mode``) and explicit overrides.

    Without a preset: the default parameters and uniform guess, the mesh chosen for the tolerance
    (``nodes`` and ``grading`` None: doubled from ``accuracy.START_INTERVALS``, graded
    ``accuracy.DEFAULT_GRADING``). A preset's mesh is part of its definition: it is solved on it and its
    accuracy is checked against the tolerance (all six meet the default). ``parameter_changes`` may give "stiffness"
    as (EI, GJ) or (EI1, EI2, GJ1, GJ2); entries that are None are not changes.
    """
    if mode is not None:
        if mode not in MODES:
            raise SpecError("mode", f"must be one of {sorted(MODES)}, got {mode!r}")
        preset = MODES[mode]
        force_value = preset.applied_force if ends == "paper" else None
        torsion, parameters = preset.torsion_ends, preset.parameters
        options = {"initial_guess": preset.guess, "nodes": preset.nodes, "degree": preset.degree,
                   "grading": preset.grading}
    else:
        if applied_force is None and ends == "paper":
            raise SpecError("force", "give --mode N or --force N1,N2,N3 (or --ends pinned/clamped with --load or "
                                     "--shortening)")
        force_value, torsion, parameters = None, "same", BistripParameters()
        options = {"initial_guess": InitialGuess(), "nodes": None, "degree": 5, "grading": None}
    if applied_force is not None:
        force_value = applied_force
    if torsion_ends is not None:
        torsion = torsion_ends
    changes = {k: v for k, v in (parameter_changes or {}).items() if v is not None}
    stiffness = changes.pop("stiffness", None)
    if stiffness is not None:
        values = tuple(stiffness)
        if len(values) == 2:
            values = (values[0], values[0], values[1], values[1])
        changes["bending_stiffness"], changes["torsional_stiffness"] = values[:2], values[2:]
    if changes:
        parameters = dataclasses.replace(parameters, **changes)
    guesses = {k: validate.number(v, f"initial_guess.{k}", low=-1e6, high=1e6)
               for k, v in (guess_changes or {}).items() if v is not None}
    if guesses:
        options["initial_guess"] = dataclasses.replace(options["initial_guess"], **guesses)
    options.update({k: v for k, v in (mesh_changes or {}).items() if v is not None})
    return force_value, torsion, parameters, options
