"""Run every benchmark once, one after another, and keep what each printed: the single run that the
figures in README.md and docs/ are taken from.

    python benchmarks/run_all.py [--out benchmarks/results] [--only bench_fold bench_startup ... reproduce]

Last, ``symfold reproduce`` runs once as a user runs it (timed, whole process), and the README's figures
are copied from that run into docs/figures/.

Each benchmark's output goes to OUT/<name>.txt (and OUT/<name>.json where the script has --json);
OUT/run.json records the date, the machine (cores, load average before the run), the Python, CasADi
and symfold versions, and each script's wall time. Run it on a quiet machine: timings are medians of
repeats inside each script, but a loaded machine shifts all of them.
"""
from __future__ import annotations

import argparse
import json
import os
import platform
import subprocess
import sys
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent

#: script -> extra arguments (those with --json write a machine-readable copy too)
BENCHMARKS = {
    "bench_fold": [],
    "bench_fold_export": ["--json", "{out}/bench_fold_export.json"],
    "bench_buckling": [],
    "bench_path": [],
    "bench_ipopt_order": ["--json", "{out}/bench_ipopt_order.json"],
    "bench_design": ["--json", "{out}/bench_design.json"],
    "bench_bistrip": ["--json", "{out}/bench_bistrip.json"],
    "bench_bistrip_precision": ["--modes", "1,2,3,4,5,6", "--plot", "docs/bistrip_work_precision.png"],
    "profile_bistrip_ipopt": [],
    "bench_bistrip_path": ["--json", "{out}/bench_bistrip_path.json"],
    "bistrip_random_diagnosis": ["--json", "{out}/bistrip_random_diagnosis.json"],
    "bench_fem_threads": ["--json", "{out}/bench_fem_threads.json"],
    "bench_startup": ["--warm", "--json", "{out}/bench_startup.json"],
}


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=Path, default=HERE / "results")
    parser.add_argument("--only", nargs="*", default=None, help="scripts to run (and 'reproduce')")
    parser.add_argument("--figures", type=Path, default=HERE.parent / "docs" / "figures",
                        help="where the README's figures from the reproduction run go")
    args = parser.parse_args()
    args.out.mkdir(parents=True, exist_ok=True)
    import casadi

    import symfold

    record = {"date": time.strftime("%Y-%m-%d %H:%M:%S %Z"), "machine": platform.machine(),
              "cores": os.cpu_count(), "load_average_before": os.getloadavg(), "python": platform.python_version(),
              "casadi": casadi.__version__, "symfold": symfold.__version__, "scripts": {}}
    # as installed (pip writes bytecode at install time): no timed process compiles Python source
    os.environ.pop("PYTHONDONTWRITEBYTECODE", None)
    subprocess.run([sys.executable, "-m", "compileall", "-q"] + [str(HERE.parent / d) for d in
                                                                ("symfold", "generated", "benchmarks")], check=True)
    previous = args.out / "run.json"
    if args.only and previous.exists():  # a partial re-run keeps the other scripts' records
        record["scripts"] = json.loads(previous.read_text()).get("scripts", {})
    for name, extra in BENCHMARKS.items():
        if args.only and name not in args.only:
            continue
        script = HERE / f"{name}.py"
        if not script.exists():
            continue
        argv = [sys.executable, str(script)] + [a.format(out=args.out) for a in extra]
        print(f"== {name}", flush=True)
        load = os.getloadavg()
        start = time.perf_counter()
        done = subprocess.run(argv, capture_output=True, text=True, cwd=HERE.parent)
        seconds = time.perf_counter() - start
        (args.out / f"{name}.txt").write_text(done.stdout + ("\n" + done.stderr if done.returncode else ""))
        record["scripts"][name] = {"seconds": round(seconds, 1), "returncode": done.returncode,
                                   "date": time.strftime("%Y-%m-%d %H:%M:%S %Z"), "load_average_before": load}
        print(done.stdout[-1500:], flush=True)
    if not args.only or "reproduce" in args.only:
        record["scripts"]["reproduce"] = reproduce(args.out, args.figures)
    (args.out / "run.json").write_text(json.dumps(record, indent=2) + "\n")


#: the README's figures (one per capability), copied from the same reproduction run
README_FIGURES = ("geometry/four_configurations.png", "buckling/load_vs_arc_angle.png", "path/load_shortening.png",
                  "bistrip/bistrip_modes.png", "bistrip/bistrip_force_displacement.png", "fem/width_sweep.png")


def reproduce(out: Path, figures: Path) -> dict:
    """``symfold reproduce`` as a user runs it (whole process, timed); the README's figures copied from it."""
    import shutil

    target = out / "reproduction"
    shutil.rmtree(target, ignore_errors=True)
    print("== symfold reproduce", flush=True)
    start = time.perf_counter()
    done = subprocess.run([sys.executable, "-m", "symfold.cli", "reproduce", "--out", str(target)],
                          capture_output=True, text=True, cwd=HERE.parent)
    seconds = time.perf_counter() - start
    (out / "reproduce.txt").write_text(done.stdout + done.stderr)
    print(done.stderr[-800:], flush=True)
    if done.returncode == 0 and figures is not None:
        figures.mkdir(parents=True, exist_ok=True)
        for name in README_FIGURES:
            if (target / name).exists():
                shutil.copyfile(target / name, figures / Path(name).name)
    if done.returncode == 0:
        shutil.copyfile(target / "summary.md", out / "reproduce_summary.md")
    shutil.rmtree(target, ignore_errors=True)
    return {"seconds": round(seconds, 1), "returncode": done.returncode}


if __name__ == "__main__":
    main()
