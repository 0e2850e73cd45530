"""Parameter sweeps: one base scenario run over a grid or a list of key values and seeds.

    sw = thermodem.Sweep.from_file("studies/rate_sweep.toml")
    # or: thermodem.Sweep("examples/granite_ucs_voronoi.toml",
    #                     {"test.strain_rate_per_s": [0.5, 1.0]}, seeds=[1, 2])
    result = thermodem.sweep(sw, "out/rates", jobs=2)          # or executor=any Executor
    result.table                        # a pandas DataFrame: one row per run

OUT/scenarios/NAME.toml   each run's scenario, NAME made of its parameter values
OUT/runs/NAME/            its run folder; NAME.log its output; NAME.status.json its exit
                          code, error, wall time, host and the digest of its scenario
OUT/results.csv           one row per run: its parameters, status, exit code, error and the
                          figures of its summary.json (timings left out: they differ run to run)
OUT/sweep.png             [sweep.figure] y against x, one line per value of the other keys

Running a sweep again in the same folder skips the runs that finished with the same scenario
(by its digest), resumes the interrupted ones from their checkpoints and starts the others.
A failed run is a row of the table with its error; it does not stop the others.
docs/sweep.md documents the sweep file.
"""
import contextlib
import csv
import fcntl
import hashlib
import io
import itertools
import json
import os
import re
import socket
import tempfile
import tomllib

from . import _core
from .executors import make_executor, run_all, write_file_atomic
from .scenario import Scenario
from .studies import program_path

COMBINE = ("grid", "list")
SWEEP_KEYS = ("base", "combine", "seeds", "threads", "run_figures", "parameters", "figure")
FIGURE_KEYS = ("x", "y")
# summary.json keys that measure the machine, not the run: left out of the table
TIMING_KEYS = ("wall_time_s", "wall_time_thermal_s", "us_per_grain_step", "mlups")
# exit codes of `thermodem run`: 0 done, 4 interrupted (its checkpoint written), 130 and 143
# ended by a second signal or SIGTERM after a stop request (its last checkpoint kept)
STATUS = {0: "finished", 4: "interrupted", 130: "interrupted", 143: "interrupted"}
MAX_NAME = 120  # characters of a run's name; a longer one is cut and given a hash


