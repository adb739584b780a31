"""``symfold cache``: the user cache of compiled NLPs (info, build, clear)."""
from __future__ import annotations

import json
import re

from symfold.errors import SpecError

NAME = "cache"
ORDER = 90
HELP = "show, build or clear the cache of compiled NLPs that makes later runs start faster"
DESCRIPTION = """\
symfold builds a CasADi NLP (its derivatives) for every problem and mesh it solves. Those NLPs can be
generated as C and compiled once into a user cache, from which later runs load them in milliseconds.

  symfold cache info     the cache folder and a summary: per problem, how many NLPs this installation's
                         code recorded and compiled and their size; how many stale ones other code
                         left (--all lists every entry: problem, mesh, compiled or not)
  symfold cache build    compile every NLP that earlier runs on this machine recorded (needs a C
                         compiler; seconds to minutes per NLP; shows progress); --only PATTERN compiles
                         those whose problem name matches the shell pattern (e.g. 'bistrip*')
  symfold cache clear    delete the entries (--stale: only those of other code: an earlier symfold,
                         other generated equations or another CasADi, which this one never loads)

Without a compiler, or with SYMFOLD_CACHE=off, every run builds its NLPs in memory (the results are
the same). SYMFOLD_CACHE_DIR chooses the folder; SYMFOLD_CACHE_COMPILE=1 compiles during a run.
"""


def add_arguments(parser):
    parser.add_argument("action", choices=("info", "build", "clear"), help="what to do (see above)")
    parser.add_argument("--stale", action="store_true", help="clear: remove only the stale entries")
    parser.add_argument("--all", action="store_true", help="info: list every entry, the stale ones too")
    parser.add_argument("--only", default=None, metavar="PATTERN",
                        help="build: only the NLPs whose problem name matches this shell pattern ('info' lists "
                             "the names)")


def run(args) -> int:
    from symfold import cache
    from symfold.progress import progress

    if args.stale and args.action != "clear":
        raise SpecError("stale", "--stale belongs to `symfold cache clear` (info lists stale entries with --all)")
    if args.all and args.action != "info":
        raise SpecError("all", "--all belongs to `symfold cache info`")
    if args.only is not None and args.action != "build":
        raise SpecError("only", "--only belongs to `symfold cache build`")
    if args.action == "info":
        data = cache.info()
        if args.json:
            print(json.dumps(data, indent=2, default=str))
            return 0
        current = [e for e in data["entries"] if e["current"]]
        print(f"cache folder {data['folder']} ({'on' if data['enabled'] else 'off'}; compiler: "
              f"{data['compiler'] or 'none'}): {len(current)} NLPs of this code recorded, "
              f"{sum(1 for e in current if e['compiled'])} compiled, "
              f"{sum(e['bytes'] for e in current) / 1e6:.1f} MB")
        if args.all:
            for entry in data["entries"]:
                state = "compiled" if entry["compiled"] else "recorded"
                stale = "" if entry["current"] else " (stale: other code)"
                print(f"  {entry['name']} {entry['key']}: {state}{stale}")
        else:
            for name, group in _by_name(current).items():
                print(f"  {name}: {len(group)} recorded, {sum(1 for e in group if e['compiled'])} compiled, "
                      f"{sum(e['bytes'] for e in group) / 1e6:.1f} MB")
            if current:
                print("  (`symfold cache info --all` lists every entry; `symfold cache build --only 'NAME*'` "
                      "compiles one problem's)")
        if data["stale"]:
            print(f"{data['stale']} stale entries of other code ({data['stale_bytes'] / 1e6:.1f} MB; never loaded "
                  f"by this installation): `symfold cache clear --stale` removes them"
                  + ("" if args.all else ", `symfold cache info --all` lists them"))
        return 0
    if args.action == "clear":
        removed = cache.clear(stale_only=args.stale)
        print(json.dumps({"removed": removed}) if args.json else f"removed {removed} files from {cache.cache_dir()}")
        return 0
    if cache.compiler() is None:
        raise SpecError("action", "no C compiler found (install gcc or set CC); runs still work without the cache")
    done = cache.build_recorded(progress=lambda items: progress(items, desc="compiling NLPs", enabled=not args.json),
                                only=args.only)
    if args.json:
        print(json.dumps(done, indent=2, default=str))
    else:
        for item in done:
            print(f"compiled {item['name']} {item['key']} in {item['seconds']:.1f} s")
        matching = "" if args.only is None else f" matching {args.only!r}"
        print(f"{len(done)} NLPs{matching} compiled into {cache.cache_dir()}")
    return 0


def _by_name(entries) -> dict:
    """{problem: its entries}, the entry names without their mesh numbers (crease_overlaid_10_3_0 is a
    crease_overlaid NLP), sorted."""
    groups = {}
    for entry in sorted(entries, key=lambda e: e["name"]):
        groups.setdefault(re.sub(r"(_\d+)+$", "", entry["name"]), []).append(entry)
    return groups
