"""Calibrations and studies: they start the `thermodem` program as child runs (one process per
run), found next to this package (the build tree or the install) or by $THERMODEM_PROGRAM; on
this machine (`jobs` at once) or on any concurrent.futures.Executor (thermodem.executors)."""
import os
import shutil

from . import _core

_HERE = os.path.dirname(os.path.abspath(__file__))


def program_path():
    """The thermodem program this package belongs to."""
    candidates = [os.environ.get("THERMODEM_PROGRAM"),
                  os.path.join(_HERE, "..", "..", "thermodem"),               # BUILD/python/thermodem
                  os.path.join(_HERE, "..", "..", "..", "..", "bin", "thermodem"),  # PREFIX/lib/python3/dist-packages
                  shutil.which("thermodem")]
    for c in candidates:
        if c and os.path.isfile(c) and os.access(c, os.X_OK):
            return os.path.realpath(c)
    raise FileNotFoundError("the thermodem program was not found next to the package; set "
                            "THERMODEM_PROGRAM")


def _with_program():
    _core.set_program_path(program_path())


def _launcher(executor):
    if executor is None:
        return None
    from .executors import launcher
    return launcher(executor, program_path())


def calibrate(calibration, out, *, jobs=2, verbose=False, figures=True, executor=None,
              threads=1):
    """`thermodem calibrate CALIBRATION -o OUT`: NLopt over paired UCS/Brazilian runs, on
    `executor` (default: `jobs` child processes at once), each run with `threads` threads.
    Returns the exit code; the results are in OUT (calibration.json, fit_history.csv)."""
    _with_program()
    return _core.calibrate(str(calibration), str(out), jobs=jobs, verbose=verbose,
                           figures=figures, launcher=_launcher(executor), threads=threads)


class study:
    """The paper's studies."""

    @staticmethod
    def borehole(homogeneous, heterogeneous, out, *, seeds=(1,), jobs=2, verbose=False,
                 executor=None, threads=1):
        """`thermodem study borehole`: homogeneous vs heterogeneous heated-borehole runs (on
        `executor`, default `jobs` child processes at once; `threads` each) and their comparison
        (OUT/report.md, study.json, figures). Returns the exit code."""
        _with_program()
        return _core.study_borehole(str(homogeneous), str(heterogeneous), str(out),
                                    seeds=list(seeds), jobs=jobs, verbose=verbose,
                                    launcher=_launcher(executor), threads=threads)


try:  # figures of Python runs (python -m thermodem.figures) find the package by the program
    _with_program()
except FileNotFoundError:
    pass