class Sweep:
    """A base scenario, the values of its swept keys and the seeds.

    parameters: {dotted scenario key: [values]} ("test.strain_rate_per_s",
    "material.NAME.KEY" for a [[material]] key); combine: "grid" (every combination) or
    "list" (the i-th value of every key together); seeds: [run] seed values, each combination
    once per seed; threads: each run's --threads; run_figures: each run's PNG figures;
    figure: {"x": a swept key, "y": a summary.json figure} for OUT/sweep.png."""

    def __init__(self, base, parameters, *, combine="grid", seeds=None, threads=1,
                 run_figures=False, figure=None, origin="sweep"):
        self.origin = str(origin)
        self.base = base if isinstance(base, Scenario) else Scenario.from_file(base)
        self._check_types(parameters, combine, seeds, threads, run_figures, figure)
        self.parameters = {k: list(v) for k, v in parameters.items()}
        self.combine = combine
        self.seeds = None if seeds is None else list(seeds)
        self.threads = threads
        self.run_figures = run_figures
        self.figure = dict(figure) if figure else None
        self._check()

    @classmethod
    def from_file(cls, path):
        """Reads a sweep file ([sweep] table: base, parameters, combine, seeds, threads,
        run_figures, figure); InputError names the file and the key."""
        path = str(path)
        try:
            with open(path, "rb") as f:
                data = tomllib.load(f)
        except OSError as e:
            raise _core.InputError(f"{path}: cannot read the sweep file ({e.strerror})")
        except tomllib.TOMLDecodeError as e:
            raise _core.InputError(f"{path}: not valid TOML ({e})")
        unknown = sorted(set(data) - {"sweep"})
        if unknown or not isinstance(data.get("sweep"), dict):
            raise _core.InputError(f"{path}: a sweep file has one table, [sweep]"
                                   + (f" (unknown: {', '.join(unknown)})" if unknown else ""))
        s = data["sweep"]
        for key in s:
            if key not in SWEEP_KEYS:
                raise _core.InputError(f"{path}: [sweep] {key}: unknown key (allowed: "
                                       f"{', '.join(SWEEP_KEYS)})")
        if "base" not in s or not isinstance(s["base"], str):
            raise _core.InputError(f"{path}: [sweep] base: required, the base scenario file "
                                   "(relative to this file)")
        base_file = os.path.join(os.path.dirname(os.path.abspath(path)), s["base"])
        try:
            base = Scenario.from_file(base_file)
        except OSError as e:
            raise _core.InputError(f"{path}: [sweep] base: cannot read {base_file} "
                                   f"({e.strerror})")
        except tomllib.TOMLDecodeError as e:
            raise _core.InputError(f"{path}: [sweep] base: {base_file} is not valid TOML ({e})")
        return cls(base, s.get("parameters", {}), combine=s.get("combine", "grid"),
                   seeds=s.get("seeds"), threads=s.get("threads", 1),
                   run_figures=s.get("run_figures", False), figure=s.get("figure"), origin=path)

    def _fail(self, key, what):
        raise _core.InputError(f"{self.origin}: [sweep] {key}: {what}")

    def _check_types(self, parameters, combine, seeds, threads, run_figures, figure):
        def integer(v):
            return isinstance(v, int) and not isinstance(v, bool)
        if not isinstance(parameters, dict):
            self._fail("parameters", "a table of \"KEY\" = [values]")
        for key, values in parameters.items():
            if not isinstance(values, (list, tuple)):
                self._fail(f"parameters.\"{key}\"", f"a list of values, got {values!r}")
            if "." not in key:
                self._fail(f"parameters.\"{key}\"", "a key inside a table, TABLE.KEY "
                           "(e.g. \"test.strain_rate_per_s\")")
        if not isinstance(combine, str):
            self._fail("combine", f"one of {', '.join(COMBINE)}")
        if seeds is not None and (not isinstance(seeds, (list, tuple)) or
                                  not all(integer(s) and s >= 0 for s in seeds)):
            self._fail("seeds", f"a list of different integers >= 0, got {seeds!r}")
        if not integer(threads) or threads < 1:
            self._fail("threads", f"an integer >= 1, got {threads!r}")
        if not isinstance(run_figures, bool):
            self._fail("run_figures", f"true or false, got {run_figures!r}")
        if figure is not None and not isinstance(figure, dict):
            self._fail("figure", "a table with x and y")

    def _check(self):
        if self.combine not in COMBINE:
            self._fail("combine", f"'{self.combine}' is not one of {', '.join(COMBINE)}")
        if not self.parameters and not self.seeds:
            self._fail("parameters", "a sweep needs at least one key to vary, or seeds")
        for key, values in self.parameters.items():
            if not values:
                self._fail(f"parameters.\"{key}\"", "needs at least one value")
            if key == "run.seed":
                self._fail(f"parameters.\"{key}\"", "give the seeds as [sweep] seeds")
            try:  # an array of tables needs the named element (a missing table is made; the
                self.base.copy()[key] = values[0]  # first run's check refuses a wrong one)
            except KeyError as e:
                self._fail(f"parameters.\"{key}\"", f"not a key of the base scenario ({e})")
        lengths = {len(v) for v in self.parameters.values()}
        if self.combine == "list" and len(lengths) > 1:
            self._fail("parameters", "with combine = \"list\" every key needs as many values "
                       f"(lengths: {', '.join(str(len(v)) for v in self.parameters.values())})")
        if self.seeds is not None and (not self.seeds or len(set(self.seeds)) != len(self.seeds)):
            self._fail("seeds", "a list of different integers >= 0")
        if self.figure is not None:
            for key in self.figure:
                if key not in FIGURE_KEYS:
                    self._fail(f"figure.{key}", f"unknown key (allowed: {', '.join(FIGURE_KEYS)})")
            x = self.figure.get("x")
            if x not in self.parameters and not (x == "seed" and self.seeds):
                self._fail("figure.x", "one of the swept keys (or seed, with seeds)")
            if not isinstance(self.figure.get("y"), str):
                self._fail("figure.y", "required, a figure of the runs' summary.json")

    def points(self):
        """The runs' parameter values, in order: [(name, {key: value}, seed or None)]."""
        keys = list(self.parameters)
        if self.combine == "grid":
            combos = list(itertools.product(*(self.parameters[k] for k in keys)))
        else:
            combos = list(zip(*(self.parameters[k] for k in keys)))
        labels = _labels(keys)
        points, names = [], set()
        for combo in combos or [()]:
            for seed in self.seeds or [None]:
                parts = [f"{labels[k]}={_value_label(v)}" for k, v in zip(keys, combo)]
                if seed is not None:
                    parts.append(f"seed={seed}")
                name = base = _short("__".join(parts))
                n = 2
                while name in names:  # two values with the same label
                    name, n = f"{base}__{n}", n + 1
                names.add(name)
                points.append((name, dict(zip(keys, combo)), seed))
        return points

    def scenario(self, values, seed):
        """The base with these values (and [run] seed), its paths made absolute."""
        sc = self.base.copy()
        for key, value in values.items():
            sc[key] = value
        if seed is not None:
            sc["run.seed"] = seed
        folder = os.path.dirname(self.base.origin)
        specimen = sc.data.get("specimen", {})
        for key in ("path", "from_checkpoint"):
            if isinstance(specimen.get(key), str):
                specimen[key] = os.path.normpath(os.path.join(folder, specimen[key]))
        return sc


