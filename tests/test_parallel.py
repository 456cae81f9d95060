"""Independent runs on a local Dask cluster give what they give in this process, in order; kept
in a run store, a resume loads them instead of running them again."""
import math
import os
import subprocess
import sys
from pathlib import Path

import pytest

from validation.parallel import job_key, run_jobs


def _job(x, scale=1.0):
    return {"x": x, "y": math.sin(x) * scale}


def _logged_job(x, log):
    """A job that leaves a line in `log` each time it runs (in whichever process)."""
    with open(log, "a") as f:
        f.write(f"{x}\n")
    return math.cos(x)


def _calls(log: Path) -> list[float]:
    return sorted(float(s) for s in log.read_text().split()) if log.exists() else []


def test_run_jobs_parallel_equals_serial():
    jobs = {("a", k): (_job, (0.1 * k,), {"scale": 2.0}) for k in range(5)}
    serial = run_jobs(jobs, 1, progress=False)
    parallel = run_jobs(jobs, 2, progress=False)
    assert list(parallel) == list(jobs)
    assert parallel == serial


@pytest.mark.parametrize("workers", [1, 2])
def test_kept_runs_are_loaded_on_resume_not_run_again(workers, tmp_path):
    log, store = tmp_path / "calls.txt", tmp_path / "runs"
    jobs = {k: (_logged_job, (0.5 * k, str(log)), {}) for k in range(4)}
    first = run_jobs({k: jobs[k] for k in (0, 1)}, workers, progress=False, run_store=store)
    # one file per finished job, named by its inputs, no temporary left
    assert sorted(p.name for p in store.iterdir()) == sorted(f"{job_key(*jobs[k])}.pkl" for k in (0, 1))
    assert _calls(log) == [0.0, 0.5]
    resumed = run_jobs(jobs, workers, progress=False, run_store=store, resume=True)
    assert _calls(log) == [0.0, 0.5, 1.0, 1.5]          # only the two not kept ran
    assert list(resumed) == list(jobs) and resumed == {k: math.cos(0.5 * k) for k in jobs}
    assert resumed[0] == first[0]
    run_jobs(jobs, workers, progress=False, run_store=store)     # without resume: everything runs again
    assert len(_calls(log)) == 8


def test_run_jobs_on_an_existing_scheduler_equals_serial():
    from dask.distributed import LocalCluster
    jobs = {k: (_job, (0.3 * k,), {}) for k in range(3)}
    with LocalCluster(n_workers=1, threads_per_worker=1, processes=True, host="127.0.0.1",
                      dashboard_address=None) as cluster:
        assert run_jobs(jobs, 1, progress=False, scheduler=cluster.scheduler_address) == run_jobs(jobs, 1, progress=False)


KEY_SCRIPT = """
from multibody_model import MultibodyOptions, simulate
from turbine import load_turbine
from turbine.loads import make_loads
from validation.checks import ValidationPlan
from validation.checks.plan import case_options
from validation.checks.two_way_damping import decay_cases
from validation.damping import decay_damping
from validation.parallel import job_key
from validation.runs import build_case
tb = load_turbine()
plan = ValidationPlan(duration_s=4.0)
loads = make_loads(tb, 12.0, 0.1, 1, 4.0, 0.01, 12.1)
case = build_case(tb, case_options("ccatmd200", plan, "consistent"), loads=loads, design_loads=loads)[0]
damp_case, _, damp_pred = decay_cases(tb, plan)
keys = [job_key(simulate, (case, MultibodyOptions(progress=p)), {}) for p in (False, True)]
keys += [job_key(decay_damping, ("multibody", damp_case, damp_pred, MultibodyOptions()), {})]
keys += [job_key(simulate, (case, MultibodyOptions(n_elements=12)), {})]
print(" ".join(keys))
"""


def test_a_jobs_key_is_the_same_in_two_fresh_processes_and_ignores_the_progress_flag():
    out = []
    for hash_seed in ("1", "2"):
        env = dict(os.environ, PYTHONHASHSEED=hash_seed)
        r = subprocess.run([sys.executable, "-c", KEY_SCRIPT], capture_output=True, text=True, env=env, check=True)
        out.append(r.stdout.split())
    assert out[0] == out[1]                 # same inputs, other process (and string hashing): same key
    run, run_with_progress, decay, other_grid = out[0]
    assert run == run_with_progress         # a progress bar changes no result
    assert len({run, decay, other_grid}) == 3   # different inputs: different keys


class _Planted:
    """What a planted file could ask a plain unpickler to call."""

    def __reduce__(self):
        import os
        return (os.getpid, ())


def _short_str(text: str) -> bytes:
    return b"\x8c" + bytes([len(text)]) + text.encode()


# protocol 4's STACK_GLOBAL with a dotted name inside an allowed module: validation.parallel's `os`
THROUGH_A_MODULE = b"\x80\x04" + _short_str("validation.parallel") + _short_str("os.getpid") + b"\x93)R."


def test_a_planted_file_in_the_run_store_is_refused_not_run(tmp_path):
    import pickle

    from turbine.errors import ModelInputError
    jobs = {"a": (_job, (0.3,), {})}
    run_jobs(jobs, 1, progress=False, run_store=tmp_path)
    (kept,) = tmp_path.glob("*.pkl")
    for planted in (pickle.dumps(_Planted()), THROUGH_A_MODULE):
        assert pickle.loads(planted) == os.getpid()       # a plain unpickler would call it
        kept.write_bytes(planted)
        with pytest.raises(ModelInputError, match="not a run ccatmd kept"):
            run_jobs(jobs, 1, progress=False, run_store=tmp_path, resume=True)
