"""Curvature fields of shell modes (symfold.fem.mode_fields): exact on known surfaces, and the measured
end layer of the symmetric mode that the developable finite-width model misses (docs/buckling.md)."""
import math
import shutil
from types import SimpleNamespace

import numpy as np
import pytest

from symfold.errors import SpecError
from symfold.fem.mesh import origami_mesh
from symfold.fem.mode_fields import against_model, mode_fields
from symfold.numerics.strategy import Collocation, SolverOptions

WIDTH = 1 / 3


def _fields(w_of, across=4, along=64):
    grid = origami_mesh(1.0, 180.0, WIDTH, across, along, "S8R")
    xyz = grid.xyz[: grid.strip_nodes]
    r, phi = np.hypot(xyz[:, 0], xyz[:, 1]), np.arctan2(xyz[:, 0], xyz[:, 1])
    u = np.zeros_like(xyz)
    u[:, 2] = w_of(r, phi)
    return mode_fields(xyz, u, "test", 1.0, 1.0, 180.0, WIDTH, (across, along))


def test_a_cone_is_developable_with_the_wunderlich_width_factor():
    # w = R − r: rulings radial, κ1 = 1/r, κ2 = 0; across the flank ∫κ1² r dr/(ω κ1(R)²) = −log(1 − w)/w
    f = _fields(lambda r, phi: 1.0 - r)
    assert f.non_developable_share < 1e-20 and f.in_plane_share == 0.0
    assert np.allclose(f.far_edge_ratio, 1 / (1 - WIDTH), rtol=1e-9)
    # Simpson over 4 intervals: 1.5e-5 relative on this integrand
    assert np.allclose(f.width_factor, -math.log(1 - WIDTH) / WIDTH, rtol=5e-5)
    assert np.allclose(np.abs(f.cot_beta), 0.0, atol=1e-9) and np.allclose(f.normal_curvature, -1.0)


def test_a_cone_beside_a_model_with_radial_rulings_agrees():
    # t = t' = 0: the model's crossing ratio (generated, eq:threshold) is a = w, its width factor −log(1 − w)/w
    f = _fields(lambda r, phi: 1.0 - r)
    s = np.linspace(0.0, math.pi, 24)
    g = against_model(f, SimpleNamespace(s=s, generator_cot_beta=0 * s, normal_curvature=1 + 0 * s))
    assert np.allclose(g.model_width_factor, -math.log(1 - WIDTH) / WIDTH, rtol=1e-12)
    assert g.end_layer == 0.0 and g.energy_ratio == pytest.approx(1.0, abs=5e-5)
    assert np.allclose(g.model_normal_curvature, -1.0)


def test_a_twisted_flank_is_not_developable():
    # w = (R − r) cos φ: det ∇∇w = −(R sin φ / r²)² ≠ 0; at the apex the hoop curvature is −1/r − (R − r)/r²
    f = _fields(lambda r, phi: (1.0 - r) * np.cos(phi))
    assert f.non_developable_share > 0.1
    apex = len(f.s) // 2
    r = 1 - WIDTH
    assert f.far_edge_ratio[apex] == pytest.approx((1 / r + (1 - r) / r**2), rel=1e-6)


@pytest.mark.slow
@pytest.mark.skipif(shutil.which("ccx") is None, reason="CalculiX (ccx) is not on PATH")
def test_the_symmetric_shell_unbends_its_flanks_at_the_free_ends():
    # S8R 4 × 64, ω κg = 1/3, ν = 0. The developable model bends the whole flank up to the radial end line
    # (width factor 1.154 there); the shell's end lines are free: its width factor falls to 0.17 at the end,
    # and in the symmetric mode κn stays near its maximum there, so the end layer carries energy.
    from symfold import fem

    result = fem.buckle(180.0, width=WIDTH, compare=False)
    fields = {}
    for mode, (xyz, u_a, _) in zip(result.modes, result.shapes):
        fields.setdefault(mode.kind, mode_fields(xyz, u_a, mode.kind, mode.load_coefficient, 1.0, 180.0, WIDTH,
                                                 result.mesh))
    symmetric, overlaid = fields["symmetric"], fields["overlaid"]
    apex = len(symmetric.s) // 2
    assert symmetric.in_plane_share < 1e-12  # a flat sheet's linear mode does not stretch
    from symfold.mechanics.buckling import critical_load

    model = against_model(symmetric,
                          critical_load("symmetric", width=WIDTH, collocation=Collocation(intervals=16),
                                        solver=SolverOptions(estimate_error=False)))
    assert symmetric.width_factor[apex] == pytest.approx(model.model_width_factor[apex], rel=0.03)  # interior
    assert model.model_width_factor[0] > 4 * symmetric.width_factor[0]  # 1.154 against 0.17
    assert model.energy_ratio_end_part > 0.7  # 0.85: the model's extra energy sits at the ends
    assert max(symmetric.width_factor[0], symmetric.width_factor[-1]) < 0.3
    assert min(abs(symmetric.normal_curvature[0]), abs(symmetric.normal_curvature[-1])) > 0.8
    assert symmetric.end_share > max(0.6, 2.5 * symmetric.end_area_share)  # κ2 sits in the end bands
    assert symmetric.end_non_developable_share > 3 * symmetric.non_developable_share  # 6.6 % against 1.3 %
    assert max(abs(overlaid.normal_curvature[0]), abs(overlaid.normal_curvature[-1])) < 0.15


def test_a_mesh_that_does_not_match_the_nodes_is_refused():
    grid = origami_mesh(1.0, 180.0, WIDTH, 4, 64, "S8R")
    xyz = grid.xyz[: grid.strip_nodes]
    with pytest.raises(SpecError, match="mesh"):
        mode_fields(xyz, np.zeros_like(xyz), "test", 1.0, 1.0, 180.0, WIDTH, (4, 50))
