"""Sweeps, calibrations and studies on executors (ctest python.sweeps).

The toy compression test (tests/app/toy_ucs.toml, 112 grains, 1-2 s a run) swept 2 x 2: the
per-run outputs are byte-identical through serial `thermodem run`s, the local executor, MPI
(mpiexec, 3 ranks: a client and 2 workers) and Dask (a local cluster of 2 workers); a sweep
stopped by Ctrl-C or killed outright and run again finishes with the same table; a failed run
is a row with its error (bad sweep files: tests/bad_inputs/sweep_file_*.toml); a calibration and a study give the same results on an executor as on
the program's own child processes."""
import concurrent.futures
import json
import os
import shutil
import signal
import subprocess
import sys
import time

import pytest

import thermodem
from conftest import ROOT
from thermodem.sweeps import TIMING_KEYS

APP = os.path.join(ROOT, "tests", "app")
SWEEP = os.path.join(APP, "toy_sweep.toml")
PYTHON = "/usr/bin/python3" if os.path.exists("/usr/bin/python3") else sys.executable


def program():
    return thermodem.program_path()


def cli_env():
    env = dict(os.environ)
    env["PYTHONPATH"] = os.path.dirname(os.path.dirname(thermodem.__file__))
    env.update(OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1",
               OMPI_MCA_rmaps_base_oversubscribe="1")
    return env


def run_outputs(folder):
    """A run folder's results: every file's bytes, summary.json without its timings; not the
    log (timings), the checkpoint (HDF5 metadata) nor figures."""
    out = {}
    for name in sorted(os.listdir(folder)):
        path = os.path.join(folder, name)
        if name in ("run.log", "checkpoint.h5") or name.endswith(".png") or os.path.isdir(path):
            continue
        if name == "summary.json":
            summary = json.load(open(path))  # (its scenario file's path aside)
            out[name] = {k: v for k, v in summary.items()
                         if k not in TIMING_KEYS and k != "scenario"}
        else:
            out[name] = open(path, "rb").read()
    return out


def sweep_outputs(out):
    runs = os.path.join(out, "runs")
    return {name: run_outputs(os.path.join(runs, name)) for name in sorted(os.listdir(runs))
            if os.path.isdir(os.path.join(runs, name))}


@pytest.fixture(scope="module")
def local_sweep(tmp_path_factory):
    out = tmp_path_factory.mktemp("sweep") / "local"
    result = thermodem.sweep(SWEEP, out, jobs=2)
    return out, result


def test_a_sweep_has_a_folder_a_row_and_a_figure_per_run(local_sweep):
    out, result = local_sweep
    assert result.runs == ["bond_strain_threshold=0.003__strain_rate_per_s=1",
                           "bond_strain_threshold=0.003__strain_rate_per_s=2",
                           "bond_strain_threshold=0.004__strain_rate_per_s=1",
                           "bond_strain_threshold=0.004__strain_rate_per_s=2"]
    table = result.table
    assert list(table["status"]) == ["finished"] * 4 and result.failed == []
    assert list(table["material.rock.bond_strain_threshold"]) == [0.003, 0.003, 0.004, 0.004]
    assert list(table["test.strain_rate_per_s"]) == [1.0, 2.0, 1.0, 2.0]
    for key in TIMING_KEYS:
        assert key not in table.columns
    for _, row in table.iterrows():  # each row holds its own run's summary figures
        summary = thermodem.read_run(out / "runs" / row["run"]).summary
        assert row["peak_stress_Pa"] == summary["peak_stress_Pa"]
        assert row["strain_rate_per_s"] == row["test.strain_rate_per_s"]
        scenario = thermodem.Scenario.from_file(out / "scenarios" / (row["run"] + ".toml"))
        assert scenario["material.rock.bond_strain_threshold"] == \
            row["material.rock.bond_strain_threshold"]
    # a lower bond strength breaks more bonds, at either rate
    by = {(r["material.rock.bond_strain_threshold"], r["test.strain_rate_per_s"]): r
          for _, r in table.iterrows()}
    for rate in (1.0, 2.0):
        assert by[(0.003, rate)]["bonds_broken"] > by[(0.004, rate)]["bonds_broken"]
    assert (out / "sweep.png").stat().st_size > 10000


