"""Sweep throughput: `symfold sweep` against a shell loop of `symfold buckle` and `critical_load` without reuse.

Run: python benchmarks/bench_sweep.py [--aspects N] [--loads N] [--workers 0,1,2] [--big N]
     [--big-workers 0,1,2] [--shell-points N] [--repeats N] [--cli] [--json FILE]

Buckling: the half ellipse (semi-axes 50 mm and aspect x 50 mm, examples/sweep_buckle_ellipse.toml) at N
aspects from 0.5 to 2 x the overlaid and symmetric modes, tol 1e-6, timed four ways in one run:
  shell     one `symfold buckle --curve FILE --mode M --tol 1e-6 --json` process per point
  no reuse  critical_load per point in this process, every CasADi transcription, solver and KKT function
            built afresh for each point (the caches cleared, as bench_buckling.py's cold runs)
  sweep     run_sweep serially (--workers 0) and on LocalClusters of the given worker counts (the cluster's
            start-up included); the loads are checked against a 64-interval reference and the no-reuse loop
Bistrip: N pinned loads P = k/N x --max-load (default 0.9), one chain, one sweep: time / N, warm-started
(each load from the previous solution) and with warm_start = false; loads that differ beyond both bounds listed.
The issue's targets are 200 buckling points and 40 loads; the defaults are smaller (a shared machine).
"""
from __future__ import annotations

import argparse
import json
import resource
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

from symfold.mechanics import buckling, crease_nlp
from symfold.mechanics.reference_curve import parse_curve
from symfold.numerics import sparse_lu
from symfold.numerics.strategy import Collocation, SolverOptions
from symfold.sweep import run_sweep
from symfold.sweep.targets import half_ellipse

MODES = ("overlaid", "symmetric")
TOL = 1e-6
REFERENCE_NODES = 64



def clear_caches():
    crease_nlp._transcription.cache_clear()
    crease_nlp.parametric_solver.cache_clear()
    crease_nlp._KKT_ASSEMBLY.clear()
    sparse_lu._ORDERS.clear()


def toml_of(table: dict) -> str:
    points = ", ".join(f"[{x!r}, {y!r}]" for x, y in table["curve"]["points"])
    return (f'title = "{table["title"]}"\nlength_unit = "mm"\n[curve]\ntype = "sampled"\n'
            f"points = [{points}]\n")


def buckling_rows(aspects, workers, folder: Path) -> dict:
    points = [(mode, float(a)) for mode in MODES for a in aspects]
    out = {"points": len(points)}
    curves = {}
    for _, aspect in points:
        path = folder / f"ellipse_{aspect:g}.toml"
        path.write_text(toml_of(half_ellipse(aspect)))
        curves[aspect] = path
    start, children = time.perf_counter(), _children_cpu()
    for mode, aspect in points:
        subprocess.run([sys.executable, "-m", "symfold.cli", "buckle", "--curve", str(curves[aspect]), "--mode", mode,
                        "--tol", str(TOL), "--json"], check=True, capture_output=True)
    out["shell_s"], out["shell_cpu_s"] = time.perf_counter() - start, _children_cpu() - children
    start, cpu = time.perf_counter(), time.process_time()
    alone = []
    for mode, aspect in points:
        clear_caches()
        alone.append(buckling.critical_load(mode, curve=parse_curve(half_ellipse(aspect)),
                                            solver=SolverOptions(tol=TOL)))
    out["no_reuse_s"], out["no_reuse_cpu_s"] = time.perf_counter() - start, time.process_time() - cpu
    loads = [r.load_coefficient for r in alone]
    # the fine-mesh reference (64 intervals, its error estimated from 16 and 32) the bounds are checked against
    reference = [buckling.critical_load(mode, curve=parse_curve(half_ellipse(aspect)),
                                        collocation=Collocation(intervals=REFERENCE_NODES),
                                        solver=SolverOptions(tol=1e-8)) for mode, aspect in points]
    out["reference_error_max"] = max(r.load_coefficient_error for r in reference)
    exact = np.array([r.load_coefficient for r in reference])
    reference_bars = np.array([r.load_coefficient_error for r in reference])
    out["no_reuse_outside_bound"] = int(np.sum(np.abs(np.array(loads) - exact)
                                               > np.array([r.load_coefficient_error for r in alone]) + reference_bars))
    clear_caches()
    sweep = {"target": "buckle", "options": {"tol": TOL}, "grid": {"mode": list(MODES),
                                                                    "ellipse_aspect": [float(a) for a in aspects]}}
    for count in workers:
        start, cpu = time.perf_counter(), time.process_time()
        result = run_sweep(sweep, folder / f"sweep_{count}", workers=count, figures=False)
        out[f"sweep_{count}_s"] = time.perf_counter() - start
        if count == 0:  # in this process: its CPU time is the sweep's
            out["sweep_0_cpu_s"] = time.process_time() - cpu
        swept = np.array([r["outputs"]["load_coefficient"] for r in result.rows])
        bars = np.array([r["errors"]["load_coefficient_error"] for r in result.rows])
        bars_alone = np.array([r.load_coefficient_error for r in alone])
        out[f"sweep_{count}_max_difference"] = float(np.max(np.abs(swept - np.array(loads))))
        out[f"sweep_{count}_beyond_both_bounds"] = int(np.sum(np.abs(swept - np.array(loads)) > bars + bars_alone))
        out[f"sweep_{count}_outside_bound"] = int(np.sum(np.abs(swept - exact) > bars + reference_bars))
        out[f"sweep_{count}_max_error"] = float(np.max(np.abs(swept - exact)))
        if count == workers[0]:
            out["table"] = [(mode, aspect, c, bar_alone, float(s), float(b), float(e))
                            for (mode, aspect), c, bar_alone, s, b, e in zip(points, loads, bars_alone, swept,
                                                                               bars, exact)]
    return out


