"""Built flanks of a non-trivial two-strip origami: isometry, developability and the crease's geodesic
curvature (their observed orders under station refinement in tests/test_convergence_orders.py, from
:func:`flank_errors`); the admissible domain; bad input."""
from __future__ import annotations

import numpy as np
import pytest

from symfold.errors import GeometryError, SpecError
from symfold.geometry import crease as crease_module
from symfold.geometry import curves, fold

LENGTH = 2.0
#: branches (+1,−1,+1,+1) and (−1,+1,−1,−1) contain all four distinct flanks
COVERING = (fold.ALL_BRANCHES[0], fold.ALL_BRANCHES[3])


def planar_points(geodesic_curvature, length, count=40):
    """Samples of the planar curve with the given κg(s) (heading and position by fine quadrature)."""
    s = np.linspace(0.0, length, 4001)
    ds = np.diff(s)
    heading = np.concatenate([[0.0], np.cumsum(0.5 * (geodesic_curvature(s[1:]) + geodesic_curvature(s[:-1])) * ds)])
    x = np.concatenate([[0.0], np.cumsum(0.5 * (np.cos(heading[1:]) + np.cos(heading[:-1])) * ds)])
    y = np.concatenate([[0.0], np.cumsum(0.5 * (np.sin(heading[1:]) + np.sin(heading[:-1])) * ds)])
    index = np.linspace(0, s.size - 1, count).astype(int)
    return np.stack([x[index], y[index]], axis=1)


def curvature(s):
    return 1.6 + 0.3 * np.sin(1.3 * s)


def torsion(s):
    return 0.4 - 0.3 * s + 0.1 * s**2


def build_strips():
    """Interfaces with non-constant κg on both sides (κgL ∈ [0.5, 1], κgR ∈ [−0.7, −0.4]), same length, and
    their outer boundaries: (left, left outer, right, right outer)."""
    left = curves.Sampled(planar_points(lambda s: 0.5 + 0.25 * s, LENGTH))
    points = planar_points(lambda s: -0.4 - 0.3 * np.sin(1.5 * s), LENGTH)
    right = curves.Sampled(points * (left.length / curves.Sampled(points).length))

    def outer(interface, distance):  # sampled parallel curve (faster to intersect than Offset of a spline)
        s = np.linspace(0.0, interface.length, 60)
        return curves.Sampled(interface.point(s) + distance * interface.normal(s))

    return left, outer(left, 0.25), right, outer(right, -0.25)


@pytest.fixture(scope="module")
def strips():
    return build_strips()


def crease_at(stations, length):
    return crease_module.crease_from_curvature_torsion(curvature, torsion, length, stations=stations)