def _labels(keys):
    """Each key's label in run names: its last part, or the whole key where two share it."""
    last = [k.split(".")[-1] for k in keys]
    return {k: (s if last.count(s) == 1 else k) for k, s in zip(keys, last)}


def _short(name):
    if len(name) <= MAX_NAME:
        return name
    return name[:MAX_NAME - 13] + "__" + hashlib.sha256(name.encode()).hexdigest()[:11]


def _value_label(v):
    if isinstance(v, dict):
        return "-".join(f"{_value_label(k)}-{_value_label(x)}" for k, x in v.items())
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, float):
        return format(v, ".12g")
    if isinstance(v, (list, tuple)):
        return "-".join(_value_label(x) for x in v)
    return re.sub(r"[^A-Za-z0-9.+-]", "_", str(v)).replace("__", "_")


def _flatten(summary, prefix=""):
    """summary.json's figures as {dotted name: number or text} (lists and timings left out)."""
    out = {}
    for key, value in summary.items():
        name = prefix + key
        if key in TIMING_KEYS and not prefix:
            continue
        if isinstance(value, dict):
            out.update(_flatten(value, name + "."))
        elif isinstance(value, (int, float, str, bool)) or value is None:
            out[name] = value
    return out


def _cell(v):
    if isinstance(v, float):
        return repr(v)
    if isinstance(v, (list, tuple, dict)):
        return json.dumps(v)
    if isinstance(v, bool):
        return "true" if v else "false"
    return "" if v is None else str(v)


class SweepResult:
    """A sweep's folder read back: table (pandas DataFrame of results.csv), the run names, the
    ones that failed and whether the sweep was interrupted."""

    def __init__(self, out, rows, interrupted=False):
        self.out = str(out)
        self.rows = rows
        self.interrupted = interrupted

    @property
    def table(self):
        import pandas
        return pandas.read_csv(os.path.join(self.out, "results.csv"), keep_default_na=False,
                               na_values=[""], float_precision="round_trip")  # exact values

    @property
    def runs(self):
        return [r["run"] for r in self.rows]

    @property
    def failed(self):
        return [r["run"] for r in self.rows if r["status"] == "failed"]

    def __repr__(self):
        return f"SweepResult({self.out!r}, {len(self.rows)} runs, {len(self.failed)} failed)"


def _digest(sc, text):
    """SHA-256 of the program's version, the scenario text and the files it reads (a mesh, a
    checkpoint to start from): what a run's results depend on."""
    h = hashlib.sha256((_core.version + "\n" + text).encode())
    specimen = sc.data.get("specimen", {})
    for key in ("path", "from_checkpoint"):
        if isinstance(specimen.get(key), str):
            try:
                with open(specimen[key], "rb") as f:
                    h.update(hashlib.sha256(f.read()).digest())
            except OSError:
                h.update(b"missing")  # the run reports it
    return h.hexdigest()