def sweep_toml(aspects) -> str:
    values = ", ".join(repr(float(a)) for a in aspects)
    return (f'title = "bench: half ellipse aspect x mode"\ntarget = "buckle"\nchain = 8\n[options]\ntol = {TOL!r}\n'
            f'[grid]\nmode = ["overlaid", "symmetric"]\nellipse_aspect = [{values}]\n')


def big_sweep(aspects, folder: Path, workers=(0,), shell_points: int = 0, repeats: int = 1,
              cli: bool = False) -> dict:
    """The sweep over many points (the issue's 200) serially and on LocalClusters of the given worker counts
    (the cluster's start-up and its workers' imports and NLP builds included), and, in the same run, a shell
    loop of `symfold buckle` over ``shell_points`` of those points spread evenly (per point: the loop's
    throughput, which a loop over all of them would have). ``repeats`` > 1: the whole set that many times,
    interleaved (sweeps, then the shell loop, then again), each figure the median of its repeats, so that a
    slow spell of a shared machine moves a median less than one run. ``cli``: also, in each repeat, the whole
    command `symfold sweep SWEEP.toml --out DIR --no-figures --quiet --json` in a fresh process (its Python
    start, imports and Dask's included: the shell loop's terms)."""
    points = [(mode, float(a)) for mode in MODES for a in aspects]
    sweep = {"target": "buckle", "options": {"tol": TOL}, "grid": {"mode": list(MODES),
                                                                    "ellipse_aspect": [float(a) for a in aspects]}}
    out = {"points": len(points), "repeats": repeats, "runs": {}}
    chosen = [points[k] for k in np.linspace(0, len(points) - 1, shell_points).round().astype(int)] \
        if shell_points else []
    walls, cpus, shell_walls, shell_cpus = {c: [] for c in workers}, {c: [] for c in workers}, [], []
    cli_walls = []
    for repeat in range(repeats):
        for count in workers:
            clear_caches()
            start, cpu = time.perf_counter(), time.process_time()
            result = run_sweep(sweep, folder / f"big_{count}_{repeat}", workers=count, figures=False)
            walls[count].append(time.perf_counter() - start)
            cpus[count].append(time.process_time() - cpu)
            loads = [r["outputs"].get("load_coefficient") for r in result.rows]
            run = out["runs"].setdefault(count, {"failed": result.failed, "workers": result.workers,
                                                 "tolerance_met": sum(bool(r["tolerance_met"]) for r in result.rows),
                                                 "loads": loads, "same_every_repeat": True})
            run["same_every_repeat"] &= loads == run["loads"]
        if cli:
            toml = folder / "big_sweep.toml"
            toml.write_text(sweep_toml(aspects))
            start = time.perf_counter()
            subprocess.run([sys.executable, "-m", "symfold.cli", "sweep", str(toml), "--out",
                            str(folder / f"big_cli_{repeat}"), "--no-figures", "--quiet", "--json"], check=True,
                           capture_output=True)
            cli_walls.append(time.perf_counter() - start)
        if chosen:
            start, children = time.perf_counter(), _children_cpu()
            for mode, aspect in chosen:
                path = folder / f"big_ellipse_{aspect!r}.toml"
                path.write_text(toml_of(half_ellipse(aspect)))
                subprocess.run([sys.executable, "-m", "symfold.cli", "buckle", "--curve", str(path), "--mode", mode,
                                "--tol", str(TOL), "--json"], check=True, capture_output=True)
            shell_walls.append((time.perf_counter() - start) / shell_points)
            shell_cpus.append((_children_cpu() - children) / shell_points)
    for count in workers:
        run = out["runs"][count]
        run.update({"wall_s": float(np.median(walls[count])), "wall_s_each": walls[count]})
        if count == 0:  # in this process: its CPU time is the sweep's
            cpu = float(np.median(cpus[count]))
            run.update({"cpu_s": cpu, "cpu_per_point_s": cpu / len(points)})
    first = out["runs"][workers[0]]["loads"]
    out["same_table"] = all(run["loads"] == first and run["same_every_repeat"] for run in out["runs"].values())
    if cli:
        out["cli"] = {"wall_s": float(np.median(cli_walls)), "wall_s_each": cli_walls}
    if chosen:
        out["shell"] = {"points": shell_points, "wall_per_point_s": float(np.median(shell_walls)),
                        "cpu_per_point_s": float(np.median(shell_cpus)), "wall_per_point_s_each": shell_walls}
    return out


