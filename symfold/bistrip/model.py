"""The bistrip model of a curved-crease origami (Section 4, Appendix B, eq:bvp): parameters, state, results.

The crease is one rod made of two anisotropic Kirchhoff rods (the strips) that share its centreline.
Its state x = (κ, κ′, τ, m12, m22, N1, N2, N3) obeys the first-order system derived in
``derivations/bistrip.py`` (emitted as ``generated.bistrip.bistrip_rhs``); this module wraps the
generated functions for numpy and holds the parameter and result types.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from functools import cache

import numpy as np

from symfold.bistrip.frames import frame_guess
from symfold.errors import SpecError
from symfold.generated import bistrip as generated_bistrip
from symfold.results import Result, SolverInfo, internal

#: The state x of eq:bvp, entry by entry as generated/bistrip.py names it; index states through these.
STATE_NAMES = generated_bistrip.ELEMENTS["state"]
_INDEX = {name: k for k, name in enumerate(STATE_NAMES)}
CURVATURE = _INDEX["curvature"]
CURVATURE_DERIVATIVE = _INDEX["curvature_derivative"]
TORSION = _INDEX["torsion"]
MULTIPLIERS = [_INDEX["m12"], _INDEX["m22"]]  # Lagrange multipliers of κ cos αi = κgi (eq:localmoment)
FORCE = [_INDEX["N1"], _INDEX["N2"], _INDEX["N3"]]  # N in the crease frame (D1, D2, D3)


TORSION_ENDS = {"same": 1.0, "opposite": -1.0}


#: the largest ratio between two of the strips' stiffnesses the solvers accept (conditioning of the system)
STIFFNESS_RATIO = 1e6
#: the shortest and longest crease accepted, in units of 1/max|kappa_g| (the strips' own length scale)
LENGTH_RANGE = (1e-3, 1e3)

SUCCESS = ("Solve_Succeeded", "Solved_To_Acceptable_Level", "Feasible_Point_Found")


@dataclass(frozen=True)
class BistripParameters(Result):
    """Geometry and stiffness of the bistrip (Appendix B); the paper leaves all but EI = GJ = 1 open."""

    length: float = 7.9  # about a semicircle of the unloaded crease (κ ≈ 0.398 for these defaults)
    geodesic_curvatures: tuple = (0.3, -0.3)  # κg1, κg2 (frozen, constant along the crease)
    bending_stiffness: tuple = (1.0, 1.0)  # E1 I11, E2 I21
    torsional_stiffness: tuple = (1.0, 1.0)  # G1 J1, G2 J2
    crease_stiffness: float = 1.0  # K of the rotational spring
    crease_rest_angle: float = -1.5707963267948966  # θ0 (rest value of α1 − α2)
    rest_curvatures: tuple = (0.0, 0.0)  # ω10, ω20
    strip_width: float = 1.25  # generator length of the narrow developable strips
    curvature_margin: float = 1e-3  # κ ≥ max|κgi| + margin

    def __post_init__(self):
        def pair(name):
            value = getattr(self, name)
            try:
                value = tuple(float(v) for v in value)
            except TypeError:
                raise SpecError(name, f"must be a pair of numbers, got {value!r}") from None
            if len(value) != 2 or not all(np.isfinite(value)):
                raise SpecError(name, f"must be two finite numbers, got {value!r}")
            object.__setattr__(self, name, value)
            return value

        g = pair("geodesic_curvatures")
        for name in ("bending_stiffness", "torsional_stiffness"):
            if min(pair(name)) <= 0:
                raise SpecError(name, f"stiffnesses must be positive, got {getattr(self, name)}")
        stiffnesses = self.bending_stiffness + self.torsional_stiffness
        if max(stiffnesses) > STIFFNESS_RATIO * min(stiffnesses):
            raise SpecError("bending_stiffness",
                            f"the four stiffnesses (EI1, EI2, GJ1, GJ2) = {stiffnesses} must lie within a factor "
                            f"{STIFFNESS_RATIO:g} of each other: beyond it the collocation system is singular to "
                            "working precision")
        pair("rest_curvatures")
        for name in ("length", "strip_width", "curvature_margin"):
            value = float(getattr(self, name))
            if not (np.isfinite(value) and value > 0):
                raise SpecError(name, f"must be positive and finite, got {getattr(self, name)!r}")
            object.__setattr__(self, name, value)
        for name in ("crease_stiffness", "crease_rest_angle"):
            value = float(getattr(self, name))
            if not np.isfinite(value):
                raise SpecError(name, f"must be finite, got {getattr(self, name)!r}")
            object.__setattr__(self, name, value)
        scale = max(abs(v) for v in g)
        if scale > 0 and not LENGTH_RANGE[0] <= self.length * scale <= LENGTH_RANGE[1]:
            raise SpecError("length", f"must lie between {LENGTH_RANGE[0]:g} and {LENGTH_RANGE[1]:g} times "
                                      f"1/max|kappa_g| = {1 / scale:g}, got {self.length:g}")
        if abs(g[0] - g[1]) < 1e-12:
            raise SpecError("geodesic_curvatures",
                            "equal geodesic curvatures give alpha1 = alpha2 at every station, where the "
                            "bistrip system is singular (it divides by sin(alpha2 - alpha1))")

    @property
    def vector(self) -> np.ndarray:
        """The generated functions' ``parameters`` input, entry by entry by its generated names."""
        values = {"bending_stiffness_1": self.bending_stiffness[0], "bending_stiffness_2": self.bending_stiffness[1],
                  "torsional_stiffness_1": self.torsional_stiffness[0],
                  "torsional_stiffness_2": self.torsional_stiffness[1], "crease_stiffness": self.crease_stiffness,
                  "crease_rest_angle": self.crease_rest_angle, "rest_curvature_1": self.rest_curvatures[0],
                  "rest_curvature_2": self.rest_curvatures[1]}
        return np.array([values[name] for name in generated_bistrip.ELEMENTS["parameters"]], dtype=float)

    @property
    def geodesic(self) -> np.ndarray:
        """The generated functions' ``geodesic`` input: κg1, κg2 (constant, so their derivatives vanish)."""
        values = {"geodesic_curvature_1": self.geodesic_curvatures[0],
                  "geodesic_curvature_2": self.geodesic_curvatures[1]}
        return np.array([values.get(name, 0.0) for name in generated_bistrip.ELEMENTS["geodesic"]], dtype=float)

    @property
    def minimum_curvature(self) -> float:
        return max(abs(g) for g in self.geodesic_curvatures) + self.curvature_margin