def flank_errors(flank: fold.Flank, s):
    """(max |edge length 3D − edge length flat|, max normal variation along a strip, max κg error)."""
    n, m = flank.vertices.shape[:2]
    vertices = flank.vertices.reshape(-1, 3)
    flat = flank.flat_vertices.reshape(-1, 2)
    tris = flank.triangles()
    edges = np.concatenate([tris[:, [0, 1]], tris[:, [1, 2]], tris[:, [2, 0]]])
    folded_length = np.linalg.norm(vertices[edges[:, 0]] - vertices[edges[:, 1]], axis=1)
    flat_length = np.linalg.norm(flat[edges[:, 0]] - flat[edges[:, 1]], axis=1)
    isometry = float(np.max(np.abs(folded_length - flat_length)))
    # normals of the triangles between generators i and i+1: constant along the generator
    a, b, c = vertices[tris[:, 0]], vertices[tris[:, 1]], vertices[tris[:, 2]]
    normals = np.cross(b - a, c - a)
    area = np.linalg.norm(normals, axis=1)
    with np.errstate(invalid="ignore", divide="ignore"):
        normals = normals / area[:, None]
    normals[area < 1e-14] = np.nan  # zero-length generators at the strip's ends
    half = tris.shape[0] // 2
    strip = np.concatenate([normals[:half].reshape(n - 1, m - 1, 3), normals[half:].reshape(n - 1, m - 1, 3)], axis=1)
    valid = ~np.all(np.isnan(strip[..., 0]), axis=1)
    strip = strip[valid]
    reference = np.nanmean(strip, axis=1, keepdims=True)
    developability = float(np.nanmax(np.linalg.norm(strip - reference, axis=2)))
    # geodesic curvature of the crease polyline on the mesh, N from the first row of triangles
    h = s[1] - s[0]
    r = flank.vertices[:, 0]
    r1 = (r[2:] - r[:-2]) / (2 * h)
    r2 = (r[2:] - 2 * r[1:-1] + r[:-2]) / h**2
    omega = fold.orientation_of_side(flank.side)
    along = flank.vertices[1:-1, -1] - flank.vertices[1:-1, 0]
    keep = np.linalg.norm(along, axis=1) > 1e-9  # skip zero-length generators at the strip's ends
    normal = omega * np.cross(r1[keep], along[keep])
    normal /= np.linalg.norm(normal, axis=1)[:, None]
    discrete = np.einsum("ij,ij->i", normal, np.cross(r1[keep], r2[keep])) / np.linalg.norm(r1[keep], axis=1) ** 3
    geodesic = float(np.max(np.abs(discrete - flank.geodesic_curvature[1:-1][keep])))
    return isometry, developability, geodesic


def test_case_is_non_trivial(strips):
    left, _, right, _ = strips
    s = np.linspace(0.0, left.length, 50)
    assert np.ptp(left.curvature(s)) > 0.3 and np.ptp(right.curvature(s)) > 0.2
    assert np.all(left.curvature(s) > 0) and np.all(right.curvature(s) < 0)
    assert np.ptp(curvature(s)) > 0.25 and np.ptp(torsion(s)) > 0.2


def test_flank_data_are_consistent(strips):
    left, left_outer, right, right_outer = strips
    crease = crease_at(81, left.length)
    for branch in COVERING:
        origami = fold.fold(crease, left, left_outer, right, right_outer, branch, points_per_generator=8)
        for flank in (origami.left, origami.right):
            assert np.allclose(np.linalg.norm(flank.generator, axis=1), 1.0, atol=1e-12)
            cos_beta = np.einsum("ij,ij->i", flank.generator, crease.tangent)
            assert np.allclose(np.arccos(np.clip(cos_beta, -1, 1)), flank.beta, atol=1e-9)
            # the normal at the crease is ω t × g normalised and κ N·b = κg (eq:alpha)
            omega = fold.orientation_of_side(flank.side)
            n0 = omega * np.cross(crease.tangent, flank.generator)
            n0 /= np.linalg.norm(n0, axis=1)[:, None]
            assert np.allclose(n0, flank.surface_normal, atol=1e-10)
            assert np.allclose(crease.curvature * np.einsum("ij,ij->i", n0, crease.binormal),
                               flank.geodesic_curvature, atol=1e-10)
            # flat triangles are counter-clockwise (no fold-over) on both sides
            flat = flank.flat_vertices.reshape(-1, 2)
            tris = flank.triangles()
            e1, e2 = flat[tris[:, 1]] - flat[tris[:, 0]], flat[tris[:, 2]] - flat[tris[:, 0]]
            signed = e1[:, 0] * e2[:, 1] - e1[:, 1] * e2[:, 0]
            assert np.all(signed > -1e-14)
            assert flank.flat_vertices.shape == (81, 8, 2) and flank.vertices.shape == (81, 8, 3)
            assert np.allclose(flank.flat_vertices[:, 0], (left if flank.side == "left" else right).point(crease.s))
        assert origami.report["branch"] == branch.name


