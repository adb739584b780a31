"""Running a sweep: chains of points that share a mesh, serially or on a Dask cluster, stored as they finish.

Points equal in their target's mesh options (``MESH``) form a group; a group is cut, in the sweep's
order, into chains of at most ``chain`` points, and a chain runs in one process, one point after the
other: the NLP solver built (or loaded from the compiled cache) for the first point is reused by the rest
(the buckling and bistrip solvers are cached per mesh; curve, load and stiffness are parameters), and each
point starts from the one before it in its chain (``state``, one per chain). The chains are fixed by the
sweep's points alone, not by the number of workers, so the table is the same serially and on any cluster
(a resumed run's chains skip the stored points, so a point solved again after a kill may start from another
point than before: its value then moves within its error bar). Each finished point is written to

the store at once (by the worker when it sees the folder, and again by the client), so a killed sweep
loses at most the points being solved.
"""
from __future__ import annotations

import ctypes
import logging
import math
import os
import signal
import time
import traceback

from symfold import validate
from symfold.errors import SolverError, SpecError, SymfoldError
from symfold.sweep import targets
from symfold.sweep.store import Store


def mesh_group(target_name: str, point) -> tuple:
    """The key of ``point``'s group: its values of the target's mesh options (``MESH``)."""
    return tuple(repr(point.options.get(o)) for o in targets.TARGETS[target_name].MESH)


def chains(spec, points, keep=None) -> list[list]:
    """The chains of ``points`` (SweepPoints): grouped by the target's mesh options, at most spec.chain long;
    ``keep`` (a set of keys): only those points of each chain (the chains themselves fixed by ``points``)."""
    groups: dict = {}
    for point in points:
        groups.setdefault(mesh_group(spec.target, point), []).append(point)
    out = []
    for members in groups.values():
        out += [members[k:k + spec.chain] for k in range(0, len(members), spec.chain)]
    if keep is not None:
        out = [c for c in ([p for p in chain if p.key in keep] for chain in out) if c]
    return sorted(out, key=lambda c: c[0].index)


#: significant digits of a stored error bar: their last bits depend on the process's history (the same point
#: solved first in a process or after others: 9.931593812082025e-08 and ...026e-08), the bound's first
#: digits do not; rounded up, a bound stays a bound
ERROR_BAR_DIGITS = 4


def round_up(value, digits: int = ERROR_BAR_DIGITS):
    """``value`` rounded up to ``digits`` significant digits (None, 0 and non-finite values as they are)."""
    if value is None or not math.isfinite(value) or value == 0:
        return value
    scale = 10.0 ** (math.floor(math.log10(abs(value))) - digits + 1)
    return float(f"{math.ceil(abs(value) / scale * (1 - 1e-12)) * scale:.{digits}g}") * math.copysign(1, value)


def solve_point(target_name: str, point: dict, base_dir=None, state: dict | None = None) -> dict:
    """One point's record: its outputs, or its error and solver status (a failing point never raises).
    ``state``: what the points before it in its chain left (a target's warm start), updated in place."""
    target = targets.TARGETS[target_name]
    start = time.perf_counter()
    record = {"key": point["key"], "index": point["index"], "target": target_name, "inputs": point["options"],
              "outputs": {name: None for name in target.OUTPUTS},
              "errors": {e: None for e in target.OUTPUTS.values() if e}, "status": None, "tolerance_met": None,
              "error": None}
    try:
        solved = target.solve(point["options"], base_dir, state)
        bars = {k: round_up(v) for k, v in solved["errors"].items()}
        record.update(outputs=solved["outputs"], errors=bars, status=solved["status"],
                      tolerance_met=solved["tolerance_met"])
    except SymfoldError as error:
        field = getattr(error, "field", None)
        record["error"] = f"{type(error).__name__}: {error}" if not field or str(error).startswith(field) \
            else f"{type(error).__name__}: {field}: {error}"
        record["status"] = getattr(error, "status", None) if isinstance(error, SolverError) else "input_error"
    except Exception as error:  # noqa: BLE001 - one bad point is a row with its error, never the end of the sweep
        record["error"] = f"internal error {type(error).__name__}: {str(error)[:300]} " \
                          f"({traceback.extract_tb(error.__traceback__)[-1].name})"
        record["status"] = "internal_error"
    record["time_s"] = time.perf_counter() - start
    return record