@dataclass(frozen=True)
class BistripResult(Result):
    """A solved bistrip: fields at the mesh nodes, the rebuilt crease, the strips' intersection test."""

    s: np.ndarray
    curvature: np.ndarray
    curvature_derivative: np.ndarray
    torsion: np.ndarray
    m12: np.ndarray
    m22: np.ndarray
    internal_force: np.ndarray  # (n, 3) the internal force resultant N(s) in the crease frame
    global_moment: np.ndarray  # (n, 3) M in the crease frame
    alpha: np.ndarray  # (n, 2)
    crease_xyz: np.ndarray  # (n, 3)
    surfaces_intersect: bool
    applied_force: tuple  # N0, the applied force (paper's ends) in the crease frame at s = 0
    torsion_ends: str
    parameters: BistripParameters
    solver: SolverInfo
    report: dict = field(default_factory=dict)
    strips: tuple = internal(default=())  # (left, right) vertex arrays (n, m, 3)
    interpolant: object = internal(default=None)  # the solver's own dense output: stations -> (8, m)
    ends: str = "paper"  # the end conditions: "paper" (eq:bvp), "pinned" or "clamped"
    control: str = "force"  # "force" (paper: N0), "load" (axial force P) or "shortening" (end shortening d)
    end_moments: np.ndarray = None  # (2, 3) resultant moment M at s = 0 and s = L, fixed frame
    force_fixed: np.ndarray = None  # (3,) the constant contact force N in the fixed frame
    end_to_end: np.ndarray = None  # (3,) r(L) - r(0), fixed frame
    load: float | None = None  # pinned/clamped: the axial compressive force P (tension < 0)
    shortening: float | None = None  # pinned/clamped: the end shortening d against the unloaded chord
    end_displacement: float = 0.0  # the work-conjugate of the load (paper: along N0; else the shortening)
    energy: float = 0.0  # stored energy: the rods' bending and twisting and the crease spring, int W ds
    frame_interpolant: object = internal(default=None)  # pinned/clamped: stations -> frame and position (12, m)
    problem: object = internal(default=None)  # the BistripProblem that was solved
    field_error: float | None = None  # bound on max|Δκ|, |Δτ| over the crease (symfold.bistrip.accuracy)
    field_error_detail: dict = field(default_factory=dict)  # how it was estimated
    regular_interpolant: object = internal(default=None)  # solved in the regular state: stations -> y (8 or 20, m)

    def states(self) -> np.ndarray:
        """The state x (8, n) at the stations ``s``, entries in STATE_NAMES order."""
        fields = {"curvature": self.curvature, "curvature_derivative": self.curvature_derivative,
                  "torsion": self.torsion, "m12": self.m12, "m22": self.m22,
                  "N1": self.internal_force[:, 0], "N2": self.internal_force[:, 1],
                  "N3": self.internal_force[:, 2]}
        return np.vstack([fields[name] for name in STATE_NAMES])

    def states_at(self, stations) -> np.ndarray:
        """The state (8, m) at other stations, e.g. to start a finer mesh: the solver's own dense
        output (the collocation polynomial, or solve_bvp's C1 spline) when there is one, else a cubic
        spline through the mesh points."""
        stations = np.asarray(stations, dtype=float)
        if self.interpolant is not None:
            return np.asarray(self.interpolant(stations), dtype=float)
        from scipy.interpolate import CubicSpline

        return CubicSpline(self.s, self.states(), axis=1)(stations)

    def frames_at(self, stations) -> np.ndarray:
        """The frame (D1, D2, D3) and position r (12, m) in the fixed frame at ``stations``: the
        collocation's own kinematics for pinned and clamped ends, else the Frenet-Serret rebuild."""
        stations = np.asarray(stations, dtype=float)
        if self.frame_interpolant is not None:
            return np.asarray(self.frame_interpolant(stations), dtype=float)
        fine = np.union1d(np.linspace(self.s[0], self.s[-1], 8 * (self.s.size - 1) + 1), stations)
        X = self.states_at(fine)
        frames = frame_guess(fine, X[CURVATURE], X[TORSION])
        return frames[:, np.searchsorted(fine, stations)]


