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
# The public names load on first use (PEP 562): a worker that only runs runs
# (thermodem.executors.run_child, unpickled by an MPI rank or a Dask worker) imports neither
# numpy nor the compiled module.
_PUBLIC = {"InputError": "_core", "RunError": "_core", "RunFolder": "run_folder",
           "read_run": "run_folder", "Scenario": "scenario", "Simulation": "simulation",
           "make_executor": "executors", "calibrate": "studies", "program_path": "studies",
           "study": "studies", "Sweep": "sweeps", "SweepResult": "sweeps", "sweep": "sweeps"}
__all__ = ["Scenario", "Simulation", "RunFolder", "read_run", "calibrate", "study", "sweep",
           "Sweep", "SweepResult", "make_executor", "program_path", "InputError", "RunError",
           "check"]


def _load():
    """Imports the whole API into the package (studies also tells _core where the program is,
    which figures of Python runs need)."""
    import importlib
    for name, module in _PUBLIC.items():
        globals()[name] = getattr(importlib.import_module(f".{module}", __name__), name)
    globals()["__version__"] = importlib.import_module("._core", __name__).version


def __getattr__(name):
    if name in _PUBLIC or name in ("__version__", "_core"):
        _load()
        return globals()[name]
    raise AttributeError(f"module 'thermodem' has no attribute '{name}'")


def __dir__():
    return sorted(set(globals()) | set(_PUBLIC) | {"__version__"})


def check(path):
    """Builds the scenario file and describes it (`thermodem check`); InputError if it cannot."""
    from . import _core
    return _core.check(str(path))
