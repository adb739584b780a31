"""Fold two reference strips onto a 3D crease: the four configurations of a curved-crease origami.

Each flank is the ruled surface D(s, u) = r(s) + u g(s) (eq:developable_surface_left/right) with the
generator g = l1 t + l2 n + l3 b from the generated geometry functions (eq:l1l2l3, derived in
derivations/geometry.py), evaluated for all stations at once. The same vertices in the reference
plane are R(s) + u Rot(±β) T(s) (eq:udomain: + on the left, − on the right). The admissible domain
cuts each generator at min(ū, ũ): ū where it reaches the outer boundary (or an end of the strip),
ũ where neighbouring generators would cross (eq:threshold).
"""
from __future__ import annotations

import functools
from dataclasses import dataclass, field

import numpy as np

from symfold.errors import GeometryError, SpecError
from symfold.geometry.crease import Crease
from symfold.geometry.curves import Offset
from symfold.results import to_json

__all__ = ["Crease", "Branch", "ALL_BRANCHES", "Flank", "FoldedOrigami", "fold_flank", "fold", "fold_all",
           "SIDES", "orientation_of_side", "admissible_branch_signs", "side_data", "station_geometry"]

SIDES = ("left", "right")

#: Relative margin below which κ − |κg| counts as κ = |κg|: α = 0 or π and the generator is undefined.
CURVATURE_MARGIN = 1e-10


def orientation_of_side(side: str) -> int:
    """ω = +1 on the left (N_L = D_s × D_u), −1 on the right (N_R = D_u × D_s)."""
    if side not in SIDES:
        raise SpecError("side", f"must be 'left' or 'right', got {side!r}")
    return 1 if side == "left" else -1


def admissible_branch_signs(side: str) -> tuple[tuple[int, int], ...]:
    """The (σ, δ) pairs of a side: σδ = −ω, i.e. σδ < 0 on the left and σδ > 0 on the right (eq:sign)."""
    omega = orientation_of_side(side)
    return tuple((sigma, -omega * sigma) for sigma in (1, -1))


# ------------------------------------------------------------------------------------------ branches
@dataclass(frozen=True)
class Branch:
    """A configuration (σL, δL, σR, δR) (Fig. 1): σ picks the intrinsic-crease normal, δ the generator sign."""

    sigma_left: int
    delta_left: int
    sigma_right: int
    delta_right: int

    def __post_init__(self):
        for name in ("sigma_left", "delta_left", "sigma_right", "delta_right"):
            if getattr(self, name) not in (1, -1):
                raise SpecError(f"branch.{name}", f"must be +1 or -1, got {getattr(self, name)!r}")
        if (self.sigma_left, self.delta_left) not in admissible_branch_signs("left"):
            raise SpecError("branch",
                            f"left flank needs σL·δL < 0 (eq:sign), got ({self.sigma_left:+d}, {self.delta_left:+d})")
        if (self.sigma_right, self.delta_right) not in admissible_branch_signs("right"):
            raise SpecError("branch",
                            f"right flank needs σR·δR > 0 (eq:sign), got "
                            f"({self.sigma_right:+d}, {self.delta_right:+d})")

    @property
    def name(self) -> str:
        """Folder-safe name, e.g. ``sL+1_dL-1_sR+1_dR+1``."""
        return (f"sL{self.sigma_left:+d}_dL{self.delta_left:+d}_"
                f"sR{self.sigma_right:+d}_dR{self.delta_right:+d}")

    @property
    def degenerate_mode(self) -> str:
        """For symmetric strips (κgR = −κgL) on a planar crease: 'symmetric' (D_R − r = (I − 2b⊗b)(D_L − r))
        or 'overlaid' (D_R = D_L), from the derived table (generated/mechanics.py, DEGENERATE_MODE_BRANCHES;
        Fig. 3's caption prints them swapped)."""
        from symfold.generated.mechanics import DEGENERATE_MODE_BRANCHES

        return next(mode for mode, branches in DEGENERATE_MODE_BRANCHES.items() if self.signs in branches)

    @property
    def signs(self) -> tuple[int, int, int, int]:
        return (self.sigma_left, self.delta_left, self.sigma_right, self.delta_right)

    @classmethod
    def from_name(cls, name: str) -> Branch:
        """Parse ``sL+1_dL-1_sR+1_dR+1`` (or ``+1,-1,+1,+1``)."""
        text = name.replace("sL", "").replace("dL", "").replace("sR", "").replace("dR", "").replace("_", ",")
        try:
            values = [int(v) for v in text.split(",") if v.strip()]
        except ValueError as error:
            raise SpecError("branch", f"cannot read {name!r} as (σL, δL, σR, δR)") from error
        if len(values) != 4:
            raise SpecError("branch", f"cannot read {name!r} as (σL, δL, σR, δR)")
        return cls(*values)

    def to_dict(self) -> dict:
        return {"name": self.name, "sigma_left": self.sigma_left, "delta_left": self.delta_left,
                "sigma_right": self.sigma_right, "delta_right": self.delta_right}

    def to_json(self, indent: int | None = 2) -> str:
        return to_json(self.to_dict(), indent=indent)


