"""Whole processes a user waits for: every command from a cold start, beside its baseline, as ratios in one run.

    python benchmarks/bench_startup.py [--repeats 5] [--json FILE] [--only NAME ...] [--warm]

Each row is the median wall time of ``--repeats`` fresh processes (imports, set-up, solve, output), and the
median CPU time (user + system) of the same processes: on a loaded machine the wall time says little, the CPU
time is what the process itself costs. The bistrip rows are presets (modes 1, 3, 5 and 6: 12 to 40 intervals;
5 and 6 are the slowest) and two loads of the seeded random set (``bench_bistrip_path.random_loads``: 3, reached
through the flat crossing, and 12, each solved as a user runs ``symfold bistrip --force ...``: the default
tolerance, mesh doubling from 8 intervals).
Baselines: a plain CasADi multiple-shooting script for the overlaid buckling load at 200 intervals
(benchmarks/baselines/multiple_shooting_buckle.py; its c is printed beside symfold's), and the same
path without the fold check (``--no-geometry``). With ``--warm`` the NLP cache (``symfold cache``) is
filled first (``SYMFOLD_CACHE_COMPILE=1`` on one extra run, which compiles; for ``reproduce`` that run
compiles every NLP of the sections, minutes of a C compiler) and the commands are timed again against it;
without it every run uses an empty cache folder (cold). Python bytecode is written
beforehand (``compileall``), as ``pip install`` does, and ``PYTHONDONTWRITEBYTECODE`` is cleared for the
children, so no timed run compiles Python source.
"""
from __future__ import annotations

import argparse
import json
import os
import resource
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from bench_bistrip_path import random_loads

ROOT = Path(__file__).resolve().parents[1]
SYMFOLD = [sys.executable, "-m", "symfold.cli"]
#: the loads of the seeded random set timed as whole processes
RANDOM_LOADS = (3, 12)


def random_load(k: int) -> list[str]:
    force, ends = random_loads(40)[k]
    return ["bistrip", "--force=" + ",".join(repr(float(v)) for v in force), "--torsion-ends", ends, "--json"]


def commands(out: Path) -> dict:
    return {
        "buckle": SYMFOLD + ["buckle", "--mode", "overlaid", "--json"],
        "naive multiple shooting (200 intervals)": [sys.executable, str(ROOT / "benchmarks" / "baselines" /
                                                                         "multiple_shooting_buckle.py")],
        "path --steps 100": SYMFOLD + ["path", "--mode", "overlaid", "--steps", "100", "--json", "--quiet"],
        "path --steps 100 --no-geometry": SYMFOLD + ["path", "--mode", "overlaid", "--steps", "100", "--json",
                                                     "--quiet", "--no-geometry"],
        "fold helical_crease": SYMFOLD + ["fold", str(ROOT / "examples" / "helical_crease.toml"), "--out",
                                          str(out / "fold"), "--json"],
        "bistrip --mode 1": SYMFOLD + ["bistrip", "--mode", "1", "--json"],
        **{f"bistrip --mode {m}": SYMFOLD + ["bistrip", "--mode", str(m), "--json"] for m in (3, 5, 6)},
        **{f"bistrip random load {k}": SYMFOLD + random_load(k) for k in RANDOM_LOADS},
        "reproduce": SYMFOLD + ["reproduce", "--out", str(out / "reproduction"), "--quiet", "--json"],
    }


def _children_cpu() -> float:
    usage = resource.getrusage(resource.RUSAGE_CHILDREN)
    return usage.ru_utime + usage.ru_stime


def run(argv, env, repeats):
    """(median wall, fastest wall, the last output, every run's CPU time user + system) of ``repeats`` runs."""
    times, cpu, output = [], [], None
    for _ in range(repeats):
        start, start_cpu = time.perf_counter(), _children_cpu()
        done = subprocess.run(argv, capture_output=True, text=True, env=env, cwd=ROOT)
        times.append(time.perf_counter() - start)
        cpu.append(_children_cpu() - start_cpu)
        if done.returncode != 0:
            raise SystemExit(f"{' '.join(argv)} failed ({done.returncode}): {done.stderr[-500:]}")
        output = done.stdout
    return statistics.median(times), min(times), output, cpu