def test_crossing_threshold_cuts_wide_strips():
    """A wide strip whose generators would cross: ũ cuts it, the report names the stations and the flat
    mesh stays free of fold-over; without the cut the flat triangles would flip."""
    interface = curves.Arc(0.9, 2.0)
    outer = curves.Offset(interface, 0.95)
    right = curves.Arc(-0.2, 2.0)
    crease = crease_module.crease_from_curvature_torsion(lambda s: 1.2 + 0.5 * s, lambda s: 0.8 - 0.9 * s, 2.0,
                                                         stations=200)
    cut_somewhere = False
    for sigma, delta in fold.admissible_branch_signs("left"):
        flank = fold.fold_flank(crease, interface, outer, "left", sigma, delta, points_per_generator=10)
        assert np.allclose(flank.length_used, np.minimum(flank.generator_length, flank.crossing_threshold))
        crossing = flank.crossing_threshold < flank.generator_length
        assert flank.report["crossing_station_count"] == int(np.count_nonzero(crossing))
        assert np.allclose(flank.report["crossing_stations"], crease.s[crossing])
        if crossing.any():
            cut_somewhere = True
            assert flank.report["generators_cross_inside_strip"]
            assert flank.report["area_fraction_kept"] < 1.0
            # the flat map R + u Rot(β)T folds over beyond ũ: its Jacobian sin β − u(κg + β') changes sign
            i = int(np.flatnonzero(crossing)[0])
            rate = flank.geodesic_curvature[i] + flank.beta_prime[i]
            jacobian = np.sin(flank.beta[i]) - flank.generator_length[i] * rate
            assert jacobian < 0
            assert np.sin(flank.beta[i]) - flank.length_used[i] * rate >= -1e-9
    assert cut_somewhere
    del right


def test_admissible_domain_reaches_the_outer_boundary(strips):
    left, left_outer, right, right_outer = strips
    crease = crease_at(61, left.length)
    flank = fold.fold_flank(crease, left, left_outer, "left", 1, -1, points_per_generator=5)
    tips = flank.flat_vertices[:, -1]
    outer_ends = ~(flank.crossing_threshold < flank.generator_length)
    # each tip cut by the outer boundary lies on it: its distance to the interface offset is 0.25
    on_outer = outer_ends.copy()
    on_outer[[0, -1]] = False
    u, s_tilde = left_outer.intersect_rays(flank.flat_vertices[on_outer, 0], flank.flat_generator[on_outer])
    hit = np.isfinite(u) & np.isclose(u, flank.length_used[on_outer], rtol=1e-9)
    assert hit.sum() >= flank.report["cut_by_outer_boundary"] - 2
    assert np.allclose(tips[on_outer][hit], left_outer.point(s_tilde[hit]), atol=1e-9)


# ------------------------------------------------------------------ bad input
def test_crease_less_curved_than_strip_names_the_station():
    interface = curves.Arc(1.0, 2.0)
    crease = crease_module.crease_from_curvature_torsion(lambda s: 1.5 - 0.6 * s, lambda s: 0.1, 2.0, stations=101)
    with pytest.raises(GeometryError) as error:
        fold.fold_flank(crease, interface, curves.Offset(interface, 0.2), "left", 1, -1)
    assert error.value.station is not None and abs(error.value.station - 0.84) < 0.03
    assert "κ" in str(error.value) and "at s =" in str(error.value)


def test_outer_boundary_no_generator_reaches():
    interface = curves.Arc(0.5, 2.0)
    crease = crease_module.crease_from_curvature_torsion(lambda s: 1.5, lambda s: 0.2, 2.0, stations=50)
    wrong_side = curves.Offset(interface, -0.3)  # lies on the right of a left interface
    with pytest.raises(GeometryError) as error:
        fold.fold_flank(crease, interface, wrong_side, "left", 1, -1)
    assert error.value.field == "left_outer"