#: The four configurations in the order of Fig. 1(b).
ALL_BRANCHES: tuple[Branch, ...] = tuple(
    Branch(sl, dl, sr, dr) for (sl, dl) in admissible_branch_signs("left") for (sr,
                                                                                dr) in admissible_branch_signs("right")
)


# ------------------------------------------------------------------------------------------ flanks
@dataclass(frozen=True, eq=False)
class Flank:
    """One developable flank D(s, u) = r(s) + u g(s), u ∈ [0, length_used(s)] (eq:developable_surface)."""

    side: str
    sigma: int
    delta: int
    s: np.ndarray
    generator: np.ndarray  # (n, 3) unit
    beta: np.ndarray
    geodesic_curvature: np.ndarray
    generator_length: np.ndarray  # ū (eq:udomain)
    crossing_threshold: np.ndarray  # ũ (eq:threshold), inf where generators cross outside
    length_used: np.ndarray  # min(ū, ũ)
    vertices: np.ndarray  # (n, m, 3)
    flat_vertices: np.ndarray  # (n, m, 2)
    report: dict
    alpha: np.ndarray = field(default=None)
    beta_prime: np.ndarray = field(default=None)
    normal_curvature: np.ndarray = field(default=None)
    cot_beta: np.ndarray = field(default=None)
    surface_normal: np.ndarray = field(default=None)  # (n, 3) N at the crease, cos α b + σ sin α n (eq:normal)
    flat_generator: np.ndarray = field(default=None)  # (n, 2) Rot(±β) T (eq:udomain)

    def triangles(self) -> np.ndarray:
        """(k, 3) vertex indices into ``vertices.reshape(-1, 3)``, wound so the normal is the flank's N
        (counter-clockwise in the reference plane for both sides)."""
        return grid_triangles(self.vertices.shape[0], self.vertices.shape[1], self.side)

    def to_dict(self) -> dict:
        """The flank's report and size (the arrays stay in the object: they are the mesh)."""
        return {"side": self.side, "sigma": self.sigma, "delta": self.delta, "report": self.report,
                "stations": int(self.s.size), "points_per_generator": int(self.vertices.shape[1])}

    def to_json(self, indent: int | None = 2) -> str:
        return to_json(self.to_dict(), indent=indent)


@functools.lru_cache(maxsize=32)
def grid_triangles(n: int, m: int, side: str = "left") -> np.ndarray:
    """Triangles (k, 3) of an (n, m) grid of vertices (row-major indices), two per quad (i, j); the
    first vertex of both is i·m + j. Wound so that the normal is the flank's: D_s × D_u on the left,
    D_u × D_s on the right."""
    i, j = np.meshgrid(np.arange(n - 1), np.arange(m - 1), indexing="ij")
    a = (i * m + j).ravel()
    b = ((i + 1) * m + j).ravel()
    c = ((i + 1) * m + j + 1).ravel()
    d = (i * m + j + 1).ravel()
    if side == "left":  # D_s × D_u = N_L
        tris = np.concatenate([np.stack([a, b, c], 1), np.stack([a, c, d], 1)])
    else:  # D_u × D_s = N_R
        tris = np.concatenate([np.stack([a, c, b], 1), np.stack([a, d, c], 1)])
    tris.setflags(write=False)
    return tris