def _compiled(cache: Path) -> dict:
    """How many NLP libraries the cache holds so far, and their size."""
    libraries = list(cache.glob("*.so")) if cache.is_dir() else []
    return {"count": len(libraries), "megabytes": round(sum(p.stat().st_size for p in libraries) / 1e6, 1)}


def load_coefficient(text):
    try:
        data = json.loads(text.strip().splitlines()[-1] if text.strip().startswith("{\"load") else text)
    except (ValueError, IndexError):
        return None
    return data.get("load_coefficient")


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=5)
    parser.add_argument("--json", type=Path, default=None, help="also write the table as JSON")
    parser.add_argument("--only", nargs="*", default=None, help="rows whose name starts with these words")
    parser.add_argument("--warm", action="store_true", help="also time against a filled NLP cache")
    args = parser.parse_args()
    out = Path(tempfile.mkdtemp(prefix="symfold-bench-"))
    cache = out / "cache"
    env = dict(os.environ, SYMFOLD_CACHE_DIR=str(cache), PYTHONHASHSEED="0")
    # as installed: pip writes every module's bytecode at install time, so no run compiles Python source
    env.pop("PYTHONDONTWRITEBYTECODE", None)
    sources = [str(ROOT / folder) for folder in ("symfold", "generated", "benchmarks")]
    subprocess.run([sys.executable, "-m", "compileall", "-q", *sources], env=env, check=True)
    rows = {}
    chosen = {name: argv for name, argv in commands(out).items()
              if not args.only or any(name.startswith(word) for word in args.only)}
    for name, argv in chosen.items():
        median, fastest, text, cpu = run(argv, env, args.repeats)
        rows[name] = {"cold_median_s": median, "cold_fastest_s": fastest, "cold_cpu_median_s": statistics.median(cpu),
                      "cold_cpu_s": cpu, "load_coefficient": load_coefficient(text),
                      "load_average_after": os.getloadavg()}
        print(f"{name:42s} {median:7.3f} s (fastest {fastest:.3f} s); CPU median {statistics.median(cpu):.3f} s "
              f"({', '.join(f'{v:.2f}' for v in cpu)})", flush=True)
    if args.warm:
        warm_env = dict(env, SYMFOLD_CACHE_COMPILE="1")
        for name, argv in chosen.items():
            if name.startswith(("buckle", "bistrip", "path", "reproduce")):  # (fold builds no NLP)
                start = time.perf_counter()
                subprocess.run(argv, capture_output=True, env=warm_env, cwd=ROOT)
                rows[name]["compile_run_s"] = time.perf_counter() - start
                rows[name]["compiled_nlps"] = _compiled(cache)
                median, fastest, _, cpu = run(argv, env, args.repeats)
                rows[name].update(warm_median_s=median, warm_fastest_s=fastest,
                                  warm_cpu_median_s=statistics.median(cpu))
                print(f"{name:42s} {median:7.3f} s warm (compiling run {rows[name]['compile_run_s']:.1f} s)")
    print()
    print("| command | cold median (s) | cold CPU median (s) | warm median (s) | ratio |")
    print("|---|---|---|---|---|")
    baselines = {"buckle": "naive multiple shooting (200 intervals)",
                 "path --steps 100": "path --steps 100 --no-geometry"}
    for name, row in rows.items():
        ratio = ""
        if name in baselines and baselines[name] in rows:
            ratio = f"{row['cold_median_s'] / rows[baselines[name]]['cold_median_s']:.2f}× {baselines[name]}"
        warm = f"{row['warm_median_s']:.3f}" if "warm_median_s" in row else ""
        print(f"| {name} | {row['cold_median_s']:.3f} | {row['cold_cpu_median_s']:.3f} | {warm} | {ratio} |")
    for name in ("buckle", "naive multiple shooting (200 intervals)"):
        if name in rows and rows[name]["load_coefficient"] is not None:
            print(f"{name}: c = {rows[name]['load_coefficient']:.8f}")
    if args.json:
        args.json.write_text(json.dumps(rows, indent=2) + "\n")


if __name__ == "__main__":
    main()
