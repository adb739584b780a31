"""The fem and design sweep targets: one small point each, as the commands give it."""
import shutil
from pathlib import Path

import pytest

from symfold.sweep import load_sweep, parse_sweep, run_sweep

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"


def test_design_sweep_meets_each_target(tmp_path):
    data = {"target": "design", "options": {"goal": "design_target_arc.toml"}, "grid": {"target": [0.9]}}
    row = run_sweep(parse_sweep(data, base_dir=EXAMPLES), tmp_path, workers=0, figures=False).rows[0]
    assert row["error"] is None and row["status"] == "converged" and row["tolerance_met"]
    # the target replaced the goal's 0.85: met within the forward solve's bound and the goal's tol 1e-6
    assert abs(row["outputs"]["achieved"] - 0.9) <= 1e-6 + row["errors"]["load_coefficient_error"]
    assert 150.0 < row["outputs"]["turning_deg"] < 173.85  # a higher c than 0.85 (173.85°) needs a flatter arc


def test_design_sweep_without_a_goal_is_a_row_naming_it(tmp_path):
    row = run_sweep({"target": "design", "grid": {"target": [0.9]}}, tmp_path, workers=0, figures=False).rows[0]
    assert row["status"] == "input_error" and "goal" in row["error"]


@pytest.mark.skipif(shutil.which("ccx") is None, reason="CalculiX (ccx) is not installed")
def test_fem_sweep_gives_the_shell_and_reduced_loads(tmp_path):
    from symfold import fem

    data = {"target": "fem", "options": {"mesh": [4, 48]}, "grid": {"width": [0.25]}}
    row = run_sweep(data, tmp_path, workers=0, figures=False).rows[0]
    assert row["error"] is None and row["tolerance_met"]
    direct = fem.buckle(180.0, width=0.25, mesh=(4, 48))
    assert row["outputs"]["overlaid_load_coefficient"] == direct.lowest("overlaid").load_coefficient
    assert row["outputs"]["reduced_overlaid_load_coefficient"] == direct.reduced["overlaid"]


def test_the_examples_parse():
    for name in ("sweep_fem_width.toml", "sweep_design_targets.toml"):
        spec = load_sweep(EXAMPLES / name)
        assert len(spec.points) == 3 and spec.target in name