def _read_json(path):
    try:
        with open(path) as f:
            return json.load(f)
    except (OSError, ValueError):
        return None


def _check_scenario(sw, name, text):
    """A key or value the scenario reader refuses fails the sweep before any run: the run's
    scenario is built and checked (`thermodem check`) from a temporary copy."""
    with tempfile.TemporaryDirectory() as folder:
        path = os.path.join(folder, name + ".toml")
        with open(path, "w") as f:
            f.write(text)
        try:
            _core.check(path)
        except _core.InputError as e:
            message = str(e).replace(folder + os.sep, "")
            raise _core.InputError(f"{sw.origin}: the scenario of run {name} is not valid: "
                                   f"{message}") from None


def _prepare(sw, out, points, threads):
    """Writes each run's scenario (where it changed) and returns the table's rows and the jobs
    to run: every run but those whose status file says they finished with this scenario."""
    for sub in ("scenarios", "runs"):
        os.makedirs(os.path.join(out, sub), exist_ok=True)
    program = program_path()
    rows, jobs_to_run = [], []
    for i, (name, values, seed, text, digest) in enumerate(points):
        scenario_file = os.path.join(out, "scenarios", name + ".toml")
        if not os.path.exists(scenario_file) or open(scenario_file).read() != text:
            write_file_atomic(scenario_file, text)
        status = _read_json(os.path.join(out, "runs", name + ".status.json"))
        row = {"run": name, "values": values, "seed": seed}
        rows.append(row)
        if status and status.get("digest") == digest and status.get("exit_code") == 0:
            row["_result"] = status  # finished with this very scenario: skipped
            continue
        jobs_to_run.append((i, {
            "program": program, "cwd": out, "scenario": f"scenarios/{name}.toml",
            "out_dir": f"runs/{name}", "log": f"runs/{name}.log", "threads": threads,
            "figures": sw.run_figures, "resume": True, "digest": digest,
            "status_file": f"runs/{name}.status.json"}))
    return rows, jobs_to_run


def sweep(spec, out, *, executor=None, jobs=2, verbose=False, figure=True, threads=None):
    """Runs a sweep (a Sweep or a sweep file) into folder `out` on `executor` (any
    concurrent.futures.Executor; default: `jobs` local child processes at once), each run with
    `threads` threads (default: the sweep's). Returns a SweepResult; Ctrl-C stops the runs
    (each writes its checkpoint), writes the table so far and raises KeyboardInterrupt."""
    sw = spec if isinstance(spec, Sweep) else Sweep.from_file(spec)
    out = os.path.abspath(str(out))
    points = []
    for name, values, seed in sw.points():
        sc = sw.scenario(values, seed)
        text = sc.to_toml()
        points.append((name, values, seed, text, _digest(sc, text)))
    _check_scenario(sw, points[0][0], points[0][3])  # before anything is written
    os.makedirs(out, exist_ok=True)
    with _lock(out):
        return _run_sweep(sw, out, points, executor, jobs, verbose, figure, threads)


