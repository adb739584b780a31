"""A user cache of compiled NLPs: the functions a CasADi solver evaluates, generated as C and compiled once.

Building a collocation NLP's derivatives (``nlpsol``) takes 0.05–1.5 s per problem and mesh; loading
the same functions from a compiled library takes milliseconds. A solver asks :func:`nlpsol` for its
NLP by a key (problem, mesh, options); the key's digest also covers the generated code
(``generated/MANIFEST.json``), the CasADi version and the platform, so an entry is never reused for
different equations. Compiling is slow (seconds to minutes of a C compiler per NLP), so it happens
only when asked: ``symfold cache build`` compiles every NLP this machine's runs have used (each run
records the ones it built), and ``SYMFOLD_CACHE_COMPILE=1`` compiles during a run. Without a compiler,
or with ``SYMFOLD_CACHE=off``, everything is built in memory as before.

The cache folder is ``$SYMFOLD_CACHE_DIR``, else ``$XDG_CACHE_HOME/symfold``, else ``~/.cache/symfold``.
"""
from __future__ import annotations

import hashlib
import json
import os
import platform
import shutil
import subprocess
import tempfile
import time
from pathlib import Path

#: C compiler flags: -O1 compiles the large expanded NLP codes several times faster than -O2/-O3 and
#: evaluates them about as fast (benchmarks/bench_startup.py).
CFLAGS = ("-fPIC", "-shared", "-O1")
COMPILE_TIMEOUT_S = 3600


def cache_dir() -> Path:
    """The cache folder (not created here)."""
    if os.environ.get("SYMFOLD_CACHE_DIR"):
        return Path(os.environ["SYMFOLD_CACHE_DIR"])
    base = os.environ.get("XDG_CACHE_HOME") or os.path.join(os.path.expanduser("~"), ".cache")
    return Path(base) / "symfold"


def enabled() -> bool:
    return os.environ.get("SYMFOLD_CACHE", "on").lower() not in ("off", "0", "no", "false")


def compiler() -> str | None:
    """The C compiler: ``$CC``, else cc, gcc or clang on the PATH; None when there is none."""
    for name in filter(None, (os.environ.get("CC"), "cc", "gcc", "clang")):
        found = shutil.which(name)
        if found:
            return found
    return None


def _generated_digest() -> str:
    from symfold import codegen

    manifest = json.loads((codegen.generated_dir() / "MANIFEST.json").read_text())
    return hashlib.sha256(json.dumps({m: d["sha256"] for m, d in manifest["modules"].items()},
                                     sort_keys=True).encode()).hexdigest()


def _source_digest(builder: str | None) -> str | None:
    """sha256 of the module that builds the NLP (its transcription is part of what is compiled)."""
    if not builder:
        return None
    import importlib.util

    spec = importlib.util.find_spec(builder.split(":")[0])
    if spec is None or not spec.origin:
        return None
    return hashlib.sha256(Path(spec.origin).read_bytes()).hexdigest()


def digest(name: str, key: dict, builder: str | None = None) -> str:
    """The cache key of an NLP: its name and key, the module that transcribes it, the generated code,
    symfold's and CasADi's versions, the platform."""
    import casadi

    from symfold import __version__

    payload = {"name": name, "key": key, "generated": _generated_digest(), "casadi": casadi.__version__,
               "symfold": __version__, "source": _source_digest(builder), "platform": platform.machine(),
               "system": platform.system(), "cflags": CFLAGS}
    return hashlib.sha256(json.dumps(payload, sort_keys=True, default=str).encode()).hexdigest()[:20]


def _paths(name: str, key: dict, builder: str | None = None):
    stem = f"{name}-{digest(name, key, builder)}"
    folder = cache_dir()
    return folder / f"{stem}.so", folder / f"{stem}.json"


def nlpsol(name: str, build, options: dict, key: dict, solver: str = "ipopt", builder: str | None = None):
    """The ``solver`` for the NLP ``build()`` returns ({"x", "p", "f", "g"}), from the cache's compiled
    library when there is one, else built in memory (and recorded, or compiled with SYMFOLD_CACHE_COMPILE=1).

    ``builder`` ("module:function") rebuilds the in-memory solver from ``key`` (as keyword arguments) for
    ``symfold cache build``."""
    import casadi as ca

    if not enabled():
        return ca.nlpsol(name, solver, build(), options)
    library, meta = _paths(name, key, builder)
    if library.exists():
        try:
            return ca.nlpsol(name, solver, str(library), _library_options(options))
        except RuntimeError:  # a damaged or foreign library: rebuild in memory
            library.unlink(missing_ok=True)
    built = ca.nlpsol(name, solver, build(), options)
    if os.environ.get("SYMFOLD_CACHE_COMPILE", "0") == "1" and compiler():
        try:
            compile_solver(built, name, key, builder)
        except (OSError, RuntimeError, subprocess.SubprocessError):
            pass  # a failed compilation leaves the in-memory solver, which is correct
    else:
        _record(meta, name, key, library, compiled=False, builder=builder)
    return built