@dataclass(frozen=True, eq=False)
class FoldedOrigami:
    """A configuration: the crease, the branch and its two flanks (Fig. 1(b))."""

    branch: Branch
    crease: Crease
    left: Flank
    right: Flank
    report: dict

    def to_dict(self) -> dict:
        return {"branch": self.branch.to_dict(), "report": self.report}

    def to_json(self, indent: int | None = 2) -> str:
        return to_json(self.to_dict(), indent=indent)


# ------------------------------------------------------------------------------------------ numerics
@functools.lru_cache(maxsize=64)
def _mapped_station_geometry(n: int):
    """flank_station_geometry mapped over n stations as one SX function: (10, n) inputs → (11, n) outputs."""
    import casadi as ca

    from symfold.generated import geometry as generated_geometry

    single = generated_geometry.flank_station_geometry()
    inputs = ca.SX.sym("stations", single.n_in(), n)
    outputs = single.map(n)(*ca.vertsplit(inputs))
    return ca.Function("flank_station_geometry_stations", [inputs], [ca.vertcat(*outputs)])


def _station_signature():
    """(input names, output names) of the generated flank_station_geometry, in order."""
    from symfold.generated import geometry as generated_geometry

    signature = generated_geometry.SIGNATURES["flank_station_geometry"]
    return tuple(name for name, _ in signature["inputs"]), tuple(name for name, _ in signature["outputs"])


def station_geometry(crease: Crease, geodesic_curvature, geodesic_curvature_derivative,
                     geodesic_curvature_second_derivative, sigma: int, delta: int) -> dict:
    """All generated per-station quantities for one flank (flank_station_geometry), every station in one call."""
    return station_geometry_batch(crease, [(geodesic_curvature, geodesic_curvature_derivative,
                                            geodesic_curvature_second_derivative, sigma, delta)])[0]


def station_geometry_batch(crease: Crease, flanks) -> list[dict]:
    """flank_station_geometry for several flanks of the same crease in one CasADi call.

    ``flanks`` is a list of (κg, κg', κg'', σ, δ) with arrays at the crease stations.
    """
    n = crease.s.size
    k = len(flanks)
    kpp, tp = crease.second_derivatives()
    input_names, output_names = _station_signature()
    inputs = np.empty((len(input_names), k * n))
    for j, (kg, kgp, kgpp, sigma, delta) in enumerate(flanks):
        values = {"curvature": crease.curvature, "curvature_derivative": crease.curvature_derivative,
                  "curvature_second_derivative": kpp, "torsion": crease.torsion, "torsion_derivative": tp,
                  "geodesic_curvature": kg, "geodesic_curvature_derivative": kgp,
                  "geodesic_curvature_second_derivative": kgpp, "sigma": sigma, "delta": delta}
        inputs[:, j * n:(j + 1) * n] = [np.broadcast_to(values[name], (n,)) for name in input_names]
    outputs = _mapped_station_geometry(k * n)(inputs).full()
    return [dict(zip(output_names, outputs[:, j * n:(j + 1) * n])) for j in range(k)]


def _curve_second_derivative(curve, s, first):
    method = getattr(curve, "curvature_second_derivative", None)
    if method is not None:
        return np.asarray(method(s), dtype=float)
    return np.gradient(first, s, edge_order=2)


def _ray_segment(origins, directions, a, b):
    """u > 0 where origin + u·direction meets the segment [a, b]; NaN elsewhere."""
    edge = b - a
    rel = a[None, :] - origins
    denom = directions[:, 0] * edge[1] - directions[:, 1] * edge[0]
    with np.errstate(divide="ignore", invalid="ignore"):
        u = (rel[:, 0] * edge[1] - rel[:, 1] * edge[0]) / denom
        lam = (rel[:, 0] * directions[:, 1] - rel[:, 1] * directions[:, 0]) / denom
    scale = max(float(np.linalg.norm(edge)), 1e-300)
    ok = (np.abs(denom) > 1e-14) & (lam >= -1e-12) & (lam <= 1 + 1e-12) & (u > 1e-9 * scale)
    return np.where(ok, u, np.nan)


#: Rays re-crossing their own interface start this far (relative to its length) along the generator,
#: so the ray search does not return the origin itself.
RECROSSING_OFFSET = 1e-6


