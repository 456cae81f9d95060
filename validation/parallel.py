"""Independent runs on the local cores: a Dask LocalCluster (processes, bound to 127.0.0.1, no
dashboard), the same kind `ccatmd sweep` uses, or an existing Dask scheduler; or in this process
when one worker is asked for. Finished runs can be kept in a run store and loaded on a resume."""
from __future__ import annotations

import contextlib
import dataclasses
import functools
import hashlib
import io
import os
import pickle
import sys
import time
import uuid
from pathlib import Path

__all__ = ["local_client", "dask_client", "run_jobs", "default_workers", "job_key", "code_fingerprint"]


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


@contextlib.contextmanager
def dask_client(workers: int, scheduler: str | None = None):
    """A Client of the Dask scheduler at `scheduler` (an address, as `ccatmd sweep --scheduler`
    takes), or of a local cluster of `workers` processes when there is none."""
    if not scheduler:
        with local_client(workers) as client:
            yield client
        return
    from dask.distributed import Client

    from turbine.errors import ModelInputError
    try:
        client = Client(scheduler, timeout="20s")
    except (OSError, ValueError, TypeError) as e:
        raise ModelInputError(f"--scheduler = {scheduler!r}: cannot connect ({type(e).__name__}: "
                              f"{str(e).splitlines()[0] if str(e) else ''})") from None
    try:
        yield client
    finally:
        client.close()


class _ResultPickler(pickle.Pickler):
    """Pickles what decides a result: a dataclass's progress flag (a progress bar) at False and
    the wall-clock timings of its meta dict (keys ending in 'wall_s') left out."""

    def reducer_override(self, obj):
        if not dataclasses.is_dataclass(obj) or isinstance(obj, type):
            return NotImplemented
        rv = obj.__reduce_ex__(4)
        if not (isinstance(rv, tuple) and len(rv) > 2 and isinstance(rv[2], dict)):
            return NotImplemented
        state = dict(rv[2])
        if state.get("progress") is True:
            state["progress"] = False
        if isinstance(state.get("meta"), dict):
            state["meta"] = {k: v for k, v in state["meta"].items() if not str(k).endswith("wall_s")}
        return (*rv[:2], state, *rv[3:])


def _stable_pickle(obj) -> bytes:
    """Pickle bytes that depend on the values only: without the memo (which records which equal
    objects happen to be one object) where the objects allow it (no cycles), and without what
    changes no result (_ResultPickler)."""
    for fast in (True, False):
        buf = io.BytesIO()
        p = _ResultPickler(buf, protocol=4)
        p.fast = fast
        try:
            p.dump(obj)
        except (ValueError, RecursionError):
            if not fast:
                raise
            continue
        return buf.getvalue()


@functools.lru_cache(maxsize=1)
def code_fingerprint() -> str:
    """sha256 of the models' and the harness's source files and of the numerical libraries'
    versions: a run kept by other code is not picked up by a resume."""
    from importlib.metadata import version
    root = Path(__file__).resolve().parents[1]
    h = hashlib.sha256()
    for pkg in ("turbine", "reduced_model", "multibody_model", "validation"):
        for f in sorted((root / pkg).rglob("*.py")):
            h.update(f.relative_to(root).as_posix().encode())
            h.update(f.read_bytes())
    for lib in ("numpy", "scipy", "numba", "exudyn"):
        h.update(f"{lib}={version(lib)}".encode())
    return h.hexdigest()


def job_key(fn, args: tuple, kwargs: dict) -> str:
    """The run-store key of a job: sha256 of the code (code_fingerprint), its function's module
    and qualified name and its pickled arguments (_stable_pickle: a progress flag or a timing
    changes no key)."""
    h = hashlib.sha256(code_fingerprint().encode())
    h.update(f"{fn.__module__}:{fn.__qualname__}".encode())
    h.update(_stable_pickle((tuple(args), sorted(kwargs.items()))))
    return h.hexdigest()


_KEPT_RUN_MODULES = ("turbine.", "reduced_model.", "multibody_model.", "validation.")
_NUMPY_RECONSTRUCTORS = {("numpy", "ndarray"), ("numpy", "dtype"), ("numpy.core.multiarray", "_reconstruct"),
                         ("numpy._core.multiarray", "_reconstruct"), ("numpy.core.multiarray", "scalar"),
                         ("numpy._core.multiarray", "scalar"), ("numpy.core.numeric", "_frombuffer"),
                         ("numpy._core.numeric", "_frombuffer")}
_BUILTINS = {"complex", "set", "frozenset", "slice", "range", "bytearray"}