# --------------------------------------------------------------------------------------------
# numeric wrappers of the generated functions
# --------------------------------------------------------------------------------------------
@cache
def _mapped(name: str, count: int):
    return getattr(generated_bistrip, name)().map(count)


def rhs(states, parameters: BistripParameters) -> np.ndarray:
    """x′ at each column of ``states`` (8, m) (the derived eq:bvp)."""
    states = np.atleast_2d(np.asarray(states, dtype=float))
    m = states.shape[1]
    return np.array(_mapped("bistrip_rhs", m)(states, np.tile(parameters.vector[:, None], m),
                                              np.tile(parameters.geodesic[:, None], m)))


def global_moment(states, parameters: BistripParameters) -> np.ndarray:
    """(M1, M2, M3) at each column of ``states`` (eq:globalmoment), shape (3, m)."""
    states = np.atleast_2d(np.asarray(states, dtype=float))
    m = states.shape[1]
    return np.array(_mapped("bistrip_global_moment", m)(states, np.tile(parameters.vector[:, None], m),
                                                        np.tile(parameters.geodesic[:, None], m)))


def frame_angles(states, parameters: BistripParameters) -> np.ndarray:
    """α1, α2 at each column of ``states`` (eq:framerela), shape (2, m)."""
    states = np.atleast_2d(np.asarray(states, dtype=float))
    m = states.shape[1]
    alpha, _ = _mapped("bistrip_alpha", m)(states, np.tile(parameters.geodesic[:, None], m))
    return np.array(alpha)


def boundary_residual(xa, xb, applied_force, torsion_sign, parameters: BistripParameters) -> np.ndarray:
    """The eight end conditions of eq:bvp as residuals (numpy)."""
    M = global_moment(np.asarray(xa)[:, None], parameters)[:, 0]
    xa, xb = np.asarray(xa), np.asarray(xb)
    return np.concatenate([[xa[CURVATURE] - xb[CURVATURE], xa[CURVATURE_DERIVATIVE] + xb[CURVATURE_DERIVATIVE],
                            xa[TORSION] - torsion_sign * xb[TORSION], M[0], M[1]],
                           xa[FORCE] - np.asarray(applied_force, dtype=float)])