def _library_options(options: dict) -> dict:
    """Options of an nlpsol built from a compiled library: those that define the functions are in it."""
    return {k: v for k, v in options.items() if k not in ("expand", "hess_lag")}


def _record(meta: Path, name: str, key: dict, library: Path, compiled: bool, seconds: float | None = None,
            builder: str | None = None):
    try:
        meta.parent.mkdir(parents=True, exist_ok=True)
        previous = json.loads(meta.read_text()) if meta.exists() else {}
        data = {"name": name, "key": key, "library": library.name, "compiled": compiled,
                "builder": builder or previous.get("builder"), "compile_seconds": seconds,
                "recorded": time.strftime("%Y-%m-%dT%H:%M:%S")}
        tmp = meta.with_suffix(".json.tmp")
        tmp.write_text(json.dumps(data, indent=2, default=str) + "\n")
        os.replace(tmp, meta)
    except (OSError, ValueError):
        pass  # the cache is an optimisation: an unwritable cache folder is not an error


def build_recorded(progress=None, only: str | None = None) -> list[dict]:
    """Compile every recorded, not yet compiled NLP of the current code (``symfold cache build``); ``only``: just
    those whose name matches this shell pattern (``fnmatch``, e.g. ``"bistrip*"``)."""
    import fnmatch
    import importlib

    done = []
    todo = [e for e in entries() if e["current"] and not e["compiled"] and e.get("builder")
            and (only is None or fnmatch.fnmatchcase(e["name"], only))]
    for entry in (progress(todo) if progress else todo):
        module, function = entry["builder"].split(":")
        solver = getattr(importlib.import_module(module), function)(**entry["key"])
        start = time.perf_counter()
        compile_solver(solver, entry["name"], entry["key"], entry["builder"])
        done.append({"name": entry["name"], "key": entry["key"], "seconds": time.perf_counter() - start})
    return done


def compile_solver(solver, name: str, key: dict, builder: str | None = None) -> Path:
    """Generate the NLP functions of ``solver`` as C, compile them into the cache (atomically); the library."""
    cc = compiler()
    if cc is None:
        raise OSError("no C compiler found (set CC)")
    library, meta = _paths(name, key, builder)
    library.parent.mkdir(parents=True, exist_ok=True)
    start = time.perf_counter()
    with tempfile.TemporaryDirectory(dir=library.parent, prefix=".build-") as work:
        source = Path(work) / f"{name}.c"
        cwd = os.getcwd()
        os.chdir(work)  # generate_dependencies writes into the working folder
        try:
            solver.generate_dependencies(source.name)
        finally:
            os.chdir(cwd)
        target = Path(work) / library.name
        subprocess.run([cc, *CFLAGS, str(source), "-o", str(target)], check=True, capture_output=True,
                       timeout=COMPILE_TIMEOUT_S)
        os.replace(target, library)
    _record(meta, name, key, library, compiled=True, seconds=time.perf_counter() - start, builder=builder)
    return library


def entries() -> list[dict]:
    """Every recorded NLP: its name, key, whether it is compiled, the library's size."""
    folder = cache_dir()
    out = []
    if not folder.is_dir():
        return out
    for meta in sorted(folder.glob("*.json")):
        try:
            data = json.loads(meta.read_text())
        except (OSError, ValueError):
            continue
        library = folder / data.get("library", "")
        data["compiled"] = library.is_file()
        data["bytes"] = library.stat().st_size if library.is_file() else 0
        data["files"] = [meta.name] + ([library.name] if library.is_file() else [])
        data["current"] = meta.stem == f"{data['name']}-{digest(data['name'], data['key'], data.get('builder'))}"
        out.append(data)
    return out


def info() -> dict:
    """The cache folder, its size and entries; ``stale``/``stale_bytes``: the entries of other code (an earlier
    symfold, other generated equations or another CasADi), which this installation never loads."""
    items = entries()
    stale = [e for e in items if not e["current"]]
    return {"folder": str(cache_dir()), "enabled": enabled(), "compiler": compiler(),
            "entries": items, "compiled": sum(1 for e in items if e["compiled"]),
            "bytes": sum(e["bytes"] for e in items), "stale": len(stale),
            "stale_bytes": sum(e["bytes"] for e in stale)}


def clear(stale_only: bool = False) -> int:
    """Delete the cache folder's entries (``stale_only``: those of other code, see :func:`info`); the number
    of files removed."""
    folder = cache_dir()
    if not folder.is_dir():
        return 0
    if stale_only:
        doomed = [folder / name for entry in entries() if not entry["current"] for name in entry["files"]]
    else:
        doomed = [path for path in folder.iterdir()
                  if path.suffix in (".so", ".json", ".tmp") or path.name.startswith(".build-")]
    for path in doomed:
        if path.is_dir():
            shutil.rmtree(path, ignore_errors=True)
        else:
            path.unlink(missing_ok=True)
    return len(doomed)
