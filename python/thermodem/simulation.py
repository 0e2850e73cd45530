"""One run of a scenario: step it, look at its grains, change its boundary conditions.

Arrays such as `positions` are numpy views of the engine's own arrays (no copy; writing into
them changes the state); a staged run's are copies (each stage has its own world).
"""
import os

from . import _core
from .run_folder import RunFolder
from .scenario import Scenario


class Simulation:
    """A run of `scenario` (a file path, a Scenario, a dict or TOML text) into folder `out`.

    Building it builds the specimen (bad input raises InputError and writes nothing); the
    run folder is written from the first `step`/`run`. threads: OpenMP threads (0: all);
    resume: continue from OUT/checkpoint.h5; overwrite: replace the results of a non-empty
    folder; max_steps: stop as interrupted after this DEM step; verbose: progress on stderr;
    figures: make the PNG figures at the end (python -m thermodem.figures).
    """

    def __init__(self, scenario, out, *, threads=0, resume=False, overwrite=False, max_steps=0,
                 verbose=False, figures=False, origin="scenario.toml"):
        options = dict(threads=threads, resume=resume, overwrite=overwrite,
                       max_steps=max_steps, verbose=verbose, figures=figures)
        out = str(out)
        if isinstance(scenario, dict):
            scenario = Scenario.from_dict(scenario, origin)
        if isinstance(scenario, Scenario):
            self._core = _core.Simulation.from_toml(scenario.to_toml(), scenario.origin, out,
                                                    **options)
        elif isinstance(scenario, str) and "\n" in scenario:
            self._core = _core.Simulation.from_toml(scenario, os.path.abspath(origin), out,
                                                    **options)
        else:
            self._core = _core.Simulation.from_file(str(scenario), out, **options)

    def step(self, n=1):
        """Advances by up to n units (`step_unit`: DEM steps, or increments of a quasi-static
        coupled run); returns the units done. Ctrl-C raises KeyboardInterrupt with the run
        ended as interrupted (checkpoint written: Simulation(..., resume=True) continues it; a
        heat-only run has no checkpoint and is rerun)."""
        return self._core.step(n)

    def run(self, callback=None, every=1):
        """Runs to the end and writes the results; returns the exit code (0; 4: interrupted).
        With `callback`, calls callback(self) after every `every` units (it may change the
        boundary conditions); a callback that returns True ends the run there (resumable)."""
        if callback is None:
            return self._core.run()
        while not self._core.finished:
            self._core.step(every)
            if callback(self) is True:
                break
        return self._core.finish()

    def on_history_row(self, callback):
        """Calls callback(row) at each history row as history.csv gets it (row: a dict column ->
        value; every stage of a staged run; from the resumed state on after a resume). Add it
        before the run starts (the first step, or reading an array view such as `positions`,
        starts it); it must not step this simulation. An exception it raises ends the run and
        reaches the caller."""
        self._core.on_history_row(callback)

    def on_snapshot(self, callback):
        """Calls callback(time_s) at each snapshot time, when the run writes its VTK series
        (time_s: the DEM clock, a coupled run's thermal time, a heat-only run's lattice time),
        after those files are written; in a run with grains the callback may read the array
        views (your own snapshot format); it must not step. Add it before the run starts."""
        self._core.on_snapshot(callback)

    def finish(self):
        """Writes the results where the run stands (before its end: as interrupted)."""
        return self._core.finish()

    def results(self):
        """The run folder (after finish): summary, history and cracks."""
        return RunFolder(self._core.out_dir)

    def __getattr__(self, name):
        # the engine's state and controls: positions, velocities, angles, temperatures,
        # forces, torques, bond_broken, bond_forces, grain_stresses(), group(name),
        # prescribe_velocity(...), set_platen_velocity(...), finished, stop_reason, ...
        return getattr(self.__dict__["_core"], name)

    def __dir__(self):
        return sorted(set(super().__dir__()) | set(dir(self._core)))

    def __repr__(self):
        return (f"Simulation({self._core.scenario_file!r} -> {self._core.out_dir!r}, "
                f"{self._core.kind}, {self._core.stop_reason})")
