"""``symfold sweep``: one command over a grid or list of its options, resumable, serially or on Dask."""
from __future__ import annotations

import json
from pathlib import Path

from symfold.cli.options import output_path
from symfold.errors import SpecError

NAME = "sweep"
ORDER = 90
HELP = ("run buckle, path, bistrip, fem or design over a grid of options (SWEEP.toml): one table, figures, "
        "resumable, on Dask")
DESCRIPTION = """\
Solve every point of SWEEP.toml and write into --out:
  results.csv, results.jsonl  one row per point, in the sweep's order: inputs, outputs, their error
                              bars, solver status, tolerance met, error (a failing point is a row with
                              its error; the sweep goes on), time
  <output>_vs_<option>.png    each output against each numeric swept option (a series per value of
                              the other swept options, error bars)
  sweep.json                  the summary; points/<key>.json the store of finished points

SWEEP.toml:
  target = "buckle"               # or "path", "bistrip", "fem", "design" (goal = GOAL.toml; target, ...)
  chain = 8                       # points of one mesh solved in order by one process (default 8)
  warm_start = true               # each point of a chain starts from the one before it (default true)
  [options]                       # the options every point shares (the command's long options)
  tol = 1e-6
  [grid]                          # every combination; the first option varies slowest
  mode = ["overlaid", "symmetric"]
  ellipse_aspect = [0.5, 0.75, 1.0]   # buckle only: the half ellipse of semi-axes 50 mm, aspect x 50 mm
  [[points]]                      # and/or explicit points, each merged over [options]
  arc_angle = 90.0

Build once, solve many: points equal in their mesh options (buckle: mode, degree, scheme, intervals;
path: mode, intervals, tol, steps; bistrip: mode, ends, intervals, degree, grading, method, tol) share a
chain, so the NLP built (or loaded from the compiled cache) for its first point serves the rest;
curve, load and stiffness are the NLP's parameters. Each point starts from the one before it in its
chain (buckle: its last meshes, shortening and crease; bistrip: its solution, when only numbers
differ), within the point's error bar; warm_start = false solves each point alone.

Where: --workers 0 (or --serial) solves in this process; by default a Dask LocalCluster of one worker
per usable core; --workers N a LocalCluster of N; --scheduler ADDRESS an existing Dask cluster
(dask-ssh, dask-jobqueue; docs/sweeps.md). The table is the same whichever is used.

Resumable: each finished point is stored under a key of its target, options and the code version
(atomic writes), so a killed sweep rerun computes only what is missing, and a complete one returns at
once. Bad SWEEP.toml fields exit 2 naming the field (grid.mode, options.tol, target).
"""


def add_arguments(parser):
    parser.add_argument("sweep", type=Path, metavar="SWEEP.toml", help="the sweep (see above)")
    parser.add_argument("--out", type=output_path, required=True, help="output folder (also the store of points)")
    parser.add_argument("--workers", type=int, default=None, metavar="N",
                        help="Dask LocalCluster workers (default: the usable cores); 0 solves serially here")
    parser.add_argument("--serial", action="store_true", help="the same as --workers 0")
    parser.add_argument("--scheduler", default=None, metavar="ADDRESS",
                        help="address of an existing Dask scheduler, e.g. tcp://host:8786")
    parser.add_argument("--no-figures", action="store_true", help="write the table only")
    parser.add_argument("--quiet", action="store_true", help="no progress bar")


def run(args) -> int:
    from symfold.progress import progress
    from symfold.sweep import load_sweep, run_sweep

    if args.serial and args.workers not in (None, 0):
        raise SpecError("--serial", "conflicts with --workers N > 0; give one of them")
    if args.scheduler is not None and (args.serial or args.workers is not None):
        raise SpecError("--scheduler", "the cluster sets the workers: leave out --workers and --serial")
    if args.workers is not None and not 0 <= args.workers <= 1024:
        raise SpecError("--workers", f"must be from 0 to 1024, got {args.workers}")
    workers = 0 if args.serial else args.workers
    spec = load_sweep(args.sweep)
    with progress(total=len(spec.points), desc="sweep", enabled=not (args.json or args.quiet)) as bar:
        result = run_sweep(spec, args.out, workers=workers, scheduler=args.scheduler,
                           progress=lambda n: bar.update(n), figures=not args.no_figures)
    if args.json:
        summary = json.loads(result.to_json())
        print(json.dumps(summary, indent=2))
        return 0
    where = "serially" if result.workers == 0 else f"on {result.workers} Dask workers ({result.scheduler})"
    print(f"{result.title}: {result.points} points, {result.computed} solved {where}, "
          f"{result.points - result.computed} from the store, {result.failed} failed; {result.wall_time_s:.1f} s")
    for row in result.rows:
        if row["error"] is not None:
            print(f"  point {row['index']} {json.dumps(row['inputs'], sort_keys=True)[:120]}: {row['error'][:200]}")
    print(f"  wrote {Path(args.out) / 'results.csv'}, results.jsonl and {len(result.files) - 3} figures")
    return 0
