"""Do two versions of symfold print the same numbers? Runs a fixed set of commands with ``--json`` in this
checkout and in a git revision of it (a temporary worktree), and compares every number of the two outputs.

    python benchmarks/compare_outputs.py REVISION [--out benchmarks/results/compare_outputs.txt]

For a refactoring that must change no value (issue 26: "behaviour and every number unchanged"). Times, dates
and versions are skipped; keys renamed between the versions are mapped (RENAMED). Each command runs in its own
process (``symfold.cli.main.main``) with the revision's sources first on the path, so both versions use the
same installed dependencies, and each version has a cache folder of its own (empty: every NLP is built, as on a
first run). The CPU seconds (user + system) of each process are printed beside; one run each, so they move by the
machine's noise (run it on a quiet machine to read timings from it).
"""
from __future__ import annotations

import argparse
import json
import math
import os
import resource
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]

#: the commands compared: each runs in both versions (options both versions know)
COMMANDS = [
    "buckle --json",
    "buckle --mode symmetric --arc-angle 120 --json",
    "buckle --curve examples/curve_spiral.toml --json",
    "buckle --curve examples/curve_half_ellipse.toml --mode symmetric --json",
    "path --mode overlaid --json",
    "bistrip --mode 1 --json",
    "bistrip --mode 3 --json",
    "bistrip --mode 6 --json",
    "bistrip --mode 2 --path --json",
]
#: keys whose values are not results (times, versions, where files went)
SKIPPED = ("time", "wall", "cpu", "date", "version", "path_to", "file", "out", "seconds", "cache")
#: a key's new name -> its name in the older version (issue 26: N(s) and the applied force had one JSON name)
RENAMED = {"internal_force": "force", "applied_force": "force", "intervals": "nodes"}


_MAIN = "import sys; from symfold.cli.main import main; raise SystemExit(main(sys.argv[1:]))"


def _cpu() -> float:
    usage = resource.getrusage(resource.RUSAGE_CHILDREN)
    return usage.ru_utime + usage.ru_stime


def _run(command: str, source: Path, cache: Path) -> tuple[int, object, float]:
    """(exit code, the JSON printed or None, the process's CPU seconds, user + system)."""
    env = dict(os.environ, PYTHONPATH=str(source), SYMFOLD_CACHE_DIR=str(cache))
    start = _cpu()
    done = subprocess.run([sys.executable, "-c", _MAIN, *command.split()], cwd=source, env=env,
                          capture_output=True, text=True)
    cpu = _cpu() - start
    try:
        return done.returncode, json.loads(done.stdout), cpu
    except json.JSONDecodeError:
        return done.returncode, None, cpu


def _skipped(key: str) -> bool:
    return any(word in key.lower() for word in SKIPPED)


def compare(new, old, where="", out=None):
    """The differences between two JSON values: (where, new, old) for each number or string that differs."""
    out = [] if out is None else out
    if isinstance(new, dict) and isinstance(old, dict):
        for key, value in new.items():
            old_key = key if key in old else RENAMED.get(key, key)
            if _skipped(key):
                continue
            if old_key not in old:
                out.append((f"{where}.{key}", "present", "absent"))
                continue
            compare(value, old[old_key], f"{where}.{key}", out)
        out.extend((f"{where}.{key}", "absent", "present") for key in old
                   if key not in new and key not in RENAMED.values() and not _skipped(key))
    elif isinstance(new, list) and isinstance(old, list):
        if len(new) != len(old):
            out.append((where, f"{len(new)} items", f"{len(old)} items"))
        for index, (a, b) in enumerate(zip(new, old)):
            compare(a, b, f"{where}[{index}]", out)
    elif isinstance(new, float) and isinstance(old, float) and math.isnan(new) and math.isnan(old):
        pass
    elif new != old:
        out.append((where, new, old))
    return out


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("revision", help="the git revision to compare with (e.g. the commit before a refactoring)")
    parser.add_argument("--out", type=Path, default=None, help="also write the report to this file")
    args = parser.parse_args()
    lines, failed = [], []
    with tempfile.TemporaryDirectory() as folder:
        old_tree = Path(folder) / "old"
        subprocess.run(["git", "worktree", "add", "-q", "--detach", str(old_tree), args.revision], cwd=ROOT,
                       check=True)
        try:
            head = subprocess.run(["git", "rev-parse", "--short", "HEAD"], cwd=ROOT, capture_output=True,
                                  text=True).stdout.strip()
            lines.append(f"this checkout ({head}, with its uncommitted changes) against {args.revision}")
            lines.append("")
            lines.append("| command | exit codes | numbers compared | differences | CPU s (this, the revision) |")
            lines.append("|---|---|---|---|---|")
            for command in COMMANDS:
                start = time.perf_counter()
                new_code, new, new_cpu = _run(command, ROOT, Path(folder) / "cache-new")
                old_code, old, old_cpu = _run(command, old_tree, Path(folder) / "cache-old")
                differences = compare(new, old)
                if new_code or old_code or new is None or old is None:
                    failed.append(command)
                count = len(json.dumps(new).split(",")) if new is not None else 0
                lines.append(f"| `symfold {command}` | {new_code}, {old_code} | about {count} | "
                             f"{len(differences)} | {new_cpu:.2f}, {old_cpu:.2f} |")
                for where, a, b in differences[:10]:
                    lines.append(f"|   | {where} | {a!r} | {b!r} | |")
                print(lines[-1 - min(len(differences), 10)], f"({time.perf_counter() - start:.0f} s)", flush=True)
        finally:
            subprocess.run(["git", "worktree", "remove", "--force", str(old_tree)], cwd=ROOT, check=False)
    report = "\n".join(lines) + "\n"
    print(report)
    if args.out:
        args.out.write_text(report)
    if failed:
        raise SystemExit(f"not compared (a command failed or printed no JSON): {failed}")


if __name__ == "__main__":
    main()
