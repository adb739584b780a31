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

A compiled entry is a shared library that is loaded into the process, so nothing is loaded unless it
passes every check first: the record (``.json``) and the library (``.so``) must be regular files (no
symlinks, folders or devices) below a size limit, the record a JSON object of the expected fields,
and the library's size and sha256 those recorded when it was compiled. Anything else is ignored with
one warning line on standard error and the NLP is built in memory. Every file is written through a
temporary file and renamed into place, so a crash mid-write leaves no half entry.
"""
from __future__ import annotations

import contextlib
import fnmatch
import hashlib
import importlib
import importlib.util
import json
import os
import platform
import shutil
import stat
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from symfold import __version__, codegen

#: C compiler flags: -O1 compiles the large expanded NLP codes several times faster than -O2/-O3 and
#: evaluates them about as fast (benchmarks/bench_startup.py).
CFLAGS = ("-fPIC", "-shared", "-O1")
COMPILE_TIMEOUT_S = 3600
#: the largest record and library read (the compiled crease NLPs are 0.1-20 MB; a record is under 2 kB)
MAX_RECORD_BYTES = 1 << 20
MAX_LIBRARY_BYTES = 1 << 30
_warned: set[str] = set()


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
    manifest = json.loads((codegen.generated_dir() / "MANIFEST.json").read_text())
    return hashlib.sha256(json.dumps({m: d["sha256"] for m, d in manifest["modules"].items()},
                                     sort_keys=True).encode()).hexdigest()


def _source_digest(builder: str | None) -> str | None:
    """sha256 of the module that builds the NLP (its transcription is part of what is compiled)."""
    if not builder:
        return None

    spec = importlib.util.find_spec(builder.split(":")[0])
    if spec is None or not spec.origin:
        return None
    return hashlib.sha256(Path(spec.origin).read_bytes()).hexdigest()


def digest(name: str, key: dict, builder: str | None = None) -> str:
    """The cache key of an NLP: its name and key, the module that transcribes it, the generated code,
    symfold's and CasADi's versions, the platform."""
    import casadi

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
    if _exists(library) or _exists(meta):
        problem = _library_problem(library, read_record(meta))
        if problem is None:
            try:
                return ca.nlpsol(name, solver, str(library), _library_options(options))
            except RuntimeError:  # checked, yet refused by CasADi (another build of it): rebuild in memory
                problem = "CasADi could not load it"
        if _exists(library):
            _warn(library, problem)
    built = ca.nlpsol(name, solver, build(), options)
    if os.environ.get("SYMFOLD_CACHE_COMPILE", "0") == "1" and compiler():
        try:
            compile_solver(built, name, key, builder)
        except (OSError, RuntimeError, subprocess.SubprocessError):
            pass  # a failed compilation leaves the in-memory solver, which is correct
    else:
        _record(meta, name, key, library, compiled=False, builder=builder)
    return built


def _exists(path: Path) -> bool:
    return os.path.lexists(path)


def _warn(path: Path, problem: str) -> None:
    """One line on standard error per damaged entry and process."""
    if str(path) in _warned:
        return
    _warned.add(str(path))
    print(f"symfold: warning: cache entry {path.name} ignored ({problem}); built in memory instead "
          "(`symfold cache clear` removes it, `symfold cache build` compiles it again)", file=sys.stderr, flush=True)


def _regular_file_problem(path: Path, limit: int) -> str | None:
    """Why ``path`` is not a regular file (no symlink) of at most ``limit`` bytes; None when it is one."""
    try:
        info = os.lstat(path)
    except OSError as error:
        return f"cannot be read: {error.strerror}"
    if stat.S_ISLNK(info.st_mode):
        return "a symbolic link, not a file"
    if not stat.S_ISREG(info.st_mode):
        return "not a regular file"
    if info.st_size > limit:
        return f"{info.st_size} bytes, more than the limit of {limit}"
    return None


def read_record(meta: Path) -> dict | None:
    """The record of an entry if it is a regular file below MAX_RECORD_BYTES holding a JSON object with a
    string name, an object key and a string library name; else None (with one warning line when it exists)."""
    if not _exists(meta):
        return None
    problem = _regular_file_problem(meta, MAX_RECORD_BYTES)
    data = None
    if problem is None:
        try:
            with open(meta, "rb") as handle:
                data = json.loads(handle.read(MAX_RECORD_BYTES + 1))
        except (OSError, ValueError, RecursionError):
            problem = "not valid JSON"
    if problem is None and not (isinstance(data, dict) and isinstance(data.get("name"), str)
                                and isinstance(data.get("key"), dict) and isinstance(data.get("library"), str)
                                and data["library"] == os.path.basename(data["library"])):
        problem = "not a record of this cache (a JSON object with name, key and library)"
    if problem is not None:
        _warn(meta, problem)
        return None
    return data


def _library_problem(library: Path, record: dict | None, checksum: bool = True) -> str | None:
    """Why the compiled ``library`` must not be loaded (None: it may): its record must hold its size and
    sha256, and the file must be a regular file of that size (and, with ``checksum``, that digest)."""
    if record is None:
        return "no valid record"
    if not _exists(library):
        return "not compiled"
    problem = _regular_file_problem(library, MAX_LIBRARY_BYTES)
    if problem is not None:
        return problem
    size, expected = record.get("library_bytes"), record.get("library_sha256")
    if not isinstance(size, int) or not isinstance(expected, str):
        return "no checksum recorded"
    if os.lstat(library).st_size != size:
        return f"{os.lstat(library).st_size} bytes, {size} recorded (truncated or replaced)"
    if checksum and _sha256(library) != expected:
        return "its checksum differs from the recorded one"
    return None


def _sha256(path: Path) -> str:
    digest_ = hashlib.sha256()
    with open(path, "rb") as handle:
        for block in iter(lambda: handle.read(1 << 20), b""):
            digest_.update(block)
    return digest_.hexdigest()


def _library_options(options: dict) -> dict:
    """Options of an nlpsol built from a compiled library: those that define the functions are in it."""
    return {k: v for k, v in options.items() if k not in ("expand", "hess_lag")}


def _record(meta: Path, name: str, key: dict, library: Path, compiled: bool, seconds: float | None = None,
            builder: str | None = None):
    tmp = None
    try:
        meta.parent.mkdir(parents=True, exist_ok=True)
        previous = (read_record(meta) if _exists(meta) else None) or {}
        data = {"name": name, "key": key, "library": library.name, "compiled": compiled,
                "builder": builder or previous.get("builder"), "compile_seconds": seconds,
                "recorded": time.strftime("%Y-%m-%dT%H:%M:%S")}
        if compiled:
            data.update(library_bytes=os.lstat(library).st_size, library_sha256=_sha256(library))
        fd, tmp = tempfile.mkstemp(prefix=f".{meta.name}.", suffix=".tmp", dir=meta.parent)
        with os.fdopen(fd, "w") as handle:
            handle.write(json.dumps(data, indent=2, default=str) + "\n")
        _replace(tmp, meta)
        tmp = None
    except (OSError, ValueError):
        pass  # the cache is an optimisation: an unwritable cache folder is not an error
    finally:
        if tmp is not None:
            with contextlib.suppress(OSError):
                os.unlink(tmp)


def _replace(source, target: Path) -> None:
    """Rename ``source`` onto ``target``; a folder in the target's place is removed first."""
    if os.path.isdir(target) and not os.path.islink(target):
        shutil.rmtree(target, ignore_errors=True)
    os.replace(source, target)