def profile_reused(points: int = 6) -> dict:
    """cProfile of ``points`` chained overlaid points near aspect 1 (after one that builds the meshes): the
    shares of IPOPT's and the CasADi functions' calls, the KKT steps (the bound's solver part), the splines."""
    import cProfile
    import pstats

    from symfold.sweep.targets import Buckle

    state = {}
    Buckle.solve({"mode": "overlaid", "ellipse_aspect": 0.9, "tol": TOL}, state=state)
    profile, cpu = cProfile.Profile(), time.process_time()
    profile.enable()
    for aspect in np.linspace(0.95, 1.2, points):
        Buckle.solve({"mode": "overlaid", "ellipse_aspect": float(aspect), "tol": TOL}, state=state)
    profile.disable()
    cpu = time.process_time() - cpu
    stats = pstats.Stats(profile).stats  # {(file, line, name): (calls, primitive, tottime, cumtime, callers)}

    def share(name, cumulative=False):
        return sum(v[3 if cumulative else 2] for k, v in stats.items() if k[2] == name) / profile_total(stats)

    return {"points": points, "cpu_per_point_s": cpu / points,
            "casadi_calls": share("<built-in method casadi._casadi.Function_call>")
            + share("call"),  # and buffers.call, whose own time is the buffer's evaluation (IPOPT, KKT assembly)
            "kkt_steps": share("_multiplier_step", cumulative=True),
            "splines": share("<built-in method scipy.interpolate._dierckx.evaluate_spline>")}


def profile_total(stats) -> float:
    return sum(v[2] for v in stats.values())


def bistrip_rows(loads: int, folder: Path, max_load: float) -> dict:
    """The load sweep warm-started (each load from the previous one's solution) and with warm_start = false."""
    out = {"loads": loads, "max_load": max_load}
    rows = {}
    for warm in (True, False):
        sweep = {"target": "bistrip", "chain": max(1, loads), "options": {"ends": "pinned"}, "warm_start": warm,
                 "grid": {"load": [max_load * k / loads for k in range(1, loads + 1)]}}
        start, cpu = time.perf_counter(), time.process_time()
        result = run_sweep(sweep, folder / f"bistrip_{warm}", workers=0, figures=False)
        total, cpu = time.perf_counter() - start, time.process_time() - cpu
        slow = sorted(result.rows, key=lambda r: -(r["time_s"] or 0))[:3]
        name = "warm" if warm else "alone"
        out[name] = {"total_s": total, "per_load_s": total / loads, "cpu_per_load_s": cpu / loads,
                     "failed": result.failed, "slowest": [(r["inputs"]["load"], r["time_s"], r["error"]) for r in slow]}
        rows[name] = result.rows
    differ = [(w["inputs"]["load"], w["outputs"]["curvature_max"], a["outputs"]["curvature_max"])
              for w, a in zip(rows["warm"], rows["alone"])
              if abs(w["outputs"]["curvature_max"] - a["outputs"]["curvature_max"])
              > w["errors"]["field_error"] + a["errors"]["field_error"]]
    out["beyond_both_bounds"] = differ
    return out


