"""Run every benchmark once, one after another, and keep what each printed: the single run that the
figures in README.md and docs/ are taken from.

    python benchmarks/run_all.py [--out benchmarks/results] [--only bench_fold bench_startup ...]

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
    "bench_bistrip": ["--json", "{out}/bench_bistrip.json"],
    "bench_bistrip_precision": [],
    "profile_bistrip_ipopt": [],
    "bench_bistrip_path": ["--json", "{out}/bench_bistrip_path.json"],
    "bench_startup": ["--json", "{out}/bench_startup.json"],
}


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=Path, default=HERE / "results")
    parser.add_argument("--only", nargs="*", default=None)
    args = parser.parse_args()
    args.out.mkdir(parents=True, exist_ok=True)
    import casadi

    import symfold

    record = {"date": time.strftime("%Y-%m-%d %H:%M:%S %Z"), "machine": platform.machine(),
              "cores": os.cpu_count(), "load_average_before": os.getloadavg(), "python": platform.python_version(),
              "casadi": casadi.__version__, "symfold": symfold.__version__, "scripts": {}}
    for name, extra in BENCHMARKS.items():
        if args.only and name not in args.only:
            continue
        script = HERE / f"{name}.py"
        if not script.exists():
            continue
        argv = [sys.executable, str(script)] + [a.format(out=args.out) for a in extra]
        print(f"== {name}", flush=True)
        start = time.perf_counter()
        done = subprocess.run(argv, capture_output=True, text=True, cwd=HERE.parent)
        seconds = time.perf_counter() - start
        (args.out / f"{name}.txt").write_text(done.stdout + ("\n" + done.stderr if done.returncode else ""))
        record["scripts"][name] = {"seconds": round(seconds, 1), "returncode": done.returncode}
        print(done.stdout[-1500:], flush=True)
    (args.out / "run.json").write_text(json.dumps(record, indent=2) + "\n")


if __name__ == "__main__":
    main()
