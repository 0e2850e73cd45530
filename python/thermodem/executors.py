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
import threading
import time

EXECUTORS = ("local", "mpi", "dask")
# After a stop request the running runs have this long to stop by themselves (Ctrl-C at the
# terminal reached them too; a second signal would end them at once, without their outputs)
# before they are sent SIGTERM (as the program's own calibrations and studies do).
STOP_GRACE_S = 10.0

_children = set()  # the runs this process is waiting for (a local executor's threads)
_children_lock = threading.Lock()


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
            return MPIPoolExecutor()
        return MPIPoolExecutor(max_workers=jobs)
    if name == "dask":
        return _dask_executor(jobs, scheduler)
    raise ValueError(f"executor '{name}': allowed are {', '.join(EXECUTORS)}")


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


def _write_status(path, record):
    tmp = path + ".partial"
    with open(tmp, "w") as f:
        json.dump(record, f, indent=2, sort_keys=True)
        f.write("\n")
    os.replace(tmp, path)


def _may_resume(out_dir, status_file, digest):
    """True when `out_dir` holds a checkpoint of a run of this very scenario: the status file
    (written as the run starts and again as it ends) has the scenario's digest."""
    try:
        with open(status_file) as f:
            same = json.load(f).get("digest") == digest
    except (OSError, ValueError):
        return False
    return same and os.path.exists(os.path.join(out_dir, "checkpoint.h5"))


def run_child(job):
    """Runs one job on this worker: `thermodem run` as a child process, waited for.

    job: program, scenario, out_dir, log (paths, relative to cwd when not absolute), cwd (or
    None), threads, figures; and optionally status_file and digest (the scenario's): the status
    file gets the digest as the run starts, and the result as it ends, so a result survives
    the client that asked for it; resume (True: continue from the run folder's checkpoint when
    the status file says it is of this digest, else start afresh). Returns a dict: exit_code,
    error (the run's error line when exit_code != 0), wall_s, host, resumed."""
    cwd = job.get("cwd")
    here = (lambda p: os.path.join(cwd, p)) if cwd else (lambda p: p)
    status_file = here(job["status_file"]) if job.get("status_file") else None
    resumed = bool(job.get("resume")) and status_file is not None and \
        _may_resume(here(job["out_dir"]), status_file, job.get("digest"))
    if status_file:
        _write_status(status_file, {"digest": job.get("digest", ""), "exit_code": None,
                                    "host": socket.gethostname(), "resumed": resumed})
    args = [job["program"], "run", job["scenario"], "-o", job["out_dir"],
            "--threads", str(job.get("threads", 1)), "--quiet"]
    args.append("--resume" if resumed else "--overwrite")
    if not job.get("figures", False):
        args.append("--no-figures")
    start = time.monotonic()
    os.makedirs(os.path.dirname(here(job["log"])) or ".", exist_ok=True)
    with open(here(job["log"]), "w") as log:
        try:
            child = subprocess.Popen(args, cwd=cwd, stdout=log, stderr=subprocess.STDOUT,
                                     stdin=subprocess.DEVNULL)
            with _children_lock:
                _children.add(child)
            try:
                exit_code = child.wait()
            finally:
                with _children_lock:
                    _children.discard(child)
        except OSError as e:
            log.write(f"error: cannot start {job['program']}: {e}\n")
            exit_code = 1
    if exit_code < 0:  # ended by a signal: as a shell reports it
        exit_code = 128 - exit_code
    result = {"exit_code": exit_code,
              "error": _last_error_line(here(job["log"])) if exit_code != 0 else "",
              "wall_s": time.monotonic() - start, "host": socket.gethostname(),
              "resumed": resumed}
    if status_file:
        _write_status(status_file, dict(result, digest=job.get("digest", "")))
    return result


def stop_local_children():
    """Asks the runs this process started to stop (SIGTERM: each writes its checkpoint and
    exits with code 4), as Ctrl-C in the terminal does (the runs share its process group)."""
    with _children_lock:
        for child in _children:
            with contextlib.suppress(OSError):
                child.send_signal(signal.SIGTERM)


def run_all(jobs, executor, *, interrupted=None, on_done=None, poll_s=0.2):
    """Submits every job to `executor` as run_child(job) and waits for them; their results in
    the order of `jobs` (None for a job that did not run).

    interrupted: a function that says a stop was asked (the C++ side's Ctrl-C flag while a
    calibration runs); then the jobs not yet started are cancelled and the running ones waited
    for (the local ones sent SIGTERM if they have not stopped within STOP_GRACE_S). on_done(index,
    result) is called as each job finishes. Ctrl-C in Python (KeyboardInterrupt) does the same
    and is raised again once the running jobs have ended."""
    futures = [executor.submit(run_child, job) for job in jobs]
    index = {f: i for i, f in enumerate(futures)}
    results = [None] * len(jobs)
    pending = set(futures)

    def collect(done):
        for f in done:
            if f.cancelled():
                continue
            results[index[f]] = f.result()
            if on_done:
                on_done(index[f], results[index[f]])

    def stop():
        nonlocal pending
        for f in pending:
            f.cancel()
        done, pending = concurrent.futures.wait(pending, timeout=STOP_GRACE_S)
        collect(done)
        stop_local_children()
        collect(concurrent.futures.wait(pending)[0])

    try:
        while pending:
            done, pending = concurrent.futures.wait(pending, timeout=poll_s)
            collect(done)
            if interrupted and interrupted():
                break
    except KeyboardInterrupt:
        stop()
        raise
    stop()
    return results


def launcher(executor, program):
    """A calibration's or a study's run launcher (thermodem._core): runs its batch of child
    runs on `executor` and returns their exit codes (-1: not started, after a stop request)."""
    from . import _core

    def launch(runs):
        jobs = [dict(r, program=program, cwd=None, resume=False) for r in runs]
        results = run_all(jobs, executor, interrupted=_core.interrupt_requested)
        return [-1 if r is None else r["exit_code"] for r in results]
    return launch
