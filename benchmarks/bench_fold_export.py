"""Time the ``symfold fold`` pipeline stage by stage at 400 stations × 40 points per generator.

Run: python benchmarks/bench_fold_export.py
Prints one table: each stage's median wall time over repeats (after a warm-up) and its ratio to the
core build of the four configurations (``fold_all``), the baseline that the geometry issue names.
"""
from __future__ import annotations

import shutil
import statistics
import tempfile
import time
from pathlib import Path

from symfold.geometry import export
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


def main():
    rows = []
    for example in ("helical_crease", "sampled_crease"):
        spec = load_spec(EXAMPLES / f"{example}.toml").with_mesh(stations=400, points_per_generator=40)
        crease = spec.crease()
        origamis = fold_all(crease, spec.left_interface, spec.left_outer, spec.right_interface, spec.right_outer,
                            spec.branches, points_per_generator=40)
        results = fold_spec(spec)
        folder = Path(tempfile.mkdtemp())
        stages = {
            "parse spec": lambda: load_spec(EXAMPLES / f"{example}.toml"),
            "build crease (400 stations)": lambda: spec.crease(),
            "fold_all (baseline)": lambda: fold_all(crease, spec.left_interface, spec.left_outer,
                                                    spec.right_interface, spec.right_outer, spec.branches,
                                                    points_per_generator=40),
            "FOLD documents": lambda: [export.fold_document(o) for o in origamis],
            "OBJ + SVG + FOLD files": lambda: write_results(results, folder / "out", figure=False),
            "PNG of the configurations": lambda: export.plot_configurations(origamis, folder / "c.png"),
        }
        times = {name: timed(f, repeats=3 if "PNG" in name or "files" in name else 5) for name, f in stages.items()}
        shutil.rmtree(folder, ignore_errors=True)
        base = times["fold_all (baseline)"]
        for name, value in times.items():
            rows.append((example, len(spec.branches), name, value, value / base))
    print(f"{'spec':<16} {'branches':>8}  {'stage':<28} {'median [ms]':>12} {'ratio to fold_all':>18}")
    for example, count, name, value, ratio in rows:
        print(f"{example:<16} {count:>8}  {name:<28} {1e3 * value:>12.1f} {ratio:>18.2f}")


if __name__ == "__main__":
    main()
