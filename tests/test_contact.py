"""Contact of the strips (issue 32): admissibility of every path point and the first contact.

Synthetic surfaces with known answers check the closest points, the gap and the penetration depth; the
pinned compression of the degenerate pair (coarse mesh) checks the path: its strips' ends meet, the first
contact is bracketed by bisection to 1/256 of a step, and direct solves on either side of it (IPOPT, not
the continuation) agree with the bracket.
"""
import json
from types import SimpleNamespace

import numpy as np
import pytest

from symfold import bistrip
from symfold.bistrip.contact import BISECTION_FRACTION, strip_contact
from symfold.bistrip.contact_surface import crossing_thresholds, generator_crossings, seam_advances
from symfold.bistrip.ends import reference
from symfold.bistrip.path import trace_bistrip_path
from symfold.bistrip.problem import BistripProblem
from symfold.geometry.intersection import flanks_intersect, point_triangle_closest, segment_closest, surface_gap
from symfold.numerics.strategy import Collocation

MESH_12 = Collocation(intervals=12, grading=0.5)


def _sheet(n=21, m=6, height=0.0, tilt=0.0, shift=0.0, across=(0.0, 0.5)):
    """A flat (n, m) grid: x in [0, 1] + shift (the stations), y in ``across``, z = height + tilt (x - 0.5 - shift)."""
    x = np.linspace(0.0, 1.0, n) + shift
    y = np.linspace(*across, m)
    X, Y = np.meshgrid(x, y, indexing="ij")
    return np.stack([X, Y, height + tilt * (X - 0.5 - shift)], axis=2), x


def test_point_triangle_closest_in_every_region():
    triangle = np.array([[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]])
    points = np.array([[0.2, 0.2, 0.7],   # above the face
                       [-1.0, -1.0, 0.3],  # beyond vertex a
                       [2.0, -0.5, 0.0],   # beyond vertex b
                       [0.5, -1.0, 0.0],   # beyond edge ab
                       [1.0, 1.0, 0.0],    # beyond edge bc
                       [-1.0, 0.5, 2.0]])  # beyond edge ca
    expected = np.array([[0.2, 0.2, 0.0], [0, 0, 0], [1, 0, 0], [0.5, 0, 0], [0.5, 0.5, 0], [0, 0.5, 0]])
    closest, inside = point_triangle_closest(points, np.repeat(triangle[None], len(points), axis=0))
    assert np.allclose(closest, expected, atol=1e-14)
    assert inside.tolist() == [True, False, False, False, False, False]
    # against a dense sampling of the triangle
    rng = np.random.default_rng(3)
    u, v = rng.random((2, 20000))
    flip = u + v > 1
    u[flip], v[flip] = 1 - u[flip], 1 - v[flip]
    samples = u[:, None] * triangle[1] + v[:, None] * triangle[2]
    for p in rng.normal(size=(20, 3)):
        exact, _ = point_triangle_closest(p[None], triangle[None])
        assert np.linalg.norm(p - exact[0]) <= np.min(np.linalg.norm(samples - p, axis=1)) + 1e-12


