"""Independent runs on the local cores: a Dask LocalCluster (processes, bound to 127.0.0.1, no
dashboard), the same kind `ccatmd sweep` uses; or in this process when one worker is asked for."""
from __future__ import annotations

import contextlib
import os
import sys
import time

__all__ = ["local_client", "run_jobs", "default_workers"]


def default_workers() -> int:
    return max(1, os.cpu_count() or 1)


@contextlib.contextmanager
def local_client(workers: int):
    """A dask.distributed Client on a LocalCluster of `workers` single-threaded processes."""
    from dask.distributed import Client, LocalCluster
    cluster = LocalCluster(n_workers=workers, threads_per_worker=1, processes=True, host="127.0.0.1",
                           dashboard_address=None)
    client = Client(cluster)
    try:
        yield client
    finally:
        client.close()
        cluster.close()


def _progress(label, done, total, t0):
    el = time.perf_counter() - t0
    eta = el / done * (total - done) if done else float("nan")
    bar = "#" * int(25 * done / max(total, 1))
    print(f"\r  {label} [{bar:<25}] {done}/{total} runs done, {el:5.0f} s, ETA {eta:5.0f} s", end="",
          file=sys.stderr, flush=True)


def run_jobs(jobs: dict, workers: int, progress: bool = True, label: str = "runs") -> dict:
    """{name: (fn, args, kwargs)} -> {name: fn(*args, **kwargs)}. workers = 1 runs them here, one
    after the other; more runs them on a local Dask cluster, longest first (the order given), with
    a progress bar of the runs done. An exception in a job is raised here."""
    if workers <= 1 or len(jobs) <= 1:
        return {k: fn(*a, **kw) for k, (fn, a, kw) in jobs.items()}
    from dask.distributed import as_completed
    out = {}
    t0 = time.perf_counter()
    with local_client(min(workers, len(jobs))) as client:
        futs = {}
        for i, (k, (fn, a, kw)) in enumerate(jobs.items()):
            # large arguments (cases with their load arrays) go to the workers as data, not in the graph
            a = [x if isinstance(x, (int, float, str, bool, type(None))) else client.scatter(x) for x in a]
            futs[client.submit(fn, *a, pure=False, key=f"ccatmd-{i}", **kw)] = k
        if progress:
            _progress(label, 0, len(jobs), t0)
        for fut in as_completed(list(futs)):
            out[futs[fut]] = fut.result()
            if progress:
                _progress(label, len(out), len(jobs), t0)
    if progress:
        print("", file=sys.stderr)
    return {k: out[k] for k in jobs}