def run_chain(target_name: str, points: list[dict], base_dir=None, store_folder=None,
              warm_start: bool = True) -> list[dict]:
    """Solve a chain in order in this process, each point warm-started from the ones before it (one state per
    chain, so the chains alone fix every start); each record stored as soon as it is done (when the store's
    folder is reachable from here)."""
    store = Store(store_folder) if store_folder is not None and os.path.isdir(store_folder) else None
    records, state = [], ({} if warm_start else None)
    for point in points:
        done = store.get(point["key"]) if store is not None else None
        if done is None:
            done = solve_point(target_name, point, base_dir, state)
            done["computed_by"] = os.getpid()
            if store is not None:
                store.put(done)
        records.append(done)
    return records


def _lost(target_name: str, point, error) -> dict:
    """The row of a point whose worker died (not stored: a rerun tries it again)."""
    return {"key": point.key, "index": point.index, "target": target_name, "inputs": point.options,
            "outputs": {}, "errors": {}, "status": "worker_lost", "tolerance_met": None, "time_s": None,
            "error": f"the worker solving this point's chain died ({type(error).__name__}: {str(error)[:200]})"}


def _payload(chain) -> list[dict]:
    return [{"index": p.index, "key": p.key, "options": p.options} for p in chain]


def execute(spec, store: Store, workers: int | None = None, scheduler: str | None = None, progress=None) -> dict:
    """Solve the points missing from ``store``; {computed, workers, scheduler}. ``workers`` 0: serially in
    this process; None: a LocalCluster on the usable cores; ``scheduler``: an existing cluster's address."""
    missing = [p for p in spec.points if store.get(p.key) is None]
    todo = chains(spec, spec.points, keep={p.key for p in missing})
    tick = progress or (lambda n: None)
    if not todo:
        return {"computed": 0, "workers": 0, "scheduler": None}
    store.points.mkdir(parents=True, exist_ok=True)
    tasks = [(spec.target, _payload(chain), spec.base_dir, str(store.folder), spec.warm_start) for chain in todo]
    groups = [mesh_group(spec.target, chain[0]) for chain in todo]
    lost, where = {}, {}
    for index, records, error in run_tasks(run_chain, tasks, workers, scheduler, where, affinity=groups):
        if error is not None:  # a worker that died (KilledWorker): its points are error rows
            for point in todo[index]:
                if store.get(point.key) is None:
                    lost[point.key] = _lost(spec.target, point, error)
                    tick(1)
            continue
        for record in records:
            if store.get(record["key"]) is None:  # a worker without the folder (another machine)
                store.put(record)
            tick(1)
    return {"computed": len(missing) - len(lost), "workers": where.get("workers", 0), "lost": lost,
            "scheduler": where.get("scheduler")}


#: The LocalCluster's settings (docs/sweeps.md gives them for users of their own clusters):
#:  - Dask's nanny starts its workers with MALLOC_TRIM_THRESHOLD_=65536 (memory handed back to the system early).
#:    Each IPOPT solve allocates and frees its KKT storage, so that made the buckling sweep's workers spend 5x the
#:    system time of a serial run (6.2 against 0.8 s over 200 points) and 24 % more per point; unset, the workers
#:    keep glibc's default (or the user's own setting, which they inherit).
#:  - Each worker's statistical profiler walks the running task's stack every 10 ms: 8-10 % of a buckling
#:    sweep's CPU time (busy time on 2 workers, 200 points: 28.9 against 26.6 s). Off.
#:  - Every process wakes every 20 ms to time its event loop and every 0.5 s to sample its CPU and memory use,
#:    and each nanny checks its worker's memory every 0.1 s: 1 s, 5 s and 1 s instead (the client's CPU time
#:    over the same sweep 1.2 against 0.7 s, the sweep's wall time 14.9 against 14.5 s).
#: (benchmarks/bench_sweep.py.)
LOCAL_CLUSTER_CONFIG = {"distributed.nanny.pre-spawn-environ.MALLOC_TRIM_THRESHOLD_": None,
                        "distributed.worker.profile.enabled": False,
                        "distributed.admin.tick.interval": "1s",
                        "distributed.admin.system-monitor.interval": "5s",
                        "distributed.worker.memory.monitor-interval": "1s"}