def test_segment_closest_and_the_edge_gap_that_no_vertex_sees():
    """Two crossed edges 0.3 apart: their distance, inside both; moved past one's end, outside; parallel, refused.
    Pushed through each other (the upper edge lowered by 0.5) the edge gap of the contact NLP changes sign,
    while every vertex of the lower edge stays off the other's ends (no vertex-triangle pair would see it)."""
    from symfold.bistrip.contact_nlp import _pair_gap

    p0, p1 = np.array([[0.0, 0.0, 0.0]]), np.array([[1.0, 0.0, 0.0]])
    q0, q1 = np.array([[0.5, -1.0, 0.3]]), np.array([[0.5, 1.0, 0.3]])
    distance, inside = segment_closest(p0, p1, q0, q1)
    assert distance[0] == pytest.approx(0.3, abs=1e-15) and inside[0]
    assert not segment_closest(p0, p1, q0 + [1.0, 0, 0], q1 + [1.0, 0, 0])[1][0]
    assert not segment_closest(p0, p1, p0 + [0, 0, 0.3], p1 + [0, 0, 0.3])[1][0]
    # a random pair against a dense sampling of both segments
    rng = np.random.default_rng(2)  # a pair whose closest points lie inside both
    a, b, c, d = rng.normal(size=(4, 1, 3))
    distance, inside = segment_closest(a, b, c, d)
    s = np.linspace(0.0, 1.0, 2001)[:, None]
    sampled = np.min(np.linalg.norm((a + s * (b - a))[:, None] - (c + s * (d - c))[None], axis=2))
    assert inside[0] and distance[0] == pytest.approx(sampled, abs=1e-5)

    def gap(upper):
        points = [np.vstack([p0, p1]), upper]
        vertices = [lambda i, g=g: g[i] for g in points]
        return _pair_gap((1, 0, 0, 1, 0), vertices, None, np.array([[0, 1]]), np.dot, np.cross, np.sqrt)

    upper = np.vstack([q0, q1])
    assert gap(upper) * gap(upper - [0, 0, 0.5]) < 0
    assert abs(gap(upper)) == pytest.approx(0.3, abs=1e-15)


def test_gap_of_parallel_sheets_is_their_distance():
    a, s = _sheet()
    b, _ = _sheet(height=0.3)
    gap = surface_gap(a, b, s, s, window=0.0, crossing=False, reach=1.0)
    assert gap.distance == pytest.approx(0.3, abs=1e-14)
    assert not flanks_intersect(a, b, crease_band=0)
    # beyond the reach: no pair measured
    assert surface_gap(a, b, s, s, window=0.0, crossing=False, reach=0.1).distance == np.inf
    # the arclength window leaves out pairs of nearby stations: shifted sheets meet only beyond it
    c, s_far = _sheet(height=0.3, shift=2.0)
    for window, apart in ((0.5, 1.0), (1.5, 1.5)):  # a quad's station is its middle
        gap = surface_gap(a, c, s, s_far, window=window, crossing=False, reach=5.0)
        assert gap.distance == pytest.approx(np.hypot(apart, 0.3), abs=1e-12)


def test_a_tilted_sheet_through_a_flat_one_has_its_penetration_depth():
    """A sheet b tilted through the flat sheet a (z = 0), from z = -0.05 at x = 0 to 0.45 at x = 1: the part of a
    on b's far side is the smaller one, and its deepest vertex (x = 0) lies 0.05/sqrt(1 + 0.5²) from b's plane.
    b's own row at x = 0 (0.05 below a) projects onto a's boundary edge, not inside a triangle: not counted."""
    a, s = _sheet()
    b, _ = _sheet(n=20, height=0.2, tilt=0.5, across=(0.01, 0.49))
    assert flanks_intersect(a, b, crease_band=0)
    gap = surface_gap(a, b, s, s, window=0.0, crossing=True, reach=1.0)
    assert gap.distance == pytest.approx(-0.05 / np.sqrt(1.25), abs=1e-12)
    assert gap.station_a == pytest.approx(0.0, abs=1e-12)
    # moved up by 0.1 the sheets no longer cross: the gap is b's lowest point over a, measured along b's normal
    lifted = b + np.array([0.0, 0.0, 0.1])
    assert not flanks_intersect(a, lifted, crease_band=0)
    assert surface_gap(a, lifted, s, s, window=0.0, crossing=False, reach=1.0).distance == pytest.approx(
        0.05, abs=1e-12)