def _children_cpu() -> float:
    usage = resource.getrusage(resource.RUSAGE_CHILDREN)
    return usage.ru_utime + usage.ru_stime


def print_buckling(b: dict, workers) -> None:
    print(f"buckling sweep, {b['points']} points (ellipse aspect x {len(MODES)} modes, tol {TOL:g}):")
    print(f"  shell loop of `symfold buckle`   {b['shell_s']:8.2f} s  {b['points'] / b['shell_s']:6.2f} points/s")
    print(f"  critical_load, no reuse          {b['no_reuse_s']:8.2f} s  {b['points'] / b['no_reuse_s']:6.2f} points/s")
    for count in workers:
        t = b[f"sweep_{count}_s"]
        print(f"  sweep, {'serial' if count == 0 else f'{count} workers':10s}             {t:8.2f} s  "
              f"{b['points'] / t:6.2f} points/s  x{b['shell_s'] / t:5.1f} shell  x{b['no_reuse_s'] / t:5.1f} no reuse"
              f"  (max |c - c_no_reuse| {b[f'sweep_{count}_max_difference']:.1e}, beyond both bounds "
              f"{b[f'sweep_{count}_beyond_both_bounds']}; max |c - c_64| {b[f'sweep_{count}_max_error']:.1e}, "
              f"beyond its and the reference's bounds {b[f'sweep_{count}_outside_bound']})")
    print(f"  no reuse: {b['no_reuse_outside_bound']} of {b['points']} points farther from the 64-interval reference "
          f"(bound at most {b['reference_error_max']:.1e}) than their bound and the reference's")
    for row in b.get("table", []):
        print("    {} {:.4f}: alone {:.9f} ± {:.1e}, sweep {:.9f} ± {:.1e}, 64 intervals {:.9f}".format(*row))
    if "sweep_0_cpu_s" in b:
        print(f"  CPU seconds (contention-free): shell {b['shell_cpu_s']:.2f}, no reuse {b['no_reuse_cpu_s']:.2f}, "
              f"serial sweep {b['sweep_0_cpu_s']:.2f}: x{b['shell_cpu_s'] / b['sweep_0_cpu_s']:.1f} shell, "
              f"x{b['no_reuse_cpu_s'] / b['sweep_0_cpu_s']:.1f} no reuse")


