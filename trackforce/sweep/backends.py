"""Where the cases run: ``local`` (this machine's cores, by threads or processes) or ``ray``.

Each backend takes the tasks and calls ``on_result(task, CaseResult)`` in the calling thread as
each case finishes, in whatever order they finish; the summary orders rows by case index, so
it is the same whatever the backend and the number of workers. A case that raises, or whose
worker is lost, comes back as a row of status 3 with the reason: never a lost sweep.

``warp`` (``warp_backend``, the extra ``warp``) runs the cases that share a vehicle layout as the
worlds of one MuJoCo Warp batch.

Threads are the local default: the run loop releases the GIL, and a thread needs no process
start nor a second load of the compiled kernels (README, "Sweeps", has the measurement).
"""

from __future__ import annotations

import os
from collections.abc import Callable
from concurrent.futures import FIRST_COMPLETED, Future, ProcessPoolExecutor, ThreadPoolExecutor, wait
from pathlib import Path

from .run import STATUS_DIVERGED, CaseResult, Task, run_case

__all__ = ["BACKENDS", "LOCAL_WORKERS", "run_local", "run_ray"]

BACKENDS = ("local", "ray", "warp")
LOCAL_WORKERS = ("threads", "processes")

OnResult = Callable[[Task, CaseResult], None]


def _lost(task: Task, reason: str) -> CaseResult:
    """The row of a case whose run raised or whose worker was lost (status 3)."""
    from .metrics import METRICS
    from .run import expect_keys

    row = {name: float("nan") for name in (*METRICS, *expect_keys(task.case), "wall_time")}
    row.update(status=STATUS_DIVERGED, message=" ".join(reason.split()))
    return CaseResult(row=row)


def run_local(tasks: list[Task], on_result: OnResult, jobs: int | None = None,
              workers: str = "threads") -> None:
    """Run the tasks on ``jobs`` threads or processes (default: the machine's cores)."""
    jobs = max(1, min(len(tasks) or 1, jobs or os.cpu_count() or 1))
    if workers == "threads":
        pool = ThreadPoolExecutor(max_workers=jobs)
    else:
        import multiprocessing
        pool = ProcessPoolExecutor(max_workers=jobs, mp_context=multiprocessing.get_context("spawn"))
    with pool:
        pending: dict[Future, Task] = {pool.submit(run_case, t): t for t in tasks}
        try:
            while pending:
                done, _ = wait(pending, timeout=0.2, return_when=FIRST_COMPLETED)
                for future in done:
                    task = pending.pop(future)
                    try:
                        result = future.result()
                    except Exception as err:   # a worker process died, or a bug in one case
                        result = _lost(task, f"the case's worker failed: {type(err).__name__}: {err}")
                    on_result(task, result)
        finally:
            for future in pending:
                future.cancel()


def run_ray(tasks: list[Task], on_result: OnResult, address: str | None = None,
            jobs: int | None = None) -> None:
    """Run each task as a Ray task on the cluster at ``address``, or on a local Ray instance of
    ``jobs`` CPUs when None; results stream back as the tasks finish.

    The package reaches the workers through Ray's runtime environment: on a cluster, shipped
    as a Python module (with its vehicle models); on a local instance, the workers import the
    driver's own copy (``PYTHONPATH``), so they share its compiled-kernel cache.
    """
    import ray

    if not ray.is_initialized():
        kwargs = dict(include_dashboard=False, log_to_driver=False, configure_logging=False,
                      runtime_env=_runtime_env(address))
        if address is None:
            kwargs["num_cpus"] = jobs or os.cpu_count() or 1
        ray.init(address=address, **kwargs)
    remote = ray.remote(num_cpus=1, max_retries=1)(run_case)
    pending = {remote.remote(t): t for t in tasks}
    while pending:
        done, _ = ray.wait(list(pending), num_returns=1)
        for ref in done:
            task = pending.pop(ref)
            try:
                result = ray.get(ref)
            except Exception as err:   # ray.exceptions.RayError: the task raised, a worker died
                result = _lost(task, f"the Ray task failed: {type(err).__name__}: {err}")
            on_result(task, result)


def _runtime_env(address: str | None) -> dict:
    import trackforce

    package = Path(trackforce.__file__).resolve().parent
    if address is None:
        paths = [str(package.parent), *os.environ.get("PYTHONPATH", "").split(os.pathsep)]
        return {"env_vars": {"PYTHONPATH": os.pathsep.join(p for p in paths if p)}}
    return {"py_modules": [str(_shippable(package))],
            "excludes": ["__pycache__", "*.nbi", "*.nbc"]}


def _shippable(package: Path) -> Path:
    """The package folder as a wheel lays it out (the built-in models in ``trackforce/mjcf``):
    itself when it holds them, else a copy beside a checkout's ``mjcf/`` in a temporary folder."""
    import shutil
    import tempfile

    from trackforce.mj.vehicles import mjcf_root

    models = mjcf_root()
    if models.parent == package:
        return package
    target = Path(tempfile.mkdtemp(prefix="trackforce-ray-")) / "trackforce"
    ignore = shutil.ignore_patterns("__pycache__", "*.nbi", "*.nbc")
    shutil.copytree(package, target, ignore=ignore)
    shutil.copytree(models, target / "mjcf", ignore=ignore)
    return target