def test_the_pruned_gap_is_the_smallest_distance_over_every_pair():
    """surface_gap measures only the pairs that can hold the smallest distance (a search radius from the nearest
    centres, a projection pre-test where the surfaces cross): against every vertex-triangle pair both ways, on
    wavy sheets facing each other at several offsets and windows, it is the same number."""
    from symfold.geometry.intersection import grid_triangle_vertices

    rng = np.random.default_rng(7)
    for trial in range(4):
        a, s = _sheet(n=25)
        b, _ = _sheet(n=25, height=0.05 + 0.2 * trial, shift=0.3 * trial)
        a[..., 2] += 0.03 * np.sin(6.0 * a[..., 0] + rng.random())
        b[..., 2] += 0.03 * np.cos(5.0 * b[..., 1] + rng.random())
        s_b = s + 0.3 * trial
        window = 0.1 * trial
        best = np.inf
        for (p, sp), (q, sq) in (((a, s), (b, s_b)), ((b, s_b), (a, s))):
            triangles, station, _ = grid_triangle_vertices(q)
            middle = 0.5 * (sq[station] + sq[station + 1])
            points, own = p.reshape(-1, 3), np.repeat(sp, p.shape[1])
            i, j = np.meshgrid(np.arange(len(points)), np.arange(len(triangles)), indexing="ij")
            i, j = i.ravel(), j.ravel()
            keep = np.abs(own[i] - middle[j]) >= window
            closest, _ = point_triangle_closest(points[i[keep]], triangles[j[keep]])
            best = min(best, float(np.min(np.linalg.norm(points[i[keep]] - closest, axis=1))))
        gap = surface_gap(a, b, s, s_b, window=window, crossing=False, reach=1.0)
        assert gap.distance == best


@pytest.fixture(scope="module")
def degenerate_path():
    parameters = bistrip.BistripParameters()
    chord = reference(parameters).chord_length
    problem = BistripProblem.build(None, parameters=parameters, ends="pinned", shortening=0.9 * chord)
    return trace_bistrip_path(problem, steps=10, collocation=MESH_12, compare_direct=False), parameters


def test_the_degenerate_pairs_path_reports_its_first_contact(degenerate_path):
    path, parameters = degenerate_path
    first = path.first_contact
    assert first["found"] and first["bisected"]
    k = first["after_point"]
    points = path.points
    # admissible up to the contact, not after; no stability claimed for an inadmissible state
    assert all(p.admissible for p in points[:k + 1]) and not any(p.admissible for p in points[k + 1:])
    assert all(p.stable is None for p in points[k + 1:]) and all(p.stable for p in points[:k + 1])
    assert all(p.gap > 0 for p in points[:k + 1]) and all(p.gap < 0 for p in points[k + 1:])
    # the bracket lies between the two path points and is 1/256 of their step on the path
    low, high = first["displacement_bracket"]
    assert points[k].end_displacement <= low < high <= points[k + 1].end_displacement
    assert high - low <= 2 * BISECTION_FRACTION * (points[k + 1].end_displacement - points[k].end_displacement)
    assert first["last_admissible"]["gap"] >= 0 >= first["gap"]
    assert abs(first["gap"]) < 1e-2 * parameters.strip_width
    # the strips' ends meet: the start of a strip touches it near the far end
    assert first["gap_pair"] in ("left_strip_crosses_itself", "right_strip_crosses_itself")
    assert first["station"] < 0.1 * parameters.length and first["other_station"] > 0.9 * parameters.length
    payload = json.loads(path.to_json())
    assert payload["first_contact"]["found"] and "admissible" in payload["points"][0]


def test_direct_solves_on_either_side_of_the_first_contact_agree(degenerate_path):
    """Independent of the continuation: IPOPT solves at the bracket's ends widened by 1 % of the shortening."""
    path, parameters = degenerate_path
    low, high = path.first_contact["displacement_bracket"]
    verdicts = []
    for d in (0.99 * low, 1.01 * high):
        result = bistrip.solve_bistrip(None, parameters=parameters, ends="pinned", shortening=d,
                                       collocation=MESH_12)
        verdicts.append(strip_contact(result))
    assert verdicts[0].admissible and verdicts[0].gap > 0
    assert not verdicts[1].admissible and verdicts[1].gap < 0