def test_interface_and_crease_lengths_must_agree():
    interface = curves.Arc(0.5, 2.5)
    crease = crease_module.crease_from_curvature_torsion(lambda s: 1.5, lambda s: 0.2, 2.0, stations=50)
    with pytest.raises(GeometryError, match="length"):
        fold.fold_flank(crease, interface, curves.Offset(interface, 0.3), "left", 1, -1)


def test_inadmissible_branches_are_rejected():
    with pytest.raises(SpecError):
        fold.Branch(1, 1, 1, 1)
    with pytest.raises(SpecError):
        fold.Branch(1, -1, 1, -1)
    interface = curves.Arc(0.5, 2.0)
    crease = crease_module.crease_from_curvature_torsion(lambda s: 1.5, lambda s: 0.2, 2.0, stations=50)
    with pytest.raises(SpecError):
        fold.fold_flank(crease, interface, curves.Offset(interface, 0.3), "left", 1, 1)
    assert [b.name for b in fold.ALL_BRANCHES] == [
        "sL+1_dL-1_sR+1_dR+1", "sL+1_dL-1_sR-1_dR-1", "sL-1_dL+1_sR+1_dR+1", "sL-1_dL+1_sR-1_dR-1"]
    assert fold.Branch.from_name("sL-1_dL+1_sR+1_dR+1") == fold.ALL_BRANCHES[2]



def test_generators_recrossing_a_strongly_curved_interface_stop_on_it():
    """A generator can leave the strip through its own interface again (a tightly curved arc): cut there."""
    interface = curves.Arc(0.9, 2.0)
    outer = curves.Offset(interface, 0.95)
    crease = crease_module.crease_from_curvature_torsion(lambda s: 1.2 + 0.5 * s, lambda s: 0.8 - 0.9 * s, 2.0,
                                                         stations=200)
    flank = fold.fold_flank(crease, interface, outer, "left", -1, 1, points_per_generator=6)
    origins = flank.flat_vertices[:, 0]
    exact, _ = interface.intersect_rays(origins + 1e-9 * flank.flat_generator, flank.flat_generator)
    recross = np.isfinite(exact) & np.isclose(flank.generator_length, exact + 1e-9, rtol=1e-8)
    assert recross.sum() > 10
    centre = np.array([0.0, 1.0 / 0.9])
    ends = origins[recross] + flank.generator_length[recross, None] * flank.flat_generator[recross]
    assert np.allclose(np.linalg.norm(ends - centre, axis=1), 1.0 / 0.9, atol=1e-9)
    # the outer boundary (radius 1/0.9 − 0.95 about the same centre) is not reached by those generators
    assert np.all(np.linalg.norm(ends - centre, axis=1) > 1.0 / 0.9 - 0.95 + 0.1)


def test_beta_prime_from_sampled_derivatives_converges_to_exact():
    """Without κ'' and τ' (and κg'') the crease and curve samples are differentiated (2nd order)."""
    import dataclasses

    interface = curves.Arc(0.7, 2.0)
    outer = curves.Offset(interface, 0.2)
    differences = []
    for stations in (101, 201):
        crease = crease_at(stations, 2.0)
        exact = dataclasses.replace(crease, curvature_second_derivative=-0.3 * 1.3**2 * np.sin(1.3 * crease.s),
                                    torsion_derivative=-0.3 + 0.2 * crease.s)
        bare = dataclasses.replace(crease, curvature_second_derivative=None, torsion_derivative=None)
        sampled = fold.fold_flank(bare, interface, outer, "left", 1, -1, points_per_generator=3)
        reference = fold.fold_flank(exact, interface, outer, "left", 1, -1, points_per_generator=3)
        differences.append(np.max(np.abs(sampled.beta_prime - reference.beta_prime)))
        assert np.allclose(sampled.generator, reference.generator)  # g needs no second derivatives
    assert differences[-1] < 1e-3
    assert abs(np.log2(differences[0] / differences[1]) - 2.0) < 0.3