@contextlib.contextmanager
def _lock(out):
    """One sweep at a time in a folder (a second client would run the same runs into it)."""
    path = os.path.join(out, ".sweep.lock")
    with open(path, "a+") as f:
        try:
            fcntl.flock(f, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except OSError:
            f.seek(0)
            raise _core.InputError(f"{out}: another sweep is running in this folder "
                                   f"({f.read().strip() or 'its lock is held'})") from None
        f.seek(0)
        f.truncate()
        f.write(f"pid {os.getpid()} on {socket.gethostname()}\n")
        f.flush()
        try:
            yield
        finally:
            fcntl.flock(f, fcntl.LOCK_UN)


def _run_sweep(sw, out, points, executor, jobs, verbose, figure, threads):
    rows, jobs_to_run = _prepare(sw, out, points, threads or sw.threads)
    if verbose:
        print(f"sweep: {len(points)} runs, {len(points) - len(jobs_to_run)} finished before, "
              f"{len(jobs_to_run)} to run")

    def on_done(k, result):
        rows[jobs_to_run[k][0]]["_result"] = result
        if verbose:
            name = rows[jobs_to_run[k][0]]["run"]
            print(f"sweep: {name} exit {result['exit_code']} in {result['wall_s']:.1f} s"
                  + (" (resumed)" if result["resumed"] else ""))

    interrupted = False
    try:
        stop_file = os.path.join(out, ".stop")
        if executor is None:
            with make_executor("local", jobs) as ex:
                run_all([j for _, j in jobs_to_run], ex, stop_file, on_done=on_done)
        else:
            run_all([j for _, j in jobs_to_run], executor, stop_file, on_done=on_done)
    except KeyboardInterrupt:
        interrupted = True
    table = _write_table(sw, out, rows)
    result = SweepResult(out, table, interrupted)
    if figure and sw.figure and not interrupted:
        _figure(sw, out, table)
    if interrupted:
        raise KeyboardInterrupt(f"sweep interrupted: the runs so far are in {out}/runs; run it "
                                "again to finish")
    return result


def _write_table(sw, out, rows):
    """results.csv: parameters, status, exit code, error, then the summary figures (in the
    order they first appear)."""
    keys = list(sw.parameters) + (["seed"] if sw.seeds else [])
    figures, table = [], []
    for row in rows:
        result = row.pop("_result", None)
        entry = {"run": row["run"], **row["values"]}
        if sw.seeds:
            entry["seed"] = row["seed"]
        if result is None or result.get("exit_code") is None:
            entry.update(status="not_run", exit_code="", error="")
        else:
            code = result["exit_code"]
            entry.update(status=STATUS.get(code, "failed"), exit_code=code,
                         error=result.get("error", ""))
        summary = _read_json(os.path.join(out, "runs", row["run"], "summary.json"))
        if summary and entry["status"] == "finished":
            flat = _flatten(summary)
            flat.pop("scenario", None)  # the run's scenario file: the run column says it
            for k in ("run", "status", "exit_code", "error"):  # the table's own columns
                flat.pop(k, None)
            for k in flat:
                if k not in figures:
                    figures.append(k)
            entry.update(flat)
        table.append(entry)
    columns = ["run"] + keys + ["status", "exit_code", "error"] + \
        [f for f in figures if f not in keys]
    text = io.StringIO()
    w = csv.writer(text, lineterminator="\n")
    w.writerow(columns)
    for entry in table:
        w.writerow([_cell(entry.get(c)) for c in columns])
    write_file_atomic(os.path.join(out, "results.csv"), text.getvalue())
    return table


def _figure(sw, out, table):
    """sweep.png: figure y against parameter x; one line per combination of the other keys,
    through the mean over seeds, with every run as a point."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    x, y = sw.figure["x"], sw.figure["y"]
    others = [k for k in list(sw.parameters) if k != x]
    groups = {}
    for e in table:
        value = e.get(y)
        if e["status"] != "finished" or not isinstance(value, (int, float)) or \
                not isinstance(e.get(x), (int, float)):
            continue
        groups.setdefault(tuple(_cell(e[k]) for k in others), []).append((e[x], value))
    fig, ax = plt.subplots(figsize=(6, 4))
    for group, points in groups.items():
        label = ", ".join(f"{k} = {v}" for k, v in zip(others, group)) or None
        xs = sorted({p[0] for p in points})
        means = [sum(v for u, v in points if u == xv) / sum(1 for u, _ in points if u == xv)
                 for xv in xs]
        line, = ax.plot(xs, means, "-", label=label)
        ax.plot([p[0] for p in points], [p[1] for p in points], "o", color=line.get_color(),
                alpha=0.6)
    ax.set_xlabel(x)
    ax.set_ylabel(y)
    finished = sum(1 for e in table if e["status"] == "finished")
    ax.set_title(f"{os.path.basename(sw.origin)}: {finished} of {len(table)} runs finished")
    if any(g for g in groups):
        ax.legend(fontsize=7)
    if all(p[0] > 0 for pts in groups.values() for p in pts) and groups:
        xs_all = [p[0] for pts in groups.values() for p in pts]
        if max(xs_all) / min(xs_all) > 50:
            ax.set_xscale("log")
    fig.tight_layout()
    fig.savefig(os.path.join(out, "sweep.png"), dpi=120)
    plt.close(fig)