def test_the_force_displacement_figure_marks_the_first_contact(degenerate_path, tmp_path):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from symfold.bistrip.path_plots import draw_path, plot_path

    path, _ = degenerate_path
    fig, ax = plt.subplots()
    draw_path(ax, path, "pinned")
    labels = [line.get_label() for line in ax.lines]
    grey = next(line for line in ax.lines if line.get_label().startswith("strips pass through"))
    cross = next(line for line in ax.lines if line.get_label() == "first contact")
    plt.close(fig)
    assert "first contact" in labels and grey.get_linestyle() == "--"
    # the grey stretch starts at the first contact and runs to the path's end
    assert grey.get_xdata()[0] == pytest.approx(path.first_contact["end_displacement"])
    assert grey.get_xdata()[-1] == pytest.approx(path.points[-1].end_displacement)
    assert cross.get_xdata()[0] == pytest.approx(path.first_contact["end_displacement"])
    plot_path(path, tmp_path / "path.png")
    assert (tmp_path / "path.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


@pytest.mark.slow
def test_contact_constraints_keep_the_strips_apart_past_first_contact(degenerate_path):
    """--contact (symfold.bistrip.contact_nlp): three steps of 0.03 past the first contact. The imposed gaps are
    non-negative and so are their multipliers (the contact forces), which do not all vanish; the strips of the
    solution do not cross (the exact triangle test) and their gap is not negative; the load (the chord
    constraint's multiplier) is dE/dd of the energies along the steps (energy law with the contact force)."""
    from symfold.bistrip.contact_nlp import trace_contact_path

    path, parameters = degenerate_path
    d0 = path.first_contact["last_admissible"]["end_displacement"]
    start = bistrip.solve_bistrip(None, parameters=parameters, ends="pinned", shortening=d0, collocation=MESH_12)
    problem = BistripProblem.build(None, parameters=parameters, ends="pinned", shortening=d0)
    contact = trace_contact_path(problem, start, d0 + 0.03 * np.arange(4), nodes=12, grading=0.5)
    assert contact.stop_reason == "reached" and len(contact.points) == 4
    # the first point is the rod-BVP solution it starts from: the same load
    assert contact.points[0].load == pytest.approx(start.load, rel=1e-6)
    for point in contact.points:
        assert point.smallest_constraint_gap >= -1e-8 and point.smallest_multiplier >= -1e-8
        assert not point.crosses and point.gap >= -1e-8
    assert max(p.contact_force for p in contact.points[1:]) > 1e-5
    assert all(p.active_pairs > 0 for p in contact.points[1:])
    # without the constraints the strips would cross at these shortenings (the path past its first contact)
    assert contact.points[-1].shortening > path.first_contact["displacement_bracket"][1]
    # energy law: (E_k+1 - E_k)/(d_k+1 - d_k) against the mean load, to the differences' O(step^2) (3e-4 measured)
    assert contact.energy_check["max_relative_difference"] < 5e-3


def test_contact_is_refused_where_it_is_not_built(capsys):
    """--contact needs --path and pinned ends under displacement control: refused before any solve (exit 2)."""
    from symfold.cli import main

    assert main(["bistrip", "--ends", "pinned", "--shortening", "3", "--contact"]) == 2
    assert "give --path" in capsys.readouterr().err
    assert main(["bistrip", "--ends", "pinned", "--load", "0.5", "--path", "--contact", "--steps", "2"]) == 2
    assert "--shortening" in capsys.readouterr().err
    assert main(["bistrip", "--mode", "2", "--path", "--contact", "--steps", "2"]) == 2


def test_sliding_contact_gaps_carry_the_path_past_where_the_plane_pairs_stopped():
    """--contact with the sliding gaps (symfold.bistrip.contact_surface): from just before the first contact
    (d = 3.6845) in four steps of 0.06 to d = 3.9245, past 0.78 of the chord where the triangle-plane pairs
    stopped. Every imposed gap and separating-plane row holds (≥ its clearance), every multiplier (contact force)
    is non-negative and some are positive, the strips of each solution do not cross (the exact triangle test) and
    their gap is not negative, while a free solve at the last shortening has crossing strips; the load (the chord
    constraint's multiplier) is dE/dd of the energies along the steps (energy law with the contact force
    included: 3.6e-5 measured here, the differences' O(step²); the smallest multiplier measured -4.4e-12). Each row
    in contact reports its crease stations, all within the corner patches at the two ends, and eq:threshold's
    ũ ≥ w at every station and midpoint between two (the threshold rows, which act: multipliers up to 2.9e-6,
    reported and non-negative, like the secant ruling rows' where they are on), and the outer edge advances along
    the crease across every mesh node (the seam rows, multipliers reported and non-negative)."""
    from symfold.bistrip.contact_nlp import trace_contact_path
    from symfold.bistrip.contact_surface import surface_attempt
    from symfold.numerics.strategy import Collocation, SolverOptions

    parameters = bistrip.BistripParameters()
    collocation = Collocation(intervals=12, grading=0.5)
    d0 = 3.6845
    start = bistrip.solve_bistrip(None, parameters=parameters, ends="pinned", shortening=d0, collocation=collocation,
                                  solver=SolverOptions(estimate_error=False))
    problem = BistripProblem.build(None, parameters=parameters, ends="pinned", shortening=d0)
    contact = trace_contact_path(problem, start, d0 + 0.06 * np.arange(5), nodes=12, grading=0.5,
                                 attempt=surface_attempt)
    assert contact.stop_reason == "reached" and len(contact.points) >= 5
    assert contact.points[-1].shortening / reference(parameters).chord_length > 0.78
    assert contact.points[0].load == pytest.approx(start.load, rel=1e-6)
    length, reach = parameters.length, 0.6 * parameters.strip_width  # contact_surface.CORNER_WIDTHS
    for point in contact.points:
        assert point.smallest_constraint_gap >= 0.0 and point.smallest_multiplier >= -1e-9
        assert not point.crosses and point.gap >= 0.0
        # each row in contact names its two stations (a plane row: its vertex and the other patch's nearest one),
        # here a strip's end at s = 0 against its end at s = L
        assert len(point.contact_stations) == point.active_pairs
        # the ruling rows: no neighbouring rulings meet inside the width (without them they did from d = 3.8045 on)
        assert not point.generator_crossing or point.generator_crossing[1] > 1.0 - 1e-6
        # the ruling rows' multipliers are reported (non-negative), and eq:threshold's ũ between the stations
        assert all(value >= -1e-9 for _, _, value in point.ruling_multipliers)
        assert all(0.0 <= s <= length for _, s, _ in point.ruling_multipliers)
        strip, s, threshold, _ = point.crossing_threshold
        # the threshold rows (J = sin β − w (κg + β′) ≥ 0 where ũ < 1.2 w): ũ ≥ w at every station and midpoint
        assert strip in (0, 1) and 0.0 <= s <= length and threshold > 1.0 - 1e-6
        assert all(value >= -1e-9 for _, _, value in point.threshold_multipliers)
        # the seam rows: no interval's first ruling turns back behind the previous interval's last one
        strip, s, advance = point.seam_advance
        assert strip in (0, 1) and 0.0 < s < length and advance >= -1e-9
        assert point.seam_multipliers and all(value >= -1e-9 for _, _, value in point.seam_multipliers)
        json.loads(point.to_json())["ruling_multipliers"]
        assert all(min(a, b) <= reach + 1e-12 and max(a, b) >= length - reach - 1e-12 for a, b in
                   point.contact_stations)
    assert all(p.contact_force > 1e-5 for p in contact.points[1:])
    assert any(value > 1e-9 for p in contact.points for _, _, value in p.threshold_multipliers)  # the rows act
    assert contact.energy_check["max_relative_difference"] < 2e-4
    free = bistrip.solve_bistrip(None, parameters=parameters, ends="pinned", shortening=contact.points[-1].shortening,
                                 collocation=collocation)
    assert not strip_contact(free).admissible


def test_rulings_that_meet_inside_the_width_are_found_where_they_meet():
    """generator_crossings on a strip whose rulings run from the crease (the x axis) towards the points
    (0.5, 0.6, 0.3 (x - 0.5)): neighbouring rulings meet about 0.6 from the crease at mid-length (0.6006 measured
    with 40 steps: the sampled estimate's error is of the step's order), beyond 0.99 of the width 1 from
    x = 0.125 outwards, and nowhere within the width at the ends; parallel rulings never meet."""
    stations, v = np.linspace(0.0, 1.0, 41), np.linspace(0.0, 1.0, 6)
    grid = np.empty((stations.size, v.size, 3))
    for k, x in enumerate(stations):
        direction = np.array([0.5 - x, 0.6, 0.3 * (x - 0.5)])
        grid[k] = np.array([x, 0.0, 0.0]) + v[:, None] * direction / np.linalg.norm(direction)
    model = SimpleNamespace(parameters=SimpleNamespace(strip_width=1.0), stations=stations)
    found = generator_crossings(model, grid)
    middle, nearest = min(found, key=lambda item: item[1])
    assert middle == pytest.approx(0.4875) and nearest == pytest.approx(0.6, abs=0.01)
    assert all(0.125 < s < 0.875 and 0.59 < meet < 1.0 for s, meet in found)
    parallel = np.stack([np.stack([np.full(v.size, x), v, np.zeros(v.size)], axis=1) for x in stations])
    assert generator_crossings(model, parallel) == []


def _contact_model_before_first_contact(parameters):
    """(the contact model, the state) of the degenerate pair's pinned solve at d = 3.6845 on 12 intervals."""
    from symfold.bistrip.contact_nlp import contact_model, energy_point
    from symfold.numerics.strategy import SolverOptions

    start = bistrip.solve_bistrip(None, parameters=parameters, ends="pinned", shortening=3.6845, collocation=MESH_12,
                                  solver=SolverOptions(estimate_error=False))
    problem = BistripProblem.build(None, parameters=parameters, ends="pinned", shortening=3.6845)
    sides = tuple((int(e["sigma"]), int(e["delta"])) for e in start.report["strips"])
    model = contact_model(problem, 12, 5, "legendre", 0.5, sides)
    return model, energy_point(start, model.nlp)


def test_the_crossing_threshold_between_stations_is_where_the_ruled_surface_degenerates():
    """crossing_thresholds (eq:threshold's ũ = sin β / (κg + β') from the derived station geometry, κ″ and τ′ the
    derivatives of the controls' interpolant) on the degenerate pair just before first contact (12 intervals): at
    every sample (the NLP's stations and the midpoints between them) it is where the NLP's own ruled surface
    X = r + v g has its area element |(r′ + v g′) × g| vanish, v = −|r′ × g| / ((g′ × g)·N), to 2e-3 (4.4e-4
    measured: r′ of the interpolated position against the interpolated frame's t), +∞ exactly where that v is
    negative (the generators meet on the other side); the smallest is reported with its strip and station."""
    import casadi as ca

    from symfold.bistrip import contact_surface

    parameters = bistrip.BistripParameters()
    model, w = _contact_model_before_first_contact(parameters)
    values = np.asarray(contact_surface._threshold_function(model)(w)) * parameters.strip_width
    samples = contact_surface._threshold_samples(model)
    assert len(samples) == 12 * 12 + 1 and sum(between for _, _, between in samples) == 12 * 6
    xi = ca.SX.sym("xi")
    _, lengths = contact_surface._intervals(model)
    checked = 0
    for side in range(2):
        for index in range(0, len(samples), 7):
            interval, x, _ = samples[index]
            r, g = contact_surface._surface(model, side, interval, xi)
            along, turn = ca.jacobian(r, xi) / lengths[interval], ca.jacobian(g, xi) / lengths[interval]
            normal = ca.cross(along, g)
            meet = -ca.norm_2(normal) / ca.dot(ca.cross(turn, g), normal / ca.norm_2(normal))
            expected = float(ca.Function("meet", [model.w, xi], [meet])(w, x))
            if expected < 0.0:
                assert values[side, index] == np.inf
            else:
                assert values[side, index] == pytest.approx(expected, rel=2e-3)
                checked += 1
    assert checked > 10
    strip, s, smallest, _ = crossing_thresholds(model, w)
    assert smallest * parameters.strip_width == pytest.approx(np.min(values)) and smallest > 1.0


def test_the_seam_advance_is_the_outer_edge_jump_across_a_mesh_node():
    """seam_advances on the degenerate pair just before first contact (12 intervals): at each mesh node between two
    intervals, w (g_k(0) − g_k−1(1))·t with g the two intervals' generators at the node (each interval's controls
    are its own interpolant, so g jumps) and t the crease tangent, here from a one-sided difference of the next
    interval's position (to 1e-6); the crease itself is continuous there (to 1e-9) while the rulings are not."""
    import casadi as ca

    from symfold.bistrip import contact_surface

    parameters = bistrip.BistripParameters()
    model, w = _contact_model_before_first_contact(parameters)
    advances = seam_advances(model, w)
    assert advances.shape == (2, 11)
    _, lengths = contact_surface._intervals(model)
    xi, step = ca.SX.sym("xi"), 1e-7
    jumps = []
    for side in range(2):
        for node in range(1, 12):
            before = ca.Function("before", [model.w], list(contact_surface._surface(model, side, node - 1, 1.0)))(w)
            after = ca.Function("after", [model.w, xi], list(contact_surface._surface(model, side, node, xi)))
            (r0, g0), (r1, _) = after(w, 0.0), after(w, step)
            assert float(ca.norm_2(r0 - before[0])) < 1e-9
            tangent = np.asarray(r1 - r0).ravel() / (step * lengths[node])
            expected = parameters.strip_width * float(np.asarray(g0 - before[1]).ravel() @ tangent)
            assert advances[side, node - 1] == pytest.approx(expected, abs=1e-6)
            jumps.append(float(ca.norm_2(g0 - before[1])))
    assert max(jumps) > 1e-7  # the rulings do jump at the nodes


def test_a_fold_within_the_gaps_window_is_named_by_what_meets_there():
    """A strip folded over itself within the gap measure's window (its outer rows running backward across x = 0.5,
    the quads tilted alternately so that the layers cross): with eq:threshold's ũ ≥ w at every sample the stop names
    the triangulated grid's fold and the secant estimate's station (s = 0.488, 0.15 of the width); with ũ = 0.6 w at
    a sample inside the crossing span it names the edge of regression there; strips crossing each other are not a
    fold."""
    from symfold.bistrip import contact_surface

    stations, v = np.linspace(0.0, 1.0, 41), np.linspace(0.0, 1.0, 6)
    grid = np.empty((stations.size, v.size, 3))
    for k, x in enumerate(stations):
        grid[k] = np.stack([x - 0.24 * v * np.tanh((x - 0.5) / 0.03), v, 0.02 * (-1) ** k * v], axis=1)
    values = np.full((2, 4 * 40 + 1), 2.0)
    model = SimpleNamespace(parameters=SimpleNamespace(strip_width=1.0, length=1.0), stations=stations,
                            nlp=SimpleNamespace(mesh=SimpleNamespace(tau=[0.0, 0.5], nodes=stations), n_nodes=41),
                            cache={"crossing_threshold": lambda w: values})
    assert contact_surface.self_crossing_stations(model, grid) is not None
    secant = contact_surface._fold_reason(model, None, [grid, grid], False, [True, False], 1.0)
    assert "secant estimate" in secant and "0.15 of the width" in secant and "(s = 0.488)" in secant
    values[0, 4 * 20] = 0.6  # the sample at the station x = 0.5
    exact = contact_surface._fold_reason(model, None, [grid, grid], False, [True, False], 1.0)
    assert "ũ < w, eq:threshold" in exact and "s = 0.5 " in exact and "0.60 of the width" in exact
    assert contact_surface._fold_reason(model, None, [grid, grid], True, [True, False], 1.0) is None
    assert contact_surface._fold_reason(model, None, [grid, grid], False, [True, False], 0.5) is None  # wider span
