"""What a bistrip solve is asked: parameters, end conditions and the load, and the NLP inputs they make.

A :class:`BistripProblem` is the data of one boundary-value problem: the bistrip's parameters, the
end conditions (``paper``: the applied force N0 in the crease frame and the torsion condition;
``pinned``/``clamped``: an axial load P or an end shortening d) and nothing about the mesh. Its
``scaled(λ)`` is the same problem at the load factor λ (λ N0, λ P or λ d), which is how paths and
the continuation from zero walk the load.
"""
from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass

import numpy as np

from symfold import validate
from symfold.bistrip.ends import (
    END_DATA_SIZE,
    ENDS,
    FOLD_ENDS,
    STATE_SIZE,
    EndConditions,
    moment_axes_for,
    reference,
)
from symfold.bistrip.frames import frame_guess, frenet_components
from symfold.bistrip.guess import InitialGuess
from symfold.bistrip.model import CURVATURE, FORCE, TORSION, TORSION_ENDS, BistripParameters, BistripResult
from symfold.bistrip.regular import regular_state, regular_states_at
from symfold.errors import SpecError


def check_force(applied_force) -> np.ndarray:
    try:
        force = np.array([float(v) for v in applied_force], dtype=float)
    except (TypeError, ValueError):
        raise SpecError("force", f"must be three numbers N1,N2,N3, got {applied_force!r}") from None
    if force.shape != (3,) or not np.all(np.isfinite(force)):
        raise SpecError("force", f"must be three finite numbers N1,N2,N3, got {applied_force!r}")
    return force


#: The fixed collocation mesh (intervals, grading) of a search on one mesh (``--all-branches``) where none is
#: given: uniform for the paper's ends; pinned and clamped ends clustered towards both ends, where their end
#: layers are. Single solves and paths choose their mesh for the tolerance instead (``accuracy.DEFAULT_TOL``).
DEFAULT_MESH = {"paper": (40, 0.0), "pinned": (24, 0.5), "clamped": (24, 0.5)}


def default_mesh(ends: str, nodes: int | None = None, grading: float | None = None) -> tuple:
    """(nodes, grading): the ones given, the others from :data:`DEFAULT_MESH` for these ``ends``."""
    validate.choice(ends, "ends", ENDS)
    default_nodes, default_grading = DEFAULT_MESH[ends]
    return (default_nodes if nodes is None else nodes, default_grading if grading is None else grading)


#: The largest load accepted, in units of the strips' bending scale min(EI)/L² (the Euler load of the default
#: crease is about 0.15 of it): elastic strips fail long before, and far beyond it the equations overflow.
MAX_LOAD_RATIO = 1e6


def check_load_size(problem, field: str) -> None:
    """SpecError naming ``field`` if the problem's load (|N0|, or |P| under load control) exceeds MAX_LOAD_RATIO
    times the bending scale min(EI)/L²."""
    if problem.ends != "paper" and problem.control != "load":
        return  # a shortening is bounded by the chord
    scale = min(problem.parameters.bending_stiffness) / problem.parameters.length**2
    size = problem.load_size
    if size > MAX_LOAD_RATIO * scale:
        ratio = size / scale
        times = f"{ratio:.3g} times" if math.isfinite(ratio) else "more than 1e308 times"
        raise SpecError(field, f"a load of magnitude {size:.3g} is {times} the strips' bending scale "
                               f"min(EI)/L² = {scale:.3g}; at most {MAX_LOAD_RATIO:g} times it is accepted (elastic "
                               "strips fail long before; beyond it the equations overflow)")


def check_shortening(shortening: float, chord: float, length: float, field: str = "shortening") -> None:
    """An end shortening d the crease can reach: the far end slides along the unloaded chord (length l0), at
    most the crease length L from the start, so l0 - L < d < L (|d| < L is also needed to shorten by d)."""
    if not chord - length < shortening < length:
        raise SpecError(field, f"must lie between l0 - L = {chord - length:.6g} and the crease length L = "
                               f"{length:.6g} (l0 = {chord:.6g} the unloaded chord): the ends cannot move further "
                               f"than the crease reaches, got {shortening:.6g}")