def _recrossing(interface, origins, tangents, directions, beta, omega):
    """u where the generator from R(s_i) meets its own interface again (NaN where it does not).

    A chord R(s_i)R(s̃) along the generator needs, by the mean value theorem, a tangent of the
    interface parallel to it: the heading must reach θ_i + ωβ_i (mod π) somewhere. Only those rays are
    searched (``interface.intersect_rays``, from a point just off the interface).
    """
    heading = np.unwrap(np.arctan2(tangents[:, 1], tangents[:, 0]))
    target = omega * beta
    candidate = np.zeros(heading.size, dtype=bool)
    ahead = (np.minimum.accumulate(heading[::-1])[::-1], np.maximum.accumulate(heading[::-1])[::-1])
    behind = (np.minimum.accumulate(heading), np.maximum.accumulate(heading))
    for low, high in (ahead, behind):  # heading ranges over [s_i, L] and [0, s_i]
        low, high = low - heading, high - heading
        k = np.ceil((low - target) / np.pi)
        candidate |= target + k * np.pi <= high + 1e-12
    out = np.full(origins.shape[0], np.nan)
    if np.any(candidate):
        offset = RECROSSING_OFFSET * float(interface.length)
        o, d = origins[candidate], directions[candidate]
        again, _ = interface.intersect_rays(o + offset * d, d)
        out[candidate] = np.asarray(again, dtype=float) + offset
    return out


def _check_curvature_margin(crease, kappa_g, side):
    margin = crease.curvature - np.abs(kappa_g)
    tolerance = CURVATURE_MARGIN * np.maximum(crease.curvature, 1.0)
    bad = margin <= tolerance
    if np.any(bad):
        i = int(np.argmax(bad))
        excess = (f"κ − |κg| = {margin[i]:.3g}, not above the margin {tolerance[i]:.3g} "
                  f"(= {CURVATURE_MARGIN:g}·max(κ, 1)) that keeps α = arccos(κg/κ) away from 0 and π" if margin[i] > 0
                  else f"κ − |κg| = {margin[i]:.3g}")
        raise GeometryError(
            f"the crease curvature κ = {crease.curvature[i]:.9g} does not exceed the {side} strip's |κg| = "
            f"{abs(kappa_g[i]):.9g} ({excess}): the crease must be more curved in space than in the reference "
            "plane (κ > |κg|, eq:alpha)", station=float(crease.s[i]), field=f"{side}_interface")
    return margin


@dataclass(frozen=True, eq=False)
class SideData:
    """What one side's interface gives at the crease stations (shared by both branches of that side)."""

    side: str
    geodesic_curvature: np.ndarray
    geodesic_curvature_derivative: np.ndarray
    geodesic_curvature_second_derivative: np.ndarray
    origins: np.ndarray  # R(s), (n, 2)
    tangent: np.ndarray  # T(s), (n, 2)
    curvature_margin: np.ndarray  # κ − |κg|


def side_data(crease: Crease, interface, side: str) -> SideData:
    """κg, κg', κg'', R(s), T(s) of the interface at the crease stations; checks lengths and κ > |κg|."""
    orientation_of_side(side)
    s = crease.s
    length = float(interface.length)
    if not np.isclose(length, crease.length, rtol=1e-6, atol=1e-12):
        raise GeometryError(f"the {side} interface has length {length:.9g} but the crease has length "
                            f"{crease.length:.9g}; they must be equal (isometry)", field=f"{side}_interface")
    stations = np.clip(s - s[0], 0.0, length)
    kappa_g = np.asarray(interface.curvature(stations), dtype=float)
    kappa_g_prime = np.asarray(interface.curvature_derivative(stations), dtype=float)
    kappa_g_second = _curve_second_derivative(interface, stations, kappa_g_prime)
    for name, value in (("geodesic curvature", kappa_g), ("geodesic curvature derivative", kappa_g_prime)):
        if not np.all(np.isfinite(value)):
            raise GeometryError(f"{name} is not finite", station=float(s[np.argmax(~np.isfinite(value))]),
                                field=f"{side}_interface")
    margin = _check_curvature_margin(crease, kappa_g, side)
    origins = np.asarray(interface.point(stations), dtype=float)
    tangent = np.asarray(interface.tangent(stations), dtype=float)
    return SideData(side, kappa_g, kappa_g_prime, kappa_g_second, origins, tangent, margin)