class _KeptRunUnpickler(pickle.Unpickler):
    """Reads a kept run back, and nothing else: only this package's result classes, numpy's array
    and scalar reconstructors, numpy dtypes and plain builtins may be named in the file, so a
    stray or planted .pkl in the run store cannot make a resume call anything."""

    def find_class(self, module, name):
        if "." not in name:       # a dotted name would reach through a module to anything it imports
            if (module, name) in _NUMPY_RECONSTRUCTORS or (module == "builtins" and name in _BUILTINS):
                return super().find_class(module, name)
            if module.startswith(_KEPT_RUN_MODULES) or module == "numpy.dtypes":
                found = super().find_class(module, name)
                if isinstance(found, type) and found.__module__.startswith((*_KEPT_RUN_MODULES, "numpy")):
                    return found      # a class defined there (a result type, a dtype), not a function
        raise pickle.UnpicklingError(f"{module}.{name} is not part of a kept run")


class _RunStore:
    """Each job's result as <folder>/<job_key>.pkl, written atomically as soon as it is known."""

    def __init__(self, folder, jobs: dict):
        self.folder = Path(folder)
        self.folder.mkdir(parents=True, exist_ok=True)
        # every key before any job runs: a job may fill a cache in an argument another job shares
        self.keys = {k: job_key(fn, a, kw) for k, (fn, a, kw) in jobs.items()}

    def path(self, name) -> Path:
        return self.folder / f"{self.keys[name]}.pkl"

    def kept(self) -> dict:
        out = {}
        for name in self.keys:
            if self.path(name).is_file():
                with open(self.path(name), "rb") as f:
                    try:
                        out[name] = _KeptRunUnpickler(f).load()
                    except Exception as e:      # whatever a foreign or truncated file raises
                        from turbine.errors import ModelInputError
                        raise ModelInputError(f"--resume: {self.path(name)} is not a run ccatmd kept ({e}); "
                                              f"remove it or the folder's runs/ to compute that run again") from None
        return out

    def keep(self, name, result) -> None:
        from validation.output import atomic_path
        with atomic_path(self.path(name)) as tmp:
            with open(tmp, "wb") as f:
                pickle.dump(result, f, protocol=pickle.HIGHEST_PROTOCOL)


def _progress(label, done, total, t0):
    el = time.perf_counter() - t0
    eta = el / done * (total - done) if done else float("nan")
    bar = "#" * int(25 * done / max(total, 1))
    print(f"\r  {label} [{bar:<25}] {done}/{total} runs done, {el:5.0f} s, ETA {eta:5.0f} s", end="",
          file=sys.stderr, flush=True)


def run_jobs(jobs: dict, workers: int, progress: bool = True, label: str = "runs", scheduler: str | None = None,
             run_store: Path | None = None, resume: bool = False) -> dict:
    """{name: (fn, args, kwargs)} -> {name: fn(*args, **kwargs)}. workers = 1 (and no scheduler)
    runs them here, one after the other; more runs them on a local Dask cluster, or on the Dask
    scheduler at `scheduler`, longest first (the order given), with a progress bar of the runs
    done. With a run_store (a folder) each result is kept there as soon as it is known
    (job_key); resume=True loads the kept ones instead of running them. An exception in a job is
    raised here."""
    store = _RunStore(run_store, jobs) if run_store is not None else None
    out = store.kept() if store is not None and resume else {}
    todo = {k: job for k, job in jobs.items() if k not in out}
    if not todo or (not scheduler and (workers <= 1 or len(todo) <= 1)):
        for k, (fn, a, kw) in todo.items():
            out[k] = fn(*a, **kw)
            if store is not None:
                store.keep(k, out[k])
        return {k: out[k] for k in jobs}
    from dask.distributed import as_completed
    t0 = time.perf_counter()
    run_id = uuid.uuid4().hex[:8]      # task keys of their own on a scheduler other clients share
    with dask_client(min(workers, len(todo)), scheduler) as client:
        futs = {}
        for i, (k, (fn, a, kw)) in enumerate(todo.items()):
            # large arguments (cases with their load arrays) go to the workers as data, not in the graph
            a = [x if isinstance(x, (int, float, str, bool, type(None))) else client.scatter(x) for x in a]
            futs[client.submit(fn, *a, pure=False, key=f"ccatmd-{run_id}-{i}", **kw)] = k
        if progress:
            _progress(label, len(out), len(jobs), t0)
        for fut in as_completed(list(futs)):
            out[futs[fut]] = fut.result()
            if store is not None:
                store.keep(futs[fut], out[futs[fut]])
            if progress:
                _progress(label, len(out), len(jobs), t0)
    if progress:
        print("", file=sys.stderr)
    return {k: out[k] for k in jobs}
