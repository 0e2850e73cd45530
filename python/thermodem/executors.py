"""Where many runs run: any concurrent.futures.Executor.

Sweeps, calibrations and studies hand each run to an executor as one call of `run_child(job)`,
which starts one `thermodem run` process on the worker that got it (its threads set by the
job) and waits for it; the run's outputs go to its folder (a shared file system on a cluster).

    make_executor("local", jobs=2)      # runs as child processes of this machine, 2 at once
    make_executor("mpi")                # mpi4py's MPIPoolExecutor: the other ranks of mpiexec
    make_executor("dask", scheduler="tcp://head:8786")   # a dask.distributed cluster (or the
                                                         # path of its scheduler file)

Any other Executor works as well (thermodem.sweep(..., executor=my_executor)).
"""
import concurrent.futures
import contextlib
import json
import os
import signal
import socket
import subprocess
import time

EXECUTORS = ("local", "mpi", "dask")
# How often mpi4py's pool polls for work and results (its default: 1 ms). Runs take seconds:
# 20 ms of latency is nothing, and the idle ranks wake 20 times less often (on this 2-core
# machine the two measured the same: docs/performance.md).
MPI_POLL_S = 0.02
# After a stop request the running runs have this long to stop by themselves (Ctrl-C at the
# terminal reached them too; a second signal would end them at once, without their outputs)
# before they are sent SIGTERM (as the program's own calibrations and studies do, kStopGrace).
STOP_GRACE_S = float(os.environ.get("THERMODEM_STOP_GRACE_S", "10"))


def make_executor(name, jobs=2, scheduler=None):
    """An executor by name: a context manager that shuts it (and a local Dask cluster) down.

    local: a thread pool of `jobs` threads, each starting and waiting for one child process
    (the runs are processes; the threads only wait). mpi: mpi4py.futures.MPIPoolExecutor; under
    `mpiexec -n N python3 -m mpi4py.futures -m thermodem ...` its workers are ranks 1..N-1,
    alone it spawns `jobs` workers. dask: the client of the scheduler at `scheduler` (an
    address, or a scheduler file), or of a local cluster of `jobs` single-threaded worker
    processes."""
    if name == "local":
        return concurrent.futures.ThreadPoolExecutor(max_workers=jobs)
    if name == "mpi":
        from mpi4py import MPI
        from mpi4py.futures import MPIPoolExecutor
        if MPI.COMM_WORLD.Get_size() > 1:  # started by mpiexec: the pool is the other ranks
            _check_shared_pool()
            return MPIPoolExecutor(backoff=MPI_POLL_S)
        return MPIPoolExecutor(max_workers=jobs, backoff=MPI_POLL_S)
    if name == "dask":
        return _dask_executor(jobs, scheduler)
    raise ValueError(f"executor '{name}': allowed are {', '.join(EXECUTORS)}")


def _check_shared_pool():
    """Under mpiexec the other ranks are the pool only when `python3 -m mpi4py.futures` runs
    this program (thermodem's command line does); otherwise every rank would be a client."""
    from mpi4py.futures import _lib
    if getattr(_lib, "SharedPool", "unknown") is None:
        from . import _core
        raise _core.InputError(
            "--executor mpi under mpiexec: start `python3 -m mpi4py.futures -m thermodem ...` "
            "(or `thermodem ...`, which does), else every rank runs all of it")


@contextlib.contextmanager
def _dask_executor(jobs, scheduler):
    from distributed import Client, LocalCluster
    cluster = None
    if scheduler and os.path.isfile(scheduler):  # a scheduler file (dask scheduler --scheduler-file)
        client = Client(scheduler_file=scheduler)
    elif scheduler:
        client = Client(scheduler)
    else:
        cluster = LocalCluster(n_workers=jobs, threads_per_worker=1, processes=True,
                               dashboard_address=None)
        client = Client(cluster)
    try:
        executor = client.get_executor(pure=False)  # a concurrent.futures.Executor
        yield executor
        executor.shutdown(wait=True)
    finally:
        client.close()
        if cluster is not None:
            cluster.close()