def test_every_executor_gives_the_same_runs(local_sweep, tmp_path):
    out, _ = local_sweep
    reference = sweep_outputs(out)
    assert len(reference) == 4
    # serial: each scenario run by hand, one after another, from a copy of the sweep's folder
    serial = tmp_path / "serial"
    shutil.copytree(out / "scenarios", serial / "scenarios")
    for name in reference:
        subprocess.run([program(), "run", f"scenarios/{name}.toml", "-o", f"runs/{name}",
                        "--threads", "1", "--quiet", "--no-figures"], cwd=serial, check=True)
    assert sweep_outputs(serial) == reference
    # MPI: the command line under mpiexec, rank 0 the client, ranks 1 and 2 the workers
    mpi = tmp_path / "mpi"
    subprocess.run(["mpiexec", "-n", "3", program(), "sweep", SWEEP, "-o", str(mpi),
                    "--executor", "mpi", "--quiet"], env=cli_env(), check=True, timeout=300)
    assert sweep_outputs(mpi) == reference
    assert (mpi / "results.csv").read_bytes() == (out / "results.csv").read_bytes()
    # Dask: a local cluster of two single-threaded worker processes, from Python
    dask = tmp_path / "dask"
    with thermodem.make_executor("dask", jobs=2) as executor:
        thermodem.sweep(SWEEP, dask, executor=executor)
    assert sweep_outputs(dask) == reference
    assert (dask / "results.csv").read_bytes() == (out / "results.csv").read_bytes()
    hosts = {json.load(open(dask / "runs" / f"{n}.status.json"))["host"] for n in reference}
    assert len(hosts) == 1  # (one machine here; on a cluster each row says where it ran)


def test_a_finished_sweep_run_again_runs_nothing(local_sweep):
    out, _ = local_sweep
    stamps = {p: p.stat().st_mtime_ns for p in (out / "runs").glob("*.status.json")}
    result = thermodem.sweep(SWEEP, out, jobs=2)
    assert {p: p.stat().st_mtime_ns for p in stamps} == stamps
    assert list(result.table["status"]) == ["finished"] * 4


def slow_sweep(tmp_path):
    """Two runs of ~3.5 s (the toy at half the strain rate)."""
    base = thermodem.Scenario.from_file(os.path.join(APP, "toy_ucs.toml"))
    base["test.strain_rate_per_s"] = 0.5
    (tmp_path / "slow_ucs.toml").write_text(base.to_toml())
    (tmp_path / "slow.toml").write_text('[sweep]\nbase = "slow_ucs.toml"\n'
                                        '[sweep.parameters]\n'
                                        '"material.rock.bond_strain_threshold" = [0.003, 0.004]\n')
    return tmp_path / "slow.toml"


def start_and_stop(spec, out, sig, whole_group):
    """Starts `thermodem sweep` (one run at a time) in a process group of its own, waits until
    the second run has written 300 history rows (of ~1700), sends `sig` to the group (as
    Ctrl-C at a terminal does) or to the sweep's process alone."""
    env = dict(cli_env(), THERMODEM_STOP_GRACE_S="1")
    sweep = subprocess.Popen([program(), "sweep", str(spec), "-o", str(out), "--jobs", "1",
                              "--quiet"], env=env, start_new_session=True,
                             stderr=subprocess.PIPE, text=True)
    history = out / "runs" / "bond_strain_threshold=0.004" / "history.csv.partial"

    def rows():
        try:
            return sum(1 for _ in open(history))
        except OSError:
            return 0
    deadline = time.monotonic() + 60
    while rows() < 300 and time.monotonic() < deadline:
        time.sleep(0.02)
    assert rows() >= 300, "the second run did not get under way"
    (os.killpg if whole_group else os.kill)(sweep.pid, sig)
    _, err = sweep.communicate(timeout=60)
    return sweep.returncode, err