def print_big(g: dict, small: dict | None) -> None:
    shell = g.get("shell")
    repeats = g.get("repeats", 1)
    print(f"big sweep, {g['points']} points (same table on every run: {g['same_table']})"
          + (f", medians of {repeats} interleaved repeats:" if repeats > 1 else ":"))
    for count, run in g["runs"].items():
        rate = g["points"] / run["wall_s"]
        line = (f"  {'serial' if int(count) == 0 else f'{count} workers':10s} {run['wall_s']:7.1f} s wall  "
                f"{rate:6.2f} points/s  ({run['failed']} failed, {run['tolerance_met']} met tol)")
        if "cpu_s" in run:
            line += f"  {run['cpu_s']:.1f} s CPU, {run['cpu_per_point_s']:.3f} CPU s a point"
        if shell:
            line += f"  throughput x{shell['wall_per_point_s'] * rate:.1f} the shell loop"
        if repeats > 1:
            line += "  (each: " + ", ".join(f"{w:.1f}" for w in run["wall_s_each"]) + " s"
            if shell:  # each repeat's ratio: its sweep against its own shell loop
                line += "; x" + ", x".join(f"{shell_wall * g['points'] / w:.1f}" for w, shell_wall in
                                          zip(run["wall_s_each"], shell["wall_per_point_s_each"]))
            line += ")"
        print(line)
    command = g.get("cli")
    if command:
        rate = g["points"] / command["wall_s"]
        line = (f"  `symfold sweep` command (default workers, a fresh process) {command['wall_s']:7.1f} s wall  "
                f"{rate:6.2f} points/s")
        if shell:
            line += f"  throughput x{shell['wall_per_point_s'] * rate:.1f} the shell loop"
        if repeats > 1:
            line += "  (each: " + ", ".join(f"{w:.1f}" for w in command["wall_s_each"]) + " s"
            if shell:
                line += "; x" + ", x".join(f"{shell_wall * g['points'] / w:.1f}" for w, shell_wall in
                                          zip(command["wall_s_each"], shell["wall_per_point_s_each"]))
            line += ")"
        print(line)
    if shell:
        print(f"  shell loop over {shell['points']} of the points: {shell['wall_per_point_s']:.3f} s wall, "
              f"{shell['cpu_per_point_s']:.3f} s CPU a point"
              + (" (each: " + ", ".join(f"{w:.3f}" for w in shell["wall_per_point_s_each"]) + " s)"
                 if repeats > 1 else ""))
        serial = g["runs"].get(0) or g["runs"].get("0")
        if serial:
            print(f"  CPU per point: shell / serial sweep x{shell['cpu_per_point_s'] / serial['cpu_per_point_s']:.1f}")
    if small and (g["runs"].get(0) or g["runs"].get("0")):
        serial = g["runs"].get(0) or g["runs"].get("0")
        alone = small["no_reuse_cpu_s"] / small["points"]
        print(f"  against the small run's no-reuse loop ({alone:.3f} CPU s a point): "
              f"x{alone / serial['cpu_per_point_s']:.1f}")


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--aspects", type=int, default=5)
    parser.add_argument("--loads", type=int, default=40)
    parser.add_argument("--max-load", type=float, default=0.9,
                        help="the largest load P (from 0.95 on a load takes 25-27 IPOPT iterations and 3-11 s, "
                             "measured)")
    parser.add_argument("--workers", default="0,1,2", help="comma-separated worker counts (0: serial)")
    parser.add_argument("--profile", action="store_true", help="also profile reused (chained) buckling points")
    parser.add_argument("--big", type=int, default=0,
                        help="also the serial sweep alone over this many aspects (2 x points; 100: the issue's 200)")
    parser.add_argument("--big-workers", default="0",
                        help="comma-separated worker counts of the big sweep (0: serial), e.g. 0,1,2")
    parser.add_argument("--cli", action="store_true",
                        help="also the big sweep as one `symfold sweep` command in a fresh process, each repeat")
    parser.add_argument("--repeats", type=int, default=1,
                        help="the big sweep's runs and shell loop this many times, interleaved; medians reported")
    parser.add_argument("--shell-points", type=int, default=0,
                        help="also a shell loop of `symfold buckle` over this many of the big sweep's points")
    parser.add_argument("--json", type=Path, default=None)
    args = parser.parse_args()
    workers = [int(w) for w in args.workers.split(",")]
    with tempfile.TemporaryDirectory() as tmp:
        report = {"buckling": buckling_rows(np.linspace(0.5, 2.0, args.aspects), workers, Path(tmp))
                  if args.aspects else None,
                  "bistrip": bistrip_rows(args.loads, Path(tmp), args.max_load) if args.loads else None}
        if args.big:
            report["big"] = big_sweep(np.linspace(0.5, 2.0, args.big), Path(tmp),
                                      [int(w) for w in args.big_workers.split(",")], args.shell_points,
                                      args.repeats, args.cli)
        if args.profile:
            report["profile"] = profile_reused()
            f = report["profile"]
            print(f"profile of {f['points']} reused overlaid points: {f['cpu_per_point_s']:.3f} CPU s a point "
                  f"(profiled); "
                  f"CasADi calls (IPOPT, KKT assembly) {f['casadi_calls']:.0%}, KKT steps {f['kkt_steps']:.0%}, "
                  f"splines {f['splines']:.0%}")

    if report["buckling"]:
        print_buckling(report["buckling"], workers)
    s = report["bistrip"]
    for name in ("warm", "alone") if s else ():
        r = s[name]
        print(f"bistrip sweep ({name}), {s['loads']} pinned loads to P = {s['max_load']:g}: {r['total_s']:.2f} s, "
              f"{r['per_load_s']:.3f} s a load ({r['cpu_per_load_s']:.3f} CPU s; {r['failed']} failed); "
              f"slowest {r['slowest']}")
    if s:
        print(f"  loads whose max curvature differs beyond both bounds (load, warm, alone): {s['beyond_both_bounds']}")

    if report.get("big"):
        print_big(report["big"], report["buckling"])
    if args.json:
        args.json.write_text(json.dumps(report, indent=2))



if __name__ == "__main__":
    main()
