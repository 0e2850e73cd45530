#!/usr/bin/env python3
"""A sweep of 8 small runs on 2 workers against the same runs one after another
(docs/performance.md, "Sweeps").

    PYTHONPATH=build/release/python /usr/bin/python3 bench/sweep_speedup.py [--repeat 2]

bench/sweep8.toml: the toy compression test (tests/app/toy_ucs.toml, 112 grains, ~1.8 s a
run), 4 bond strengths x 2 friction coefficients. Each repetition times, in this order on the
same machine:
  local    thermodem.sweep on the local executor, 2 runs at once
  mpi      `mpiexec -n 3 thermodem sweep --executor mpi` (a client and 2 worker ranks; the
           time includes starting MPI and the three interpreters, which `mpi start` measures
           alone: `mpiexec -n 3 python3 -m mpi4py.futures -c "import thermodem"`)
  dask     thermodem.sweep on a Dask LocalCluster of 2 single-threaded workers (the cluster
           started before the clock)
and a serial run (the sweep's 8 scenarios as `thermodem run --threads 1`, one after another)
comes before the first repetition and after each one. It prints each time over
the mean of the two serial times around it (the machine is shared and its speed drifts: only
ratios of neighbouring runs compare), their medians over the repetitions, and the executor
overhead per run: (workers x sweep time - the sum of the runs' own wall times, as their
workers measured them) / runs, i.e. the worker time not spent in a `thermodem run`, per run.
"""
import argparse
import json
import os
import shutil
import statistics
import subprocess
import tempfile
import time

import thermodem

HERE = os.path.dirname(os.path.abspath(__file__))
SWEEP = os.path.join(HERE, "sweep8.toml")
WORKERS = 2


def env():
    e = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1",
             OMPI_MCA_rmaps_base_oversubscribe="1")
    e["PYTHONPATH"] = os.path.dirname(os.path.dirname(thermodem.__file__))
    return e


def run_walls(out):
    return [json.load(open(os.path.join(out, "runs", f)))["wall_s"]
            for f in sorted(os.listdir(os.path.join(out, "runs"))) if f.endswith(".status.json")]


def serial(work, names):
    folder = os.path.join(work, "serial")
    shutil.copytree(os.path.join(work, "scenarios_source"), os.path.join(folder, "scenarios"))
    start = time.perf_counter()
    for name in names:
        subprocess.run([thermodem.program_path(), "run", f"scenarios/{name}.toml", "-o",
                        f"runs/{name}", "--threads", "1", "--quiet", "--no-figures"],
                       cwd=folder, check=True)
    return time.perf_counter() - start, None


def local(work, _):
    out = os.path.join(work, "local")
    start = time.perf_counter()
    thermodem.sweep(SWEEP, out, jobs=WORKERS, figure=False)
    return time.perf_counter() - start, run_walls(out)


def mpi(work, _):
    out = os.path.join(work, "mpi")
    start = time.perf_counter()
    subprocess.run(["mpiexec", "-n", str(WORKERS + 1), thermodem.program_path(), "sweep", SWEEP,
                    "-o", out, "--executor", "mpi", "--quiet", "--no-figures"], env=env(),
                   check=True)
    return time.perf_counter() - start, run_walls(out)


def mpi_start(work, _):
    start = time.perf_counter()
    subprocess.run(["mpiexec", "-n", str(WORKERS + 1), "/usr/bin/python3", "-m", "mpi4py.futures",
                    "-c", "import thermodem"], env=env(), check=True)
    return time.perf_counter() - start, None


def dask(work, _):
    out = os.path.join(work, "dask")
    with thermodem.make_executor("dask", jobs=WORKERS) as executor:
        start = time.perf_counter()
        thermodem.sweep(SWEEP, out, executor=executor, figure=False)
        wall = time.perf_counter() - start
    return wall, run_walls(out)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--repeat", type=int, default=2)
    args = ap.parse_args()
    sweep = thermodem.Sweep.from_file(SWEEP)
    names = [name for name, _, _ in sweep.points()]
    results = {k: [] for k in ("serial", "local", "mpi", "mpi_start", "dask")}
    overheads = {k: [] for k in ("local", "mpi", "dask")}
    with tempfile.TemporaryDirectory() as top:
        def timed(kind, fn, rep):
            work = os.path.join(top, f"{kind}_{rep}")
            os.makedirs(os.path.join(work, "scenarios_source"))
            for name, values, seed in sweep.points():
                with open(os.path.join(work, "scenarios_source", name + ".toml"), "w") as f:
                    f.write(sweep.scenario(values, seed).to_toml())
            wall, walls = fn(work, names)
            results[kind].append(wall)
            line = f"rep {rep} {kind:9s} {wall:6.2f} s"
            if walls is not None:
                assert len(walls) == len(names), walls
                overheads[kind].append((WORKERS * wall - sum(walls)) / len(names))
                line += f"  overhead/run {overheads[kind][-1]:.3f} s"
            print(line, flush=True)
            shutil.rmtree(work)

        timed("serial", serial, 0)
        for rep in range(1, args.repeat + 1):  # each repetition between two serial runs
            for kind, fn in (("local", local), ("mpi", mpi), ("mpi_start", mpi_start),
                             ("dask", dask)):
                timed(kind, fn, rep)
            timed("serial", serial, rep)
    bases = [(a + b) / 2 for a, b in zip(results["serial"], results["serial"][1:])]

    def ratios(times):
        return [t / b for t, b in zip(times, bases)]
    print(f"\n{len(names)} runs, {WORKERS} workers, {args.repeat} repetitions; serial "
          f"{', '.join(f'{t:.2f}' for t in results['serial'])} s")
    for kind in ("local", "mpi", "dask"):
        r = ratios(results[kind])
        print(f"{kind:6s} time / serial {', '.join(f'{x:.3f}' for x in r)}: median "
              f"{statistics.median(r):.3f}; overhead per run median "
              f"{statistics.median(overheads[kind]):.3f} s")
    r = ratios([a - b for a, b in zip(results["mpi"], results["mpi_start"])])
    print(f"mpi start alone median {statistics.median(results['mpi_start']):.2f} s; mpi less its "
          f"start: median {statistics.median(r):.3f}")


if __name__ == "__main__":
    main()
