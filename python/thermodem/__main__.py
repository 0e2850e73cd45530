"""`python3 -m thermodem sweep|calibrate|study borehole ...`: the commands that run many runs,
on an executor (--executor local|mpi|dask). `thermodem sweep ...` (and `thermodem calibrate`
or `thermodem study` with --executor mpi|dask) becomes this program, with the same arguments.

    mpiexec -n 4 python3 -m mpi4py.futures -m thermodem sweep S.toml -o OUT --executor mpi
    mpiexec -n 4 thermodem sweep S.toml -o OUT --executor mpi          # the same

Exit codes as the thermodem program's: 0 done, 2 bad input, 3 a run failed, 4 interrupted.
"""
import argparse
import os
import signal
import sys

from . import _core
from .executors import EXECUTORS, launcher, make_executor
from .studies import program_path
from .sweeps import sweep

EXIT_INPUT, EXIT_FAILED, EXIT_INTERRUPTED = 2, 3, 4


def _add_executor_options(p):
    p.add_argument("--jobs", type=int, default=2, help="runs at once on this machine (local, "
                   "or the workers of a local Dask cluster or of an MPI pool started alone)")
    p.add_argument("--executor", choices=EXECUTORS, default="local",
                   help="where the runs run (default local)")
    p.add_argument("--scheduler", help="the Dask scheduler's address (--executor dask)")
    p.add_argument("--threads", type=int, default=None, help="each run's OpenMP threads "
                   "(default: a sweep's [sweep] threads, else 1)")
    p.add_argument("--quiet", action="store_true", help="no progress lines")


def _parser():
    cli = argparse.ArgumentParser(prog="thermodem", description=__doc__.split("\n")[0])
    sub = cli.add_subparsers(dest="command", required=True)
    s = sub.add_parser("sweep", help="run a base scenario over key values and seeds")
    s.add_argument("sweep", help="sweep TOML file")
    s.add_argument("-o", "--output", required=True, help="output folder")
    s.add_argument("--no-figures", action="store_true", help="do not make sweep.png")
    _add_executor_options(s)
    c = sub.add_parser("calibrate", help="search micro-parameters for target E, σc, σt (ν)")
    c.add_argument("calibration", help="calibration TOML file")
    c.add_argument("-o", "--output", required=True, help="output folder")
    c.add_argument("--no-figures", action="store_true", help="do not make the PNG figures")
    _add_executor_options(c)
    st = sub.add_parser("study", help="one of the paper's studies")
    studies = st.add_subparsers(dest="study", required=True)
    b = studies.add_parser("borehole", help="heated borehole, homogeneous vs heterogeneous")
    b.add_argument("homogeneous")
    b.add_argument("heterogeneous")
    b.add_argument("-o", "--output", required=True, help="output folder")
    b.add_argument("--seeds", action="append", default=None,
                   help="[run] seeds of the heterogeneous runs (1,2,3; default 1)")
    _add_executor_options(b)
    return cli


def _run(args, executor):
    if args.command == "sweep":
        result = sweep(args.sweep, args.output, executor=executor, jobs=args.jobs,
                       verbose=not args.quiet, figure=not args.no_figures, threads=args.threads)
        if result.failed:
            print(f"sweep: {len(result.failed)} of {len(result.runs)} runs failed (see "
                  f"{args.output}/results.csv): {', '.join(result.failed)}", file=sys.stderr)
            return EXIT_FAILED
        unfinished = [r["run"] for r in result.rows if r["status"] != "finished"]
        if unfinished:  # stopped from outside (a run's own interrupt, a lost worker)
            print(f"sweep: {len(unfinished)} runs did not finish: {', '.join(unfinished)}; "
                  "run the sweep again to finish them", file=sys.stderr)
            return EXIT_INTERRUPTED
        return 0
    _core.set_program_path(program_path())
    launch = launcher(executor, program_path())
    threads = args.threads or 1
    if args.command == "calibrate":
        return _core.calibrate(args.calibration, args.output, jobs=args.jobs,
                               verbose=not args.quiet, figures=not args.no_figures,
                               launcher=launch, threads=threads)
    seeds = [int(s) for given in (args.seeds or ["1"]) for s in given.split(",")]
    return _core.study_borehole(args.homogeneous, args.heterogeneous, args.output, seeds=seeds,
                                jobs=args.jobs, verbose=not args.quiet, launcher=launch,
                                threads=threads)


def _ranks():
    """How many ranks an MPI launcher (mpiexec, srun) started this program on."""
    sizes = [os.environ.get(v, "1") for v in ("OMPI_COMM_WORLD_SIZE", "PMI_SIZE",
                                               "SLURM_STEP_NUM_TASKS")]
    return max(int(s) if s.isdigit() else 1 for s in sizes)


def _input_error(message):
    print(f"error: {message}", file=sys.stderr)
    return EXIT_INPUT


def main(argv=None):
    args = _parser().parse_args(argv)
    signal.signal(signal.SIGTERM, signal.default_int_handler)  # a stop request, as Ctrl-C
    if args.scheduler and args.executor != "dask":
        return _input_error("--scheduler is the address of a Dask scheduler: it needs "
                            "--executor dask")
    ranks = _ranks()
    if ranks > 1 and args.executor != "mpi":
        print(f"error: started by mpiexec on {ranks} ranks: give --executor mpi (else every "
              "rank would run the whole sweep into the same folder)", file=sys.stderr)
        return EXIT_INPUT
    if args.jobs < 1 or (args.threads is not None and args.threads < 1):
        return _input_error("--jobs and --threads: at least 1")
    if args.command == "study" and not all(
            s.strip().isdigit() for given in (args.seeds or ["1"]) for s in given.split(",")):
        return _input_error(f"--seeds: integers >= 0 separated by commas, got {args.seeds}")
    try:
        with make_executor(args.executor, args.jobs, args.scheduler) as executor:
            return _run(args, executor)
    except _core.InputError as e:
        return _input_error(e)
    except ImportError as e:
        return _input_error(f"--executor {args.executor} needs the Python module '{e.name}' "
                            "(Debian: python3-mpi4py and openmpi-bin for mpi, "
                            "python3-distributed for dask)")
    except (_core.RunError, OSError) as e:  # OSError: the program not found, a folder
        print(f"run stopped: {e}", file=sys.stderr)
        return EXIT_FAILED
    except KeyboardInterrupt as e:
        print(str(e) or "interrupted", file=sys.stderr)
        return EXIT_INTERRUPTED


if __name__ == "__main__":
    sys.exit(main())
