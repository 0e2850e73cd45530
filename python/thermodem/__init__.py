"""thermodem: thermo-mechanically coupled DEM of sphero-polygon grains, from Python.

    import thermodem
    sc = thermodem.Scenario.from_file("examples/granite_ucs_voronoi.toml")
    sc["run.steps"] = 20000
    sim = thermodem.Simulation(sc, "out/ucs")
    while not sim.finished:
        sim.step(100)
        print(sim.step_count, sim.positions[:, 1].mean())
    sim.finish()
    run = thermodem.read_run("out/ucs")     # summary, history and cracks as numpy arrays
    result = thermodem.sweep("rates.toml", "out/rates", executor=ex)   # many runs, any Executor

docs/python.md documents the package.
"""
from . import _core
from ._core import InputError, RunError
from .run_folder import RunFolder, read_run
from .scenario import Scenario
from .simulation import Simulation
from .executors import make_executor
from .studies import calibrate, program_path, study
from .sweeps import Sweep, SweepResult, sweep

__version__ = _core.version
__all__ = ["Scenario", "Simulation", "RunFolder", "read_run", "calibrate", "study", "sweep",
           "Sweep", "SweepResult", "make_executor", "program_path", "InputError", "RunError",
           "check"]


def check(path):
    """Builds the scenario file and describes it (`thermodem check`); InputError if it cannot."""
    return _core.check(str(path))