@dataclass(frozen=True)
class BistripProblem:
    """One bistrip BVP without its mesh (hashable)."""

    parameters: BistripParameters
    ends: str = "paper"
    applied_force: tuple = (0.0, 0.0, 0.0)  # paper: N0 in the crease frame at s = 0
    torsion_ends: str = "same"  # paper: τa = τb or τa = −τb
    control: str = "load"  # pinned/clamped: "load" (axial force P, compression > 0) or "shortening" (d)
    value: float = 0.0  # P or d
    fold_ends: str = "paper"  # paper ends: eq:bvp's κa = κb, κ′a = −κ′b, or "natural" (θ′ = 0 at both ends)

    @classmethod
    def build(cls, applied_force=None, torsion_ends="same", parameters=None, ends="paper", load=None,
              shortening=None, fold_ends="paper") -> BistripProblem:
        """Check the combination of arguments a user gave and make the problem."""
        parameters = parameters or BistripParameters()
        validate.choice(ends, "ends", ENDS)
        validate.choice(fold_ends, "fold_ends", FOLD_ENDS)
        if fold_ends != "paper" and ends != "paper":
            raise SpecError("fold_ends", f"applies to the paper's ends only ({ends} ends fix the fold angle's "
                                         "conditions themselves)")
        if ends == "paper":
            if applied_force is None:
                raise SpecError("force", "the paper's end conditions need the applied force N0 = N1,N2,N3")
            for name, value in (("load", load), ("shortening", shortening)):
                if value is not None:
                    raise SpecError(name, "applies to pinned or clamped ends only (the paper's ends take a force "
                                          "N0 in the crease frame)")
            validate.choice(torsion_ends, "torsion_ends", tuple(TORSION_ENDS))
            problem = cls(parameters, "paper", tuple(check_force(applied_force)), torsion_ends,
                          fold_ends=fold_ends)
            check_load_size(problem, "force")
            return problem
        if applied_force is not None:
            raise SpecError("force", f"{ends} ends are loaded along the chord: give a load P (compression > 0) "
                                     "or a shortening d, not a force in the crease frame")
        if (load is None) == (shortening is None):
            raise SpecError("load", f"{ends} ends need exactly one of a load P (force control) or a "
                                    "shortening d (displacement control)")
        control = "load" if load is not None else "shortening"
        value = validate.number(load if load is not None else shortening, control)
        chord = reference(parameters).chord_length  # refuses a crease whose unloaded chord vanishes
        if control == "shortening":
            check_shortening(value, chord, parameters.length)
        problem = cls(parameters, ends, (0.0, 0.0, 0.0), "same", control, value)
        check_load_size(problem, control)
        return problem

    # -- the load ----------------------------------------------------------------------------
    def scaled(self, factor: float) -> BistripProblem:
        """The same problem at load factor ``factor`` (λ N0, λ P or λ d)."""
        return dataclasses.replace(self, applied_force=tuple(factor * np.asarray(self.applied_force)),
                                   value=float(factor * self.value))

    @property
    def load_size(self) -> float:
        """|N0| (the paper's ends) or |P| / |d|; hypot: no overflow warning for a huge force."""
        return math.hypot(*self.applied_force) if self.ends == "paper" else abs(self.value)

    def describe(self) -> str:
        if self.ends == "paper":
            force = ", ".join(f"{float(v) + 0.0:.6g}" for v in self.applied_force)
            natural = ", natural ends (theta' = 0)" if self.fold_ends == "natural" else ""
            return f"N0 = ({force}), torsion ends {self.torsion_ends}{natural}"
        what = "load P" if self.control == "load" else "shortening d"
        return f"{self.ends} ends, {what} = {self.value:.6g}"

    # -- the NLP inputs -----------------------------------------------------------------------
    def end_conditions(self, guess_states=None, guess_frames=None) -> EndConditions:
        """The (hashable) end-condition spec; pinned ends pick the moment components at s = L from the guess."""
        if self.ends == "paper":
            return EndConditions(fold_ends=self.fold_ends)
        if self.ends == "pinned":
            axes = (1, 2)
            if guess_frames is not None:
                chord = frenet_components(guess_frames[9:12, -1:], guess_frames[:, -1:]).ravel()
                axes = moment_axes_for(chord)
            return EndConditions("pinned", self.control, axes)
        return EndConditions("clamped", self.control)

    def parameter_vector(self) -> np.ndarray:
        sign = TORSION_ENDS[self.torsion_ends]
        data = (np.zeros(END_DATA_SIZE) if self.ends == "paper"
                else reference(self.parameters).end_data(self.control, self.value, self.ends))
        return np.concatenate([[self.parameters.length], self.parameters.vector, self.parameters.geodesic,
                               np.asarray(self.applied_force, dtype=float), [sign], data])

    def guess_states(self, stations, initial_guess, state: str = "appendix") -> np.ndarray:
        """The initial guess (8 or 20, m) at ``stations`` in ``state`` (Appendix B's x, or the regular y of
        ``symfold.bistrip.regular``): a shape, a solution, or an array."""
        stations = np.asarray(stations, dtype=float)
        regular = state == "regular"
        if isinstance(initial_guess, BistripResult):  # the regular state needs no Appendix B states from it
            X = None if regular else initial_guess.states_at(stations)
            frames = initial_guess.frames_at(stations) if self.ends != "paper" else None
            Y = regular_states_at(initial_guess, stations) if regular else None
        else:
            shape = initial_guess or InitialGuess()
            X = shape.states(stations, self.parameters, self.applied_force)
            frames = None
            Y = regular_state(X, self.parameters) if regular else None
        if self.ends != "paper" and frames is None:
            frames = frame_guess(stations, X[CURVATURE], X[TORSION])
            ref = reference(self.parameters)
            if self.control == "load":
                axis = ref.axis
                force_fixed = -self.value * axis  # N = −P e: compression pushes the far end back
                X[FORCE] = frenet_components(np.repeat(force_fixed[:, None], stations.size, axis=1), frames)
                if regular:
                    Y[FORCE] = X[FORCE]  # the force entries are the same in both states
        states = Y if regular else X
        if self.ends == "paper":
            return states
        return np.vstack([states[:STATE_SIZE], frames])
