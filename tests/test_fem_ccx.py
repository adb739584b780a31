"""The shell model through CalculiX: a closed-form plate, the origami's modes, mesh and width studies, a path.

Tolerances come from the studies in docs/fem.md (python benchmarks/fem_studies.py).
"""
import json
import math
import shutil
import subprocess
import sys

import numpy as np
import pytest

from symfold.fem import buckle, reduced
from symfold.fem.buckling import solve_buckling
from symfold.fem.plate import plate_buckling, plate_deck
from symfold.fem.study import mesh_convergence, width_sweep

# one worker runs every CalculiX model, one after another (each takes a core; conftest.py: --dist loadgroup)
pytestmark = [pytest.mark.skipif(shutil.which("ccx") is None,
                                 reason="CalculiX (ccx) is not on PATH: apt-get install calculix-ccx"),
              pytest.mark.xdist_group("ccx")]


def test_plate_reproduces_the_closed_form():
    # k = 4 for the simply supported square plate. Measured (S8R, h/b = 0.003): relative error +6.7e-4 on
    # 8 x 8, -5.0e-5 on 16 x 16, -5.7e-5 on 32 x 32: converged by 16 x 16 to the O((h/b)²) transverse-shear
    # deficit of a thick plate (-6.3e-4 at h/b = 0.01, -5.7e-3 at 0.03; x 9 per x 3 in h).
    coarse, fine = plate_buckling(mesh=(8, 8)), plate_buckling(mesh=(16, 16))
    assert coarse.closed_form_coefficient == 4.0 and coarse.half_waves == 1
    assert abs(coarse.relative_error) < 2e-3
    assert abs(fine.relative_error) < 2e-4
    assert fine.certified and coarse.certified


def test_a_reference_load_above_the_critical_one_is_halved_until_certified():
    expected = 4 * math.pi**2 * (0.003**3 / (12 * (1 - 0.09)))

    def deck(load):
        return plate_deck(1.0, 1.0, 0.003, 1.0, 0.3, 8, 8, "S8R", load)

    direct = solve_buckling(deck, 0.5 * expected)
    high = solve_buckling(deck, 6.0 * expected)
    assert direct.certified and len(direct.attempts) == 1
    assert high.certified and len(high.attempts) > 1, "factors all below 1 cannot certify the lowest one"
    lowest = [min(r.factors[r.factors > 0]) * r.reference_load for r in (direct, high)]
    assert lowest[1] == pytest.approx(lowest[0], rel=1e-6)


def test_origami_modes_are_classified_and_compared():
    result = buckle(180.0, mesh=(2, 32), modes=4)
    kinds = [m.kind for m in result.modes]
    assert kinds[:2] == ["overlaid", "symmetric"], kinds
    first, second = result.modes[:2]
    # residuals of 1e-5..3e-4 come from the .frd file's five digits and the eigensolver's accuracy
    assert first.overlaid_residual < 1e-3 and first.symmetric_residual > 0.9
    assert second.symmetric_residual < 1e-3 and second.overlaid_residual > 0.9
    assert result.lowest_certified and result.solver.success
    assert first.reduced_load_coefficient == pytest.approx(reduced.critical_load_coefficient("overlaid", 180.0))
    assert result.modes[2].reduced_load_coefficient is None, "the reduced value belongs to the lowest mode only"
    # ω κg = 1/3: the finite width raises c above the reduced model's (docs/fem.md, width study)
    assert 0.95 < first.load_coefficient < 1.0 and 1.07 < second.load_coefficient < 1.12
    crease = first.crease_displacement
    assert np.abs(crease[0]).max() < 1e-9 and np.abs(crease[-1, 1:]).max() < 1e-9, "pinned ends, one sliding along x"
    payload = json.loads(result.to_json())
    assert payload["modes"][0]["kind"] == "overlaid" and "shapes" not in payload


@pytest.mark.slow
def test_mesh_convergence_at_one_width():
    # S8R at ω κg = 1/3, h = ω/30: overlaid 0.973245, 0.973205, 0.973148 (converged to 1e-4);
    # symmetric 1.096730, 1.094689, 1.093893: observed order 1.36 (the pinned corner point load)
    study = mesh_convergence(1 / 3, 1 / 90, [(2, 32), (4, 64), (8, 128)])
    overlaid, symmetric = (np.array(study.load_coefficients[k]) for k in ("overlaid", "symmetric"))
    assert np.abs(np.diff(overlaid)).max() < 1e-4
    steps = np.abs(np.diff(symmetric))
    assert steps[1] < steps[0] and np.all(np.diff(symmetric) < 0)
    assert 1.0 < study.observed_order["symmetric"] < 2.5
    assert study.error_estimate["symmetric"] < 1e-3