def _last_error_line(log):
    """The error a run printed ("error: ...", "run stopped: ...", "internal error: ..."), else
    the last line of its log."""
    try:
        with open(log, errors="replace") as f:
            lines = [ln.strip() for ln in f if ln.strip()]
    except OSError:
        return ""
    for line in reversed(lines):
        if line.startswith(("error:", "run stopped:", "internal error:")):
            return line
    return lines[-1] if lines else ""


def write_file_atomic(path, text):
    """Writes `text` to PATH.partial, then renames it: a reader sees the old file or the new
    one, never half of one."""
    with open(path + ".partial", "w") as f:
        f.write(text)
    os.replace(path + ".partial", path)


def _write_status(path, record):
    write_file_atomic(path, json.dumps(record, indent=2, sort_keys=True) + "\n")


def _may_resume(out_dir, status_file, digest):
    """True when `out_dir` holds a checkpoint of a run of this very scenario: the status file
    (written as the run starts and again as it ends) has the scenario's digest."""
    try:
        with open(status_file) as f:
            same = json.load(f).get("digest") == digest
    except (OSError, ValueError):
        return False
    return same and os.path.exists(os.path.join(out_dir, "checkpoint.h5"))


def _start_run(job, here, resumed):
    """Starts the job's `thermodem run` (its output in the log); the Popen, or None with the
    reason written to the log."""
    args = [job["program"], "run", job["scenario"], "-o", job["out_dir"],
            "--threads", str(job.get("threads", 1)), "--quiet"]
    args.append("--resume" if resumed else "--overwrite")
    if not job.get("figures", False):
        args.append("--no-figures")
    os.makedirs(os.path.dirname(here(job["log"])) or ".", exist_ok=True)
    log = open(here(job["log"]), "w")
    try:
        return subprocess.Popen(args, cwd=job.get("cwd"), stdout=log, stderr=subprocess.STDOUT,
                                stdin=subprocess.DEVNULL)
    except OSError as e:
        log.write(f"error: cannot start {job['program']}: {e}\n")
        return None
    finally:
        log.close()


def _wait(child, stop_file, poll_s=0.2):
    """Waits for the run; once `stop_file` exists the run has STOP_GRACE_S to stop by itself (a
    Ctrl-C at the terminal reached it too), then it is sent SIGTERM, once. Returns its exit
    code (128 + N for signal N) and whether a stop was asked."""
    asked_at = None
    while True:
        try:
            code = child.wait(timeout=poll_s)
            return (128 - code if code < 0 else code), asked_at is not None
        except subprocess.TimeoutExpired:
            pass
        if asked_at is None and stop_file and os.path.exists(stop_file):
            asked_at = time.monotonic()
        if asked_at is not None and time.monotonic() - asked_at > STOP_GRACE_S:
            with contextlib.suppress(OSError):
                child.send_signal(signal.SIGTERM)
            asked_at = float("inf")  # sent: no second signal