@pytest.mark.parametrize("sig,whole_group", [(signal.SIGINT, True), (signal.SIGTERM, False),
                                             (signal.SIGKILL, True)],
                         ids=["ctrl_c", "sigterm_to_the_sweep", "killed"])
def test_a_stopped_sweep_run_again_finishes_with_the_same_table(tmp_path, sig, whole_group):
    spec = slow_sweep(tmp_path)
    reference = tmp_path / "whole"
    thermodem.sweep(spec, reference, jobs=2)
    out = tmp_path / "stopped"
    code, err = start_and_stop(spec, out, sig, whole_group)
    second = out / "runs" / "bond_strain_threshold=0.004.status.json"
    if sig != signal.SIGKILL:  # the run writes its checkpoint (SIGTERM: sent by the sweep)
        assert code == 4, err
        assert json.load(open(second))["exit_code"] == 4
        assert "interrupted" in open(out / "results.csv").read()
    else:  # the second run's status says it started, nothing more
        assert code == -signal.SIGKILL
        assert json.load(open(second))["exit_code"] is None
    result = thermodem.sweep(spec, out, jobs=2)
    status = json.load(open(second))
    assert status["exit_code"] == 0
    assert status["resumed"] == (sig != signal.SIGKILL)  # from its checkpoint; else afresh
    assert (out / "results.csv").read_bytes() == (reference / "results.csv").read_bytes()
    assert sweep_outputs(out) == sweep_outputs(reference)
    assert list(result.table["status"]) == ["finished", "finished"]


def test_a_failed_run_is_a_row_and_the_others_finish(tmp_path):
    (tmp_path / "bad.toml").write_text(
        f'[sweep]\nbase = "{os.path.join(APP, "toy_ucs.toml")}"\ncombine = "list"\n'
        '[sweep.parameters]\n"material.rock.friction_coefficient" = [0.5, -1.0]\n'
        '"test.strain_rate_per_s" = [2.0, 2.0]\n')
    proc = subprocess.run([program(), "sweep", str(tmp_path / "bad.toml"), "-o",
                           str(tmp_path / "out"), "--quiet"], env=cli_env(),
                          capture_output=True, text=True)
    assert proc.returncode == 3, proc.stderr
    assert "1 of 2 runs failed" in proc.stderr
    table = thermodem.SweepResult(tmp_path / "out", []).table
    assert list(table["status"]) == ["finished", "failed"]
    assert table["exit_code"][1] == 2
    assert "friction_coefficient" in table["error"][1], table["error"][1]
    assert table["peak_stress_Pa"][0] > 0


@pytest.mark.parametrize("command", [["sweep", SWEEP], ["calibrate", "cal.toml"]])
def test_mpiexec_without_the_mpi_executor_is_refused(tmp_path, command):
    write_calibration(tmp_path / "cal.toml", 1)
    proc = subprocess.run(["mpiexec", "-n", "2", program(), *command, "-o",
                           str(tmp_path / "out")], env=cli_env(), capture_output=True, text=True,
                          timeout=120, cwd=tmp_path)
    assert proc.returncode != 0
    assert "give --executor mpi" in proc.stderr
    assert not (tmp_path / "out").exists()


def test_mpiexec_of_the_package_without_mpi4py_futures_is_refused(tmp_path):
    proc = subprocess.run(["mpiexec", "-n", "2", PYTHON, "-m", "thermodem", "sweep", SWEEP, "-o",
                           str(tmp_path / "out"), "--executor", "mpi"], env=cli_env(),
                          capture_output=True, text=True, timeout=120)
    assert proc.returncode != 0
    assert "python3 -m mpi4py.futures -m thermodem" in proc.stderr, proc.stderr
    assert not (tmp_path / "out").exists()