@pytest.mark.slow
def test_width_study_extrapolates_to_the_reduced_model():
    # (2, 32) S8R, h/ω = 1/30, ω κg = 1/6, 1/12, 1/24: c(ω → 0) = 0.80598 (overlaid) and 0.97284 (symmetric)
    # against `symfold buckle`'s 0.80596 and 0.97400. The 3e-3 bound covers the extrapolation's own
    # estimate (1.7e-3), the mesh (≤ 2e-3 at these widths) and the O(h/ω) thickness bias of the
    # symmetric mode (-1.2e-3 at h/ω = 1/30, docs/fem.md); the paper's 0.809 is outside it.
    study = width_sweep(widths=(1 / 6, 1 / 12, 1 / 24), mesh=(2, 32))
    for kind in ("overlaid", "symmetric"):
        values = np.array(study.load_coefficients[kind])
        assert np.all(np.diff(values) < 0), "c falls as the strips narrow"
        assert abs(study.difference[kind]) < 3e-3, (kind, study.extrapolation[kind], study.reduced[kind])


def test_width_study_reuses_a_run_it_is_given():
    """A buckle() result at one of the widths is taken as that width's run (reproduce passes the specimen's),
    and gives the same c as a fresh run at that width."""
    given = buckle(180.0, width=1 / 6, mesh=(2, 32), compare=False)
    study = width_sweep(widths=(1 / 6, 1 / 12), mesh=(2, 32), compare=False, computed=(given,))
    assert study.results[0] is given and study.results[1] is not given
    assert study.wall_times_s[0] == given.solver.extra["ccx_wall_time_s"]
    fresh = buckle(180.0, width=1 / 6, mesh=(2, 32), compare=True)  # another reference load, the same modes
    for kind in ("overlaid", "symmetric"):
        assert abs(fresh.lowest(kind).load_coefficient - study.load_coefficients[kind][0]) < 1e-8


@pytest.mark.slow
def test_nonlinear_path_rises_beside_the_reduced_path():
    from symfold.fem.path import trace_path

    # (2, 32) S8R at ω κg = 1/3, imperfection 0.05 h: c(0.05) = 0.977, c(0.1) = 0.990 against the linear 0.97324
    # (docs/fem.md); the reduced path rises from 0.80596 to 0.82363 at δy κg = 0.1, so the shells sit above it by
    # the finite-width offset c_lin − c0 = 0.167, within the imperfection's 0.1 ξ/h and the rise ratio 1.25
    path = trace_path("overlaid", mesh=(2, 32), max_shortening=0.1, increments=20)
    s, c = path.shortening, path.load_coefficient
    assert s[-1] == pytest.approx(0.1) and path.solver.extra["final_time"] == pytest.approx(1.0)
    assert np.all(np.diff(c[s > 0.005]) > 0), "the load rises monotonically along the buckled branch"
    assert 0.0 < c[-1] - path.linear_buckling_load_coefficient < 0.03
    offset = path.linear_buckling_load_coefficient - path.reduced["critical_load_coefficient"]
    for row in path.comparison:
        if row["shortening"] >= 0.05:
            assert abs(row["difference"] - offset) < 0.02, row
    assert np.abs(path.crease[:, 2]).max() > 0.01, "the crease has left the plane (measured 0.022 R at 0.1)"


@pytest.mark.slow
def test_cli_buckle_json_and_plot(tmp_path):
    figure, deck = tmp_path / "modes.png", tmp_path / "deck.inp"
    proc = subprocess.run([sys.executable, "-m", "symfold.cli", "fem", "buckle", "--mesh", "2,32", "--json", "--quiet",
                           "--plot", str(figure), "--deck", str(deck)], check=False, capture_output=True, text=True)
    assert proc.returncode == 0, proc.stderr
    payload = json.loads(proc.stdout)
    assert payload["modes"][0]["kind"] == "overlaid" and payload["half_mesh_check"]["symmetric"]["mesh"] == [2, 16]
    assert figure.stat().st_size > 10000 and deck.read_text().startswith("*HEADING")
    assert set(tmp_path.iterdir()) == {figure, deck}, "no temporary files left beside the outputs"