def _check_branch(side, sigma, delta, points_per_generator):
    if (sigma, delta) not in admissible_branch_signs(side):
        rule = "σδ < 0" if side == "left" else "σδ > 0"
        raise SpecError("branch",
                        f"({sigma:+d}, {delta:+d}) is not a {side} branch: the {side} flank needs {rule} (eq:sign)")
    if int(points_per_generator) < 2:
        raise SpecError("points_per_generator", f"need at least 2 points per generator, got {points_per_generator}")


def flank_directions(crease: Crease, data: SideData, values: dict, sigma: int):
    """g = l1 t + l2 n + l3 b (eq:generator), the flank normal at the crease, and Rot(ωβ)T (eq:udomain)."""
    omega = orientation_of_side(data.side)
    l1, l2, l3 = values["l1"], values["l2"], values["l3"]
    generator = l1[:, None] * crease.tangent + l2[:, None] * crease.normal + l3[:, None] * crease.binormal
    beta = values["beta"]
    bad = ~np.all(np.isfinite(generator), axis=1) | ~np.isfinite(beta)
    if np.any(bad):
        raise GeometryError("the generator is not finite (check κ, κ', τ and the strip's κg there)",
                            station=float(crease.s[np.argmax(bad)]), field=f"{data.side}_interface")
    alpha = values["alpha"]
    surface_normal = np.cos(alpha)[:, None] * crease.binormal + (sigma * np.sin(alpha))[:, None] * crease.normal
    c, sn = np.cos(beta), omega * np.sin(beta)  # Rot(ωβ): + on the left, − on the right
    t = data.tangent
    flat_generator = np.stack([c * t[:, 0] - sn * t[:, 1], sn * t[:, 0] + c * t[:, 1]], axis=1)
    return generator, surface_normal, flat_generator


def admissible_domain(crease: Crease, data: SideData, outer, flat_generator, values: dict, generator_length=None,
                      interface=None):
    """(ū, ũ, min(ū, ũ), how each generator was cut): eq:udomain with the strip's end segments, eq:threshold."""
    side, s, n = data.side, crease.s, crease.s.size
    origins = data.origins
    if generator_length is not None:
        reach = np.broadcast_to(np.asarray(generator_length, dtype=float), (n,)).copy()
        if not np.all(np.isfinite(reach)) or np.any(reach < 0):
            raise SpecError("generator_length", "must be finite and non-negative")
        ends = np.zeros(n, dtype=bool)
        how = "prescribed generator length"
    else:
        if outer is None:
            raise SpecError(f"{side}_outer", "an outer boundary or a generator length is required")

        reach, _ = outer.intersect_rays(origins, flat_generator)
        reach = np.asarray(reach, dtype=float)
        # an offset of the interface lies on the strip's side by construction: its generators may all leave
        # through the strip's ends; any other outer boundary that no generator reaches is on the wrong side
        if not np.any(np.isfinite(reach)) and not isinstance(outer, Offset):
            raise GeometryError(f"no generator of the {side} flank reaches the outer boundary (eq:udomain): check that "
                                f"it lies on the {side} side of the interface", field=f"{side}_outer")
        # the strip also ends at the segments joining the ends of interface and outer boundary
        outer_start = np.asarray(outer.point(0.0), dtype=float)[0]
        outer_end = np.asarray(outer.point(outer.length), dtype=float)[0]
        caps = np.fmin(_ray_segment(origins, flat_generator, origins[0], outer_start),
                       _ray_segment(origins, flat_generator, origins[-1], outer_end))
        # the first and last generators start on an end of the strip: length 0 if they point out of it
        for index, cap_end, inward in ((0, outer_start, data.tangent[0]), (n - 1, outer_end, -data.tangent[-1])):
            edge = cap_end - origins[index]
            side_of_strip = edge[0] * inward[1] - edge[1] * inward[0]
            side_of_ray = edge[0] * flat_generator[index, 1] - edge[1] * flat_generator[index, 0]
            if side_of_ray * side_of_strip < 0:
                caps[index] = 0.0
        if interface is not None:  # a strongly curved interface can bound the strip a second time
            caps = np.fmin(caps, _recrossing(interface, origins, data.tangent, flat_generator, values["beta"],
                                             orientation_of_side(side)))
        ends = np.isfinite(caps) & ~(reach <= caps)
        reach = np.where(ends, caps, reach)
        missing = ~np.isfinite(reach)
        if np.any(missing):
            raise GeometryError(f"the generator of the {side} flank leaves the strip through neither the outer "
                                f"boundary nor an end of the strip (eq:udomain)", station=float(s[np.argmax(missing)]),
                                field=f"{side}_outer")
        how = "outer boundary (eq:udomain) and the strip's end segments"
    threshold = values["crossing_threshold"]
    threshold = np.where(np.isnan(threshold), np.inf, threshold)
    crossing = threshold < reach
    length_used = np.minimum(reach, threshold)
    report = {
        "min_curvature_margin": float(np.min(data.curvature_margin)),
        "min_curvature_margin_station": float(s[int(np.argmin(data.curvature_margin))]),
        "generators_cross_inside_strip": bool(np.any(crossing)),
        "crossing_station_count": int(np.count_nonzero(crossing)),
        "crossing_stations": [float(v) for v in s[crossing]],
        "crossing_station_ranges": _ranges(s, crossing),
        "domain": how,
        "cut_by_outer_boundary": int(np.count_nonzero(~crossing & ~ends)),
        "cut_by_strip_ends": int(np.count_nonzero(~crossing & ends)),  # end segments or the interface itself
        "cut_by_crossing_threshold": int(np.count_nonzero(crossing)),
        "area_fraction_kept": float(_strip_area(s, length_used, values) / max(_strip_area(s, reach, values), 1e-300)),
        "min_generator_length": float(np.min(length_used)),
        "max_generator_length": float(np.max(length_used)),
    }
    return reach, threshold, length_used, report