def run_child(job):
    """Runs one job on this worker: `thermodem run` as a child process, waited for.

    job: program, scenario, out_dir, log (paths, relative to cwd when not absolute), cwd (or
    None), threads, figures; optionally status_file and digest (the scenario's): the status
    file gets the digest as the run starts and the result as it ends, so a result survives the
    client that asked for it; resume (True: continue from the run folder's checkpoint when the
    status file says it is of this digest, else start afresh, a checkpoint of another scenario
    removed first); stop_file (the client's stop request: a job not yet started returns at once
    with exit_code None, a running one is asked to stop). Returns a dict: exit_code, error (the
    run's error line when exit_code != 0), wall_s, host, resumed, stopped."""
    cwd = job.get("cwd")
    here = (lambda p: os.path.join(cwd, p)) if cwd else (lambda p: p)
    stop_file = here(job["stop_file"]) if job.get("stop_file") else None
    result = {"exit_code": None, "error": "", "wall_s": 0.0, "host": socket.gethostname(),
              "resumed": False, "stopped": True}
    if stop_file and os.path.exists(stop_file):
        return result  # asked to stop before it started: not run
    status_file = here(job["status_file"]) if job.get("status_file") else None
    out_dir = here(job["out_dir"])
    resumed = bool(job.get("resume")) and status_file is not None and \
        _may_resume(out_dir, status_file, job.get("digest"))
    if not resumed:  # a checkpoint of another scenario must not be resumed later
        with contextlib.suppress(FileNotFoundError):
            os.remove(os.path.join(out_dir, "checkpoint.h5"))
    if status_file:
        _write_status(status_file, dict(result, digest=job.get("digest", ""), resumed=resumed,
                                        stopped=False))
    start = time.monotonic()
    child = _start_run(job, here, resumed)
    exit_code, stopped = _wait(child, stop_file) if child else (1, False)
    result.update(exit_code=exit_code, wall_s=time.monotonic() - start, resumed=resumed,
                  stopped=stopped,
                  error=_last_error_line(here(job["log"])) if exit_code != 0 else "")
    if status_file:
        _write_status(status_file, dict(result, digest=job.get("digest", "")))
    return result


def run_all(jobs, executor, stop_file, *, interrupted=None, on_done=None, poll_s=0.2):
    """Submits every job to `executor` as run_child(job) and waits for all of them; their
    results in the order of `jobs` (exit_code None: not started, after a stop).

    A stop (interrupted() true: the C++ side's Ctrl-C flag while a calibration runs; or Ctrl-C
    / SIGTERM in Python, KeyboardInterrupt) creates `stop_file` (on a file system the workers
    see): jobs not yet started return at once, running ones are asked to stop (run_child), and
    all are waited for; a KeyboardInterrupt is raised again then. An executor's own failure for
    a job (a lost worker, an exception in run_child) is that job's result, exit code 1, with
    the error. on_done(index, result) is called as each job finishes."""
    with contextlib.suppress(FileNotFoundError):
        os.remove(stop_file)  # of an earlier batch
    jobs = [dict(job, stop_file=stop_file) for job in jobs]
    results = [None] * len(jobs)
    index, pending = {}, set()

    def collect(done):
        for f in done:
            try:
                results[index[f]] = f.result()
            except Exception as e:  # noqa: BLE001 - the executor's failure: this job's result
                results[index[f]] = {"exit_code": 1, "error": f"executor: {e!r}", "wall_s": 0.0,
                                     "host": "", "resumed": False, "stopped": False}
            if on_done:
                on_done(index[f], results[index[f]])

    def stop():
        open(stop_file, "w").close()
        try:
            collect(concurrent.futures.wait(pending)[0])
        finally:
            os.remove(stop_file)

    try:
        for i, job in enumerate(jobs):
            f = executor.submit(run_child, job)
            index[f] = i
            pending.add(f)
        while pending:
            done, pending = concurrent.futures.wait(pending, timeout=poll_s)
            collect(done)
            if interrupted and interrupted():
                stop()
                break
    except KeyboardInterrupt:
        stop()
        raise
    return results  # every future collected: by the loop, or by stop()


def launcher(executor, program):
    """A calibration's or a study's run launcher (thermodem._core): runs its batch of child
    runs on `executor` and returns their exit codes (-1: not started, after a stop request).
    Paths are made absolute (the workers' folders may differ from the client's); the stop
    file is beside the first run's folder."""
    from . import _core

    def launch(runs):
        absolute = ("scenario", "out_dir", "log")
        jobs = [dict(r, program=program, cwd=None, resume=False,
                     **{k: os.path.abspath(r[k]) for k in absolute}) for r in runs]
        stop_file = os.path.join(os.path.dirname(jobs[0]["out_dir"]), ".stop") if jobs else ""
        results = run_all(jobs, executor, stop_file, interrupted=_core.interrupt_requested)
        return [-1 if r["exit_code"] is None else r["exit_code"] for r in results]
    return launch
