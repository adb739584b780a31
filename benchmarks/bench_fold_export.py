"""Time the ``symfold fold`` pipeline stage by stage at 400 stations × 40 points per generator.

Run: python benchmarks/bench_fold_export.py [--json FILE]
Prints one table: each stage's median wall time over repeats (after a warm-up) and its ratio to the
core build of the four configurations (``fold_all``), the baseline that the geometry issue names.
Every stage that writes files starts from a fresh ``fold_spec`` (listed on its own, so it can be
subtracted): meshes and FOLD arrays are built once per origami and shared by all its files, as in
``symfold fold``, so reusing one folded result would time only the formatting.
"""
from __future__ import annotations

import argparse
import json
import shutil
import statistics
import tempfile
import time
from pathlib import Path

from symfold.geometry import export, figures, pattern
from symfold.geometry.fold import fold_all
from symfold.geometry.pipeline import fold_spec, write_results
from symfold.geometry.spec import load_spec

EXAMPLES = Path(__file__).resolve().parent.parent / "examples"


def timed(function, repeats=5):
    function()  # warm-up (CasADi map construction, imports, caches)
    samples = []
    for _ in range(repeats):
        start = time.perf_counter()
        function()
        samples.append(time.perf_counter() - start)
    return statistics.median(samples)


def stages(spec, folder):
    crease = spec.crease()
    strips = ((spec.left_interface, spec.left_outer), (spec.right_interface, spec.right_outer))

    def origamis():
        return [r.origami for r in fold_spec(spec).branches]

    return {
        "parse spec": lambda: load_spec(spec.source) if spec.source else None,
        "build crease (400 stations)": lambda: spec.crease(),
        "fold_all (baseline)": lambda: fold_all(crease, spec.left_interface, spec.left_outer, spec.right_interface,
                                                spec.right_outer, spec.branches, points_per_generator=40),
        "fold_spec (fold + reports)": lambda: fold_spec(spec),
        "fold_spec + FOLD documents": lambda: [export.fold_document(o) for o in origamis()],
        "fold_spec + OBJ/SVG/FOLD files": lambda: write_results(fold_spec(spec), folder / "out", figure=False),
        "fold_spec + SVG patterns": lambda: [pattern.write_flat_svg(o, folder / "p.svg") for o in origamis()],
        "fold_spec + PDF patterns (A4)": lambda: [pattern.write_flat_pdf(o, folder / "p.pdf") for o in origamis()],
        "PNG of the configurations": lambda: figures.plot_configurations(
            origamis(), folder / "c.png", unit=spec.length_unit, strips=strips),
    }


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--json", type=Path, default=None, help="also write the table as JSON")
    args = parser.parse_args(argv)
    rows = []
    for example in ("helical_crease", "sampled_crease"):
        spec = load_spec(EXAMPLES / f"{example}.toml").with_mesh(stations=400, points_per_generator=40)
        folder = Path(tempfile.mkdtemp())
        try:
            times = {name: timed(f, repeats=3 if any(k in name for k in ("PNG", "PDF", "files")) else 5)
                     for name, f in stages(spec, folder).items()}
        finally:
            shutil.rmtree(folder, ignore_errors=True)
        base = times["fold_all (baseline)"]
        rows += [{"spec": example, "branches": len(spec.branches), "stage": name, "median_ms": 1e3 * value,
                  "ratio_to_fold_all": value / base} for name, value in times.items()]
    print(f"{'spec':<16} {'branches':>8}  {'stage':<32} {'median [ms]':>12} {'ratio to fold_all':>18}")
    for row in rows:
        print(f"{row['spec']:<16} {row['branches']:>8}  {row['stage']:<32} {row['median_ms']:>12.1f} "
              f"{row['ratio_to_fold_all']:>18.2f}")
    if args.json:
        args.json.write_text(json.dumps(rows, indent=2) + "\n")


if __name__ == "__main__":
    main()