def assemble_vertices(crease: Crease, data: SideData, generator, flat_generator, length_used, points_per_generator):
    """Folded vertices r(s_i) + u_ij g(s_i) and flat vertices R(s_i) + u_ij Rot(±β)T(s_i), u_ij ∈ [0, length_used_i]."""
    u = length_used[:, None] * np.linspace(0.0, 1.0, int(points_per_generator))[None, :]
    vertices = np.einsum("ij,ik->ijk", u, generator)
    vertices += crease.position[:, None, :]
    flat_vertices = np.einsum("ij,ik->ijk", u, flat_generator)
    flat_vertices += data.origins[:, None, :]
    return vertices, flat_vertices


def _build_flank(crease, data, outer, sigma, delta, values, points_per_generator, generator_length=None,
                 interface=None) -> Flank:
    generator, surface_normal, flat_generator = flank_directions(crease, data, values, sigma)
    reach, threshold, length_used, domain = admissible_domain(crease, data, outer, flat_generator, values,
                                                              generator_length, interface)
    vertices, flat_vertices = assemble_vertices(crease, data, generator, flat_generator, length_used,
                                                points_per_generator)
    report = {"side": data.side, "sigma": int(sigma), "delta": int(delta), **domain}
    return Flank(side=data.side, sigma=int(sigma), delta=int(delta), s=crease.s, generator=generator,
                 beta=values["beta"], geodesic_curvature=data.geodesic_curvature, generator_length=reach,
                 crossing_threshold=threshold, length_used=length_used, vertices=vertices,
                 flat_vertices=flat_vertices, report=report, alpha=values["alpha"], beta_prime=values["beta_prime"],
                 normal_curvature=values["normal_curvature"], cot_beta=values["cot_beta"],
                 surface_normal=surface_normal, flat_generator=flat_generator)


def fold_flank(crease: Crease, interface, outer, side: str, sigma: int, delta: int, points_per_generator: int = 40,
               generator_length=None) -> Flank:
    """Build one flank (eq:developable_surface_left/right) and its admissible domain (eq:udomain, eq:threshold).

    ``interface`` is R1 (left) or R2 (right); ``outer`` the outer boundary R̄1 or R̄2, or None when
    ``generator_length`` (float or (n,) array) prescribes ū directly.
    """
    _check_branch(side, sigma, delta, points_per_generator)
    data = side_data(crease, interface, side)
    values = station_geometry(crease, data.geodesic_curvature, data.geodesic_curvature_derivative,
                              data.geodesic_curvature_second_derivative, sigma, delta)
    return _build_flank(crease, data, outer, sigma, delta, values, points_per_generator, generator_length, interface)


