"""Independent runs on a local Dask cluster give what they give in this process, in order."""
import math

from validation.parallel import run_jobs


def _job(x, scale=1.0):
    return {"x": x, "y": math.sin(x) * scale}


def test_run_jobs_parallel_equals_serial():
    jobs = {("a", k): (_job, (0.1 * k,), {"scale": 2.0}) for k in range(5)}
    serial = run_jobs(jobs, 1, progress=False)
    parallel = run_jobs(jobs, 2, progress=False)
    assert list(parallel) == list(jobs)
    assert parallel == serial