def build_recorded(progress=None, only: str | None = None) -> list[dict]:
    """Compile every recorded, not yet compiled NLP of the current code (``symfold cache build``); ``only``: just
    those whose name matches this shell pattern (``fnmatch``, e.g. ``"bistrip*"``)."""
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
        os.chmod(target, 0o644)
        _replace(target, library)  # atomic: the library appears complete, its checksum recorded next
    _record(meta, name, key, library, compiled=True, seconds=time.perf_counter() - start, builder=builder)
    return library


def entries() -> list[dict]:
    """Every recorded NLP: its name, key, whether it is compiled, the library's size."""
    folder = cache_dir()
    out = []
    if not folder.is_dir():
        return out
    for meta in sorted(folder.glob("*.json")):
        data = read_record(meta)
        if data is None:
            continue
        library = folder / data["library"]
        data["compiled"] = _library_problem(library, data, checksum=False) is None
        data["bytes"] = os.lstat(library).st_size if data["compiled"] else 0
        data["files"] = [meta.name] + ([library.name] if _exists(library) else [])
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
    doomed = list(dict.fromkeys(doomed))
    for path in doomed:
        if path.is_dir() and not path.is_symlink():
            shutil.rmtree(path, ignore_errors=True)
        else:
            path.unlink(missing_ok=True)
    return len(doomed)