def _ranges(s, mask):
    """Contiguous station ranges [s_start, s_end] where mask holds."""
    out = []
    if not np.any(mask):
        return out
    edges = np.diff(np.concatenate([[0], mask.astype(int), [0]]))
    for a, b in zip(np.flatnonzero(edges == 1), np.flatnonzero(edges == -1) - 1):
        out.append([float(s[a]), float(s[b])])
    return out


def _strip_area(s, lengths, values):
    """Area of the flat flank for generator lengths L(s): ∫ ∫_0^L |sin β − u (ωκg + β')| du ds."""
    sin_beta = np.sin(values["beta"])
    denominator = np.nan_to_num(values["threshold_denominator"], nan=0.0, posinf=0.0, neginf=0.0)
    lengths = np.where(np.isfinite(lengths), lengths, 0.0)
    with np.errstate(divide="ignore", invalid="ignore"):
        fold_over = np.where(denominator > 0, sin_beta / denominator, np.inf)
    below = np.minimum(lengths, fold_over)
    beyond = np.where(lengths > fold_over, lengths - np.where(np.isfinite(fold_over), fold_over, 0.0), 0.0)
    density = sin_beta * below - 0.5 * denominator * below**2 + 0.5 * np.maximum(denominator, 0.0) * beyond**2
    return float(np.trapezoid(density, s))


def _pair_report(crease, branch, left, right):
    jump = left.geodesic_curvature - right.geodesic_curvature
    return {
        "branch": branch.name,
        "left": left.report, "right": right.report,
        "min_curvature_margin": min(left.report["min_curvature_margin"], right.report["min_curvature_margin"]),
        "crease_gaussian_curvature_min": float(np.min(jump)),  # κgL − κgR (Section 2.3, step 1)
        "crease_gaussian_curvature_max": float(np.max(jump)),
        "stations": int(crease.s.size), "points_per_generator": int(left.vertices.shape[1]),
    }


def fold(crease: Crease, left_interface, left_outer, right_interface, right_outer, branch: Branch,
         points_per_generator: int = 40) -> FoldedOrigami:
    """One configuration (σL, δL, σR, δR) of the two-strip origami on the crease (Section 2.3)."""
    return fold_all(crease, left_interface, left_outer, right_interface, right_outer, (branch,),
                    points_per_generator)[0]


def fold_all(crease: Crease, left_interface, left_outer, right_interface, right_outer, branches=ALL_BRANCHES,
             points_per_generator: int = 40) -> tuple[FoldedOrigami, ...]:
    """Several configurations at once: each distinct flank is built once, all in one generated-function call."""
    branches = tuple(branches)
    if not branches:
        raise SpecError("branches", "at least one branch is required")
    sides = {"left": side_data(crease, left_interface, "left"), "right": side_data(crease, right_interface, "right")}
    outers = {"left": left_outer, "right": right_outer}
    interfaces = {"left": left_interface, "right": right_interface}
    keys = []
    for branch in branches:
        for key in (("left", branch.sigma_left, branch.delta_left), ("right", branch.sigma_right, branch.delta_right)):
            _check_branch(*key, points_per_generator)
            if key not in keys:
                keys.append(key)
    batch = station_geometry_batch(crease, [
        (sides[side].geodesic_curvature, sides[side].geodesic_curvature_derivative,
         sides[side].geodesic_curvature_second_derivative, sigma, delta) for side, sigma, delta in keys])
    flanks = {key: _build_flank(crease, sides[key[0]], outers[key[0]], key[1], key[2], values, points_per_generator,
                                interface=interfaces[key[0]])
              for key, values in zip(keys, batch)}
    out = []
    for branch in branches:
        left = flanks[("left", branch.sigma_left, branch.delta_left)]
        right = flanks[("right", branch.sigma_right, branch.delta_right)]
        out.append(FoldedOrigami(branch=branch, crease=crease, left=left, right=right,
                                 report=_pair_report(crease, branch, left, right)))
    return tuple(out)


def report_json(origami: FoldedOrigami) -> str:
    """The configuration's report as JSON text."""
    return to_json(origami.report)