def test_run_names_seeds_and_values():
    base = thermodem.Scenario.from_file(os.path.join(APP, "toy_ucs.toml"))
    del base["run.output_interval_steps"]
    del base.data["run"]  # seeds make a [run] table where the base has none
    sw = thermodem.Sweep(base, {"material.rock.friction_coefficient": [0.5, "0.5"],
                                "specimen.material_fractions": [{"rock": 1.0}]},
                         combine="grid", seeds=[3, 7])
    names = [name for name, _, _ in sw.points()]
    assert names == ["friction_coefficient=0.5__material_fractions=rock-1__seed=3",
                     "friction_coefficient=0.5__material_fractions=rock-1__seed=7",
                     "friction_coefficient=0.5__material_fractions=rock-1__seed=3__2",
                     "friction_coefficient=0.5__material_fractions=rock-1__seed=7__2"]
    _, values, seed = sw.points()[1]
    sc = sw.scenario(values, seed)
    assert sc["run.seed"] == 7 and sc["material.rock.friction_coefficient"] == 0.5
    assert sc["specimen.material_fractions"] == {"rock": 1.0}
    times = [[float(k) for k in range(60)], [float(k) for k in range(61)]]  # labels of ~170
    long = [n for n, _, _ in thermodem.Sweep(base, {"run.output_times_s": times}).points()]
    assert all(len(n) <= 120 for n in long) and len(set(long)) == 2, long
    for bad, message in [({"material.rock.friction_coefficient": 0.5}, "a list of values"),
                         ({"run": [1]}, "a key inside a table")]:
        with pytest.raises(thermodem.InputError, match=message):
            thermodem.Sweep(base, bad)
    with pytest.raises(thermodem.InputError, match="seeds: a list of different integers"):
        thermodem.Sweep(base, {"test.strain_rate_per_s": [1.0]}, seeds="12")


def write_calibration(path, evaluations):
    path.write_text(f"""[calibration]
compression_scenario = "{APP}/toy_ucs.toml"
brazilian_scenario = "{APP}/toy_brazilian.toml"
material = "rock"
max_evaluations = {evaluations}
[target]
youngs_modulus_Pa = 1.2e11
tensile_strength_Pa = 8e6
[[parameter]]
key = "bond_normal_modulus_Pa"
tied = ["bond_tangential_modulus_Pa"]
initial = 8e9
min = 1e9
max = 5e10
""")


def test_a_calibration_on_an_executor_fits_as_on_child_processes(tmp_path):
    write_calibration(tmp_path / "cal.toml", 3)
    subprocess.run([program(), "calibrate", str(tmp_path / "cal.toml"), "-o",
                    str(tmp_path / "local"), "--quiet", "--no-figures"], check=True)
    with concurrent.futures.ThreadPoolExecutor(max_workers=2) as executor:
        assert thermodem.calibrate(tmp_path / "cal.toml", tmp_path / "pool", figures=False,
                                   executor=executor) == 0
    proc = subprocess.run(["mpiexec", "-n", "3", program(), "calibrate", str(tmp_path / "cal.toml"),
                           "-o", str(tmp_path / "mpi"), "--quiet", "--no-figures", "--executor",
                           "mpi"], env=cli_env(), capture_output=True, text=True, timeout=300)
    assert proc.returncode == 0, proc.stderr

    def fit(folder):  # the evaluations' parameters and measured values (not their timings)
        lines = open(tmp_path / folder / "fit_history.csv").read().splitlines()
        return [",".join(line.split(",")[:6]) for line in lines]
    assert len(fit("local")) == 4
    assert fit("pool") == fit("local") and fit("mpi") == fit("local")
    for k in (1, 2, 3):
        run = f"runs/eval_{k:03d}/compression"
        assert run_outputs(tmp_path / "mpi" / run) == run_outputs(tmp_path / "local" / run)


def test_a_study_on_an_executor_runs_as_on_child_processes(tmp_path):
    scenario = os.path.join(APP, "small_borehole.toml")
    assert thermodem.study.borehole(scenario, scenario, tmp_path / "local") == 0
    with thermodem.make_executor("dask", jobs=2) as executor:  # (the calibration: MPI)
        assert thermodem.study.borehole(scenario, scenario, tmp_path / "dask",
                                        executor=executor) == 0
    for run in ("homogeneous", "heterogeneous_seed1"):
        a, b = (run_outputs(tmp_path / f / "runs" / run) for f in ("local", "dask"))
        assert a == b and "history.csv" in a
    assert (tmp_path / "dask" / "report.md").stat().st_size > 0