def run_tasks(function, tasks: list[tuple], workers: int | None = 0, scheduler: str | None = None,
              where: dict | None = None, field: str = "--workers", affinity: list | None = None):
    """Run ``function(*task)`` for each of ``tasks``; yields (index, result, error) as each finishes.

    ``workers`` 0 (and no ``scheduler``): one after another in this process, in order, an exception raised as
    it is (error always None); otherwise on Dask: a LocalCluster of ``workers`` single-threaded worker
    processes (None: one per usable core; at most one per task), killed with this process (a parent-death
    signal), or the cluster at ``scheduler``; a task that raises there yields its error. ``where`` (a dict)
    receives the number of workers and the scheduler ("local" or the address). ``affinity`` (a key per task):
    on Dask, each worker is given one task at a time from its share (``_worker_slots``: equal shares, one key's
    tasks on as few workers as possible, so that fewer workers build a mesh's NLPs), and a worker whose share is
    done takes the last task of the longest share left (``_next_task``): shares of unequal cost (the symmetric
    mode's points take 20 % longer than the overlaid's) end together. The engine of sweeps and of
    ``symfold reproduce``'s sections."""
    where = {} if where is None else where
    if scheduler is None and workers == 0:
        where.update(workers=0, scheduler=None)
        for index, task in enumerate(tasks):
            yield index, function(*task), None
        return
    try:
        import dask
        from dask.distributed import Client, LocalCluster, as_completed
    except ImportError:
        raise SpecError("--scheduler" if scheduler else field,
                        "needs Dask distributed (pip install 'symfold[sweep]'); 0 workers run it here") from None
    cluster = None
    if scheduler is None:
        count = min(workers or validate.usable_cores(), len(tasks))
        with dask.config.set(LOCAL_CLUSTER_CONFIG):
            cluster = LocalCluster(n_workers=count, threads_per_worker=1, processes=True, dashboard_address=None,
                                   silence_logs=logging.ERROR)
        client = Client(cluster)
        client.run(die_with_parent, os.getpid())
    else:
        client = Client(scheduler)
    try:
        addresses = sorted(client.scheduler_info().get("workers", {}))
        where.update(workers=len(addresses), scheduler="local" if cluster is not None else scheduler)
        slots = _worker_slots(affinity, len(addresses))
        futures = {}  # future: (task index, the worker it was given to; None: any)
        queues = None if slots is None else [[k for k in range(len(tasks)) if slots[k] == w]
                                             for w in range(len(addresses))]

        def submit(index, worker=None):
            restriction = {} if worker is None else {"workers": [addresses[worker]], "allow_other_workers": True}
            future = client.submit(function, *tasks[index], pure=False, **restriction)
            futures[future] = (index, worker)
            return future

        if queues is None:
            running = as_completed([submit(index) for index in range(len(tasks))])
        else:  # each worker takes its own tasks in order, then those left at the end of the longest queue
            running = as_completed([submit(queue.pop(0), w) for w, queue in enumerate(queues) if queue])
        for future in running:
            index, worker = futures.pop(future)
            if queues is not None:
                following = _next_task(queues, worker)
                if following is not None:
                    running.add(submit(following, worker))
            try:
                yield index, future.result(), None
            except Exception as error:  # noqa: BLE001 - the task's failure (or its worker's death) is the caller's
                yield index, None, error
    finally:
        client.close()
        if cluster is not None:
            cluster.close()


def _next_task(queues: list[list], worker: int):
    """The next task for ``worker`` (popped from ``queues``, one list of task indices per worker): the first of
    its own queue, else the last of the longest one (its owner keeps the tasks it is about to run, and
    a mesh's tasks stay on few workers); None when all are given out."""
    if queues[worker]:
        return queues[worker].pop(0)
    longest = max(range(len(queues)), key=lambda w: len(queues[w]))
    return queues[longest].pop() if queues[longest] else None


def _worker_slots(affinity: list | None, workers: int) -> list | None:
    """The preferred worker of each task: the tasks ordered by key (keys in order of first appearance, tasks in
    order within a key) and cut into ``workers`` runs of equal length, so that every worker gets its share and
    one key's tasks as few workers as possible; None without keys or workers."""
    if affinity is None or workers < 1:
        return None
    first: dict = {}
    for key in affinity:
        first.setdefault(key, len(first))
    order = sorted(range(len(affinity)), key=lambda index: first[affinity[index]])
    slots = [0] * len(affinity)
    for position, index in enumerate(order):
        slots[index] = position * workers // len(affinity)
    return slots


_PR_SET_PDEATHSIG = 1


def die_with_parent(parent: int) -> None:
    """In a worker process: be killed when the process ``parent`` (its parent) dies (Linux prctl; elsewhere the
    cluster's own shutdown, when the parent exits normally, ends it)."""
    if os.getppid() != parent:  # started by another process (a remote nanny): the cluster's shutdown ends it
        return
    try:
        ctypes.CDLL(None, use_errno=True).prctl(_PR_SET_PDEATHSIG, signal.SIGKILL, 0, 0, 0)
    except (OSError, AttributeError):
        return
    if os.getppid() != parent:  # the parent died before the signal was armed
        os._exit(1)
