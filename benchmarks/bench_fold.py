"""Time to build all four configurations of a two-strip origami at 400 stations × 40 generator points.

Target (issue): under 50 ms after warm-up. No external baseline is named, so the table gives the
per-part breakdown (interface evaluation, generated-function evaluation, admissible domain, vertex
assembly) and, side by side, building the four configurations one at a time with `fold.fold`
(eight flanks, eight generated-function calls) against `fold.fold_all` (four distinct flanks, one call).

Run: python benchmarks/bench_fold.py [--repeats N]
"""
from __future__ import annotations

import argparse
import os
import statistics
import time

import numpy as np

from symfold.geometry import crease as crease_module
from symfold.geometry import curves, fold

STATIONS = 400
POINTS = 40
TARGET_MS = 50.0


def case_arcs():
    length = 2.0
    left, right = curves.Arc(0.8, length), curves.Arc(-0.6, length)
    crease = crease_module.crease_from_curvature_torsion(lambda s: 1.5 + 0.3 * np.sin(s), lambda s: 0.3 + 0.2 * s,
                                                  length, stations=STATIONS)
    return "arcs + offsets (closed-form rays)", crease, (left, curves.Offset(left, 0.3), right, curves.Offset(right,
                                                                                                              -0.3))


def case_sampled():
    def planar(kg, count=40):
        s = np.linspace(0.0, 2.0, 2001)
        heading = np.concatenate([[0.0], np.cumsum(0.5 * (kg(s[1:]) + kg(s[:-1])) * np.diff(s))])
        xy = np.stack([np.cos(heading), np.sin(heading)], axis=1)
        pts = np.concatenate([[[0.0, 0.0]], np.cumsum(0.5 * (xy[1:] + xy[:-1]) * np.diff(s)[:, None], axis=0)])
        return pts[np.linspace(0, s.size - 1, count).astype(int)]

    left = curves.Sampled(planar(lambda s: 0.5 + 0.25 * s))
    points = planar(lambda s: -0.4 - 0.3 * np.sin(1.5 * s))
    right = curves.Sampled(points * (left.length / curves.Sampled(points).length))

    def outer(c, d):
        s = np.linspace(0.0, c.length, 60)
        return curves.Sampled(c.point(s) + d * c.normal(s))

    crease = crease_module.crease_from_curvature_torsion(lambda s: 1.6 + 0.3 * np.sin(1.3 * s),
                                                  lambda s: 0.4 - 0.3 * s + 0.1 * s**2, left.length, stations=STATIONS)
    return "sampled splines (generic rays)", crease, (left, outer(left, 0.25), right, outer(right, -0.25))


def median_ms(function, repeats):
    function()  # warm-up (builds and caches the mapped CasADi function)
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        function()
        times.append(time.perf_counter() - start)
    median_ms.fastest = 1e3 * min(times)
    return 1e3 * statistics.median(times)


def breakdown(crease, strips, repeats):
    left, left_outer, right, right_outer = strips
    interfaces = {"left": left, "right": right}
    outers = {"left": left_outer, "right": right_outer}
    keys = [(side, sigma, delta) for side in fold.SIDES for sigma, delta in fold.admissible_branch_signs(side)]
    sides = {side: fold.side_data(crease, interfaces[side], side) for side in fold.SIDES}
    batch_args = [(sides[k[0]].geodesic_curvature, sides[k[0]].geodesic_curvature_derivative,
                   sides[k[0]].geodesic_curvature_second_derivative, k[1], k[2]) for k in keys]
    values = fold.station_geometry_batch(crease, batch_args)
    directions = [fold.flank_directions(crease, sides[k[0]], v, k[1]) for k, v in zip(keys, values)]
    domains = [fold.admissible_domain(crease, sides[k[0]], outers[k[0]], d[2], v, interface=interfaces[k[0]])
               for k, v, d in zip(keys, values, directions)]
    parts = {
        "interface evaluation (κg, κg', R, T; 2 sides)": lambda: [fold.side_data(crease, interfaces[s],
                                                                                 s) for s in fold.SIDES],
        "generated-function evaluation (4 flanks, 1 call)": lambda: fold.station_geometry_batch(crease, batch_args),
        "generators g, normals, Rot(±β)T (4 flanks)": lambda: [fold.flank_directions(crease, sides[k[0]], v, k[1])
                                                           for k, v in zip(keys, values)],
        "admissible domain ū, ũ, cut (4 flanks)": lambda: [
            fold.admissible_domain(crease, sides[k[0]], outers[k[0]], d[2], v, interface=interfaces[k[0]])
            for k, v, d in zip(keys, values, directions)],
        "vertex assembly folded + flat (4 flanks)": lambda: [
            fold.assemble_vertices(crease, sides[k[0]], d[0], d[2], dom[2], POINTS)
            for k, d, dom in zip(keys, directions, domains)],
    }
    return {name: median_ms(fn, repeats) for name, fn in parts.items()}


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=30)
    args = parser.parse_args()
    load = os.getloadavg()[0] if hasattr(os, "getloadavg") else float("nan")
    print(f"fold benchmark: {STATIONS} stations x {POINTS} points per generator, 4 configurations, "
          f"median of {args.repeats} after warm-up (1-min load average {load:.2f}, {os.cpu_count()} cpus)\n")
    for make in (case_arcs, case_sampled):
        title, crease, strips = make()
        total = median_ms(lambda: fold.fold_all(crease, *strips, fold.ALL_BRANCHES, POINTS), args.repeats)
        fastest = median_ms.fastest
        naive = median_ms(lambda: [fold.fold(crease, *strips, b, POINTS) for b in fold.ALL_BRANCHES], args.repeats)
        parts = breakdown(crease, strips, args.repeats)
        print(f"## {title}")
        print(f"{'part':52s} {'ms':>9s} {'share':>7s}")
        for name, ms in parts.items():
            print(f"{name:52s} {ms:9.2f} {ms / total:7.1%}")
        print(f"{'sum of parts':52s} {sum(parts.values()):9.2f}")
        print(f"{'fold_all: all four configurations':52s} {total:9.2f}   target {TARGET_MS:.0f} ms: "
              f"{'met' if total < TARGET_MS else 'MISSED'} (ratio {total / TARGET_MS:.2f}; "
              f"fastest run {fastest:.2f} ms)")
        print(f"{'4 x fold (one configuration at a time)':52s} {naive:9.2f}   ratio to fold_all {naive / total:.2f}\n")


if __name__ == "__main__":
    main()
