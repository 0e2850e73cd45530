"""The Python package against the command line: same scenario, same bytes; views alias the
engine; callbacks change boundary conditions; Ctrl-C leaves a resumable run."""
import json
import os
import signal
import subprocess
import threading

import numpy as np
import pytest

import thermodem
from conftest import ROOT

APP = os.path.join(ROOT, "tests", "app")
TIMING = {"wall_time_s", "us_per_grain_step", "wall_time_thermal_s", "mlups", "scenario"}


def cli_run(scenario, out):
    subprocess.run([thermodem.program_path(), "run", scenario, "-o", str(out), "--quiet",
                    "--no-figures", "--threads", "1"], check=True)


def interrupt_while(step):
    """Sends this process SIGINT 0.3 s into step() and expects KeyboardInterrupt from it."""
    timer = threading.Timer(0.3, os.kill, (os.getpid(), signal.SIGINT))
    timer.start()
    with pytest.raises(KeyboardInterrupt):
        step()
    timer.join()


def same_results(a, b):
    for name in ("history.csv", "cracks.csv"):
        assert open(os.path.join(a, name), "rb").read() == open(os.path.join(b, name), "rb").read(), name
    sa, sb = (json.load(open(os.path.join(d, "summary.json"))) for d in (a, b))
    for k in TIMING:
        sa.pop(k, None), sb.pop(k, None)
    assert sa == sb


def test_scenario_round_trip():
    sc = thermodem.Scenario.from_file(os.path.join(APP, "small_borehole.toml"))
    again = thermodem.Scenario.from_toml(sc.to_toml())
    assert again.data == sc.data
    sc["coupling.increments"] = 7
    assert sc.data["coupling"]["increments"] == 7 and "coupling.increments" in sc


def test_python_scenario_matches_cli(tmp_path):
    """A scenario built as a dict in Python runs bitwise like its TOML file through the CLI."""
    path = os.path.join(APP, "toy_ucs.toml")
    cli_run(path, tmp_path / "cli")
    import tomllib
    data = tomllib.load(open(path, "rb"))
    sim = thermodem.Simulation(data, tmp_path / "py", threads=1, origin=path)
    assert sim.kind == "mechanical"
    while not sim.finished:  # in chunks, as a researcher would
        sim.step(100)
    assert sim.finish() == 0
    same_results(str(tmp_path / "cli"), str(tmp_path / "py"))
    assert thermodem.Scenario.from_file(tmp_path / "py" / "scenario.toml").data == data


def test_coupled_from_file_matches_cli(tmp_path):
    path = os.path.join(APP, "small_coupled.toml")
    cli_run(path, tmp_path / "cli")
    sim = thermodem.Simulation(path, tmp_path / "py", threads=1)
    assert sim.kind == "coupled" and sim.step_unit == "increments"
    assert sim.run() == 0 and sim.stop_reason == "end_time"
    same_results(str(tmp_path / "cli"), str(tmp_path / "py"))
    run = thermodem.read_run(tmp_path / "py")
    assert run.finished and len(run.history) == run.summary["increments"] + 1
    assert run.history["temperature_max_C"][-1] > 100


def test_views_alias_the_engine(tmp_path):
    sim = thermodem.Simulation(os.path.join(APP, "toy_ucs.toml"), tmp_path / "run", threads=1)
    sim.step(10)
    x = sim.positions
    assert x.shape == (sim.grain_count, 2) and x.dtype == np.float64
    before = x.copy()
    sim.step(50)
    assert x.ctypes.data == sim.positions.ctypes.data  # the same memory, not a copy
    assert not np.array_equal(x, before)  # it moved with the engine
    x[0, 0] += 1e-9  # writing changes the engine's state
    assert sim.positions[0, 0] == x[0, 0]
    assert sim.bond_broken.shape == (sim.bond_count,) and not sim.bond_broken.flags.writeable
    assert sim.bond_forces.shape == (sim.bond_count, 2, 2)
    assert sim.grain_stresses().shape == (sim.grain_count, 2, 2)
    sim.finish()


def test_three_d_run_matches_cli_and_views_are_three_wide(tmp_path):
    """A 3D scenario ([specimen] dimension = 3) runs from Python as from the command line; its
    grain views have three columns and alias the engine."""
    path = os.path.join(APP, "ucs3d_cubic.toml")
    cli_run(path, tmp_path / "cli")
    sim = thermodem.Simulation(path, tmp_path / "py", threads=1)
    assert sim.dimension == 3 and sim.grain_count == 54 and sim.bond_count == 117
    sim.step(10)
    x = sim.positions
    assert x.shape == (54, 3) and sim.forces.shape == (54, 3)
    sim.step(10)
    assert x.ctypes.data == sim.positions.ctypes.data
    assert sim.run() == 0 and sim.stop_reason == "axial_strain"
    same_results(str(tmp_path / "cli"), str(tmp_path / "py"))


def test_three_d_resume_views_the_restored_world(tmp_path):
    """A 3D run stopped by --max-steps and resumed from Python: the views, taken before the
    first step, show the restored world, and the run ends as the uninterrupted one."""
    path = os.path.join(APP, "ucs3d_cubic.toml")
    cli_run(path, tmp_path / "full")
    run = subprocess.run([thermodem.program_path(), "run", path, "-o", str(tmp_path / "py"),
                          "--quiet", "--no-figures", "--threads", "1", "--max-steps", "500"])
    assert run.returncode == 4
    sim = thermodem.Simulation(path, tmp_path / "py", threads=1, resume=True)
    x = sim.positions
    assert sim.step_count == 500
    sim.step(10)
    assert x.ctypes.data == sim.positions.ctypes.data and sim.step_count == 510
    assert sim.run() == 0 and sim.stop_reason == "axial_strain"
    same_results(str(tmp_path / "full"), str(tmp_path / "py"))


def test_resume_then_finish_writes_each_row_once(tmp_path):
    """A run cut at an output step (its row is in the checkpoint), resumed and finished at
    once, keeps one row per step; resumed again, it ends as the uninterrupted run (2D, 3D and
    a dynamic coupled run)."""
    for name, cut in (("toy_ucs.toml", 300), ("ucs3d_cubic.toml", 500), ("small_dynamic.toml", 15000)):
        path = os.path.join(APP, name)
        cli_run(path, tmp_path / name / "full")
        out = tmp_path / name / "cut"
        run = subprocess.run([thermodem.program_path(), "run", path, "-o", str(out), "--quiet",
                              "--no-figures", "--threads", "1", "--max-steps", str(cut)])
        assert run.returncode == 4
        sim = thermodem.Simulation(path, out, threads=1, resume=True)
        assert len(sim.positions) > 0  # a view starts the run: the checkpoint is read
        assert sim.step_count == cut and sim.finish() == 4
        history = np.genfromtxt(out / "history.csv", delimiter=",", names=True)
        steps = history["step" if "step" in history.dtype.names else "dem_steps"]
        assert steps[-1] == cut and len(set(steps)) == len(steps), name
        again = thermodem.Simulation(path, out, threads=1, resume=True)
        assert again.run() == 0
        same_results(str(tmp_path / name / "full"), str(out))


def test_callback_changes_a_boundary_between_increments(tmp_path):
    """After the first increment the callback holds the left column and pulls the right one
    at 1 mm/s: from then on those grains move exactly at the prescribed velocity."""
    sc = thermodem.Scenario.from_file(os.path.join(APP, "small_coupled.toml"))
    sc["group"] = [{"name": side, "select": "band", "side": side, "width_m": 0.005}
                   for side in ("left", "right")]
    sim = thermodem.Simulation(sc, tmp_path / "run", threads=1)
    left, right = sim.group("left"), sim.group("right")
    assert len(left) == len(right) == 6
    seen = {}

    def pull(s):
        if not seen:
            s.prescribe_velocity(left, vx=0.0, vy=0.0)
            s.prescribe_velocity(right, vx=1e-3)
            seen.update(x0=s.positions[right, 0].copy(), t0=s.time)

    assert sim.run(callback=pull) == 0
    moved = sim.positions[right, 0] - seen["x0"]
    expected = 1e-3 * (sim.time - seen["t0"])
    assert expected > 0
    # x += v dt each DEM step: round-off of ~1e5 additions to x ~ 0.1 m, far below 1e-6 of it
    np.testing.assert_allclose(moved, expected, rtol=1e-6)
    assert np.allclose(sim.velocities[left], 0.0)


def test_ctrl_c_raises_and_the_run_resumes_bitwise(tmp_path):
    path = os.path.join(APP, "small_ucs.toml")
    cli_run(path, tmp_path / "whole")
    sim = thermodem.Simulation(path, tmp_path / "cut", threads=1)
    sim.step(1)
    interrupt_while(lambda: sim.step(10**9))
    assert sim.stop_reason == "interrupted" and 1 < sim.step_count
    assert sim.finish() == 4
    again = thermodem.Simulation(path, tmp_path / "cut", threads=1, resume=True)
    assert again.run() == 0
    same_results(str(tmp_path / "whole"), str(tmp_path / "cut"))


def test_bad_input_is_an_input_error(tmp_path):
    sc = thermodem.Scenario.from_file(os.path.join(APP, "toy_ucs.toml"))
    sc["specimen.type"] = "hexagons"
    with pytest.raises(thermodem.InputError, match="specimen"):
        thermodem.Simulation(sc, tmp_path / "bad")
    assert not (tmp_path / "bad").exists()


def test_history_columns_describe_the_file(tmp_path):
    """summary.json's history_columns name every column of history.csv, in order, with units."""
    sim = thermodem.Simulation(os.path.join(APP, "small_coupled.toml"), tmp_path / "run", threads=1)
    sim.run()
    run = sim.results()
    described = run.summary["history_columns"]
    assert [c["name"] for c in described] == list(run.history.dtype.names)
    assert all(c["unit"] and c["meaning"] for c in described)
    units = {c["name"]: c["unit"] for c in described}
    assert units["time_s"] == "s" and units["stress_xx_Pa"] == "Pa" and units["probe_middle_C"] == "°C"


def test_history_as_a_dataframe(tmp_path):
    pandas = pytest.importorskip("pandas")
    sim = thermodem.Simulation(os.path.join(APP, "toy_ucs.toml"), tmp_path / "run", threads=1)
    sim.run()
    run = sim.results()
    frame = run.history_frame()
    assert isinstance(frame, pandas.DataFrame) and len(frame) == len(run.history)
    assert frame["step"].iloc[-1] == run.summary["steps"]
    cracks = run.cracks_frame()
    assert len(cracks) == run.summary["bonds_broken"] and set(cracks["mode"]) <= {"tensile", "shear"}


def test_values_that_toml_cannot_hold_are_input_errors(tmp_path):
    sc = thermodem.Scenario.from_file(os.path.join(APP, "toy_ucs.toml"))
    sc["run.seed"] = None
    with pytest.raises(thermodem.InputError, match="seed: a NoneType cannot be a TOML value"):
        thermodem.Simulation(sc, tmp_path / "bad")
    with pytest.raises(thermodem.InputError, match="scenario file not found"):
        thermodem.Simulation(tmp_path / "missing.toml", tmp_path / "bad")
    assert not (tmp_path / "bad").exists()


def test_calibrate_and_study_check_their_inputs(tmp_path):
    """The orchestration runs through the same code as the CLI (child runs of the program found
    next to the package); a bad calibration file is an InputError before any run starts."""
    assert os.path.basename(thermodem.program_path()) == "thermodem"
    bad = os.path.join(ROOT, "tests", "bad_inputs", "calibration_unknown_parameter.toml")
    with pytest.raises(thermodem.InputError, match="calibration_unknown_parameter.toml"):
        thermodem.calibrate(bad, tmp_path / "cal")
    with pytest.raises(thermodem.InputError):
        thermodem.study.borehole(tmp_path / "none.toml", tmp_path / "none.toml", tmp_path / "st")
    assert not (tmp_path / "cal").exists()


def test_views_survive_increments_redone_in_halves(tmp_path):
    """small_coupled breaks bonds, so increments are undone and redone in halves: a view taken
    at the start still shows the engine's arrays at the end."""
    sim = thermodem.Simulation(os.path.join(APP, "small_coupled.toml"), tmp_path / "run", threads=1)
    x, t = sim.positions, sim.temperatures
    sim.run()
    assert sim.results().summary["increments_subdivided"] > 0
    assert x.ctypes.data == sim.positions.ctypes.data and np.array_equal(x, sim.positions)
    assert np.array_equal(t, sim.temperatures) and t.max() > 100


def test_a_failed_run_refuses_to_go_on(tmp_path):
    out = tmp_path / "run"
    out.mkdir()
    (out / "something.txt").write_text("not a run")
    sim = thermodem.Simulation(os.path.join(APP, "toy_ucs.toml"), out, threads=1)
    with pytest.raises(thermodem.InputError, match="not empty"):
        sim.step(10)
    with pytest.raises(thermodem.RunError, match="stopped with an error"):
        sim.step(10)


def test_history_rows_reach_a_python_callback(tmp_path):
    """on_history_row sees each row history.csv gets, as a dict, while the run steps; an
    exception it raises ends the run and reaches the caller."""
    path = os.path.join(APP, "toy_ucs.toml")
    sim = thermodem.Simulation(path, tmp_path / "rows", threads=1)
    rows = []
    sim.on_history_row(rows.append)
    assert sim.run() == 0
    history = sim.results().history
    assert len(rows) == len(history) > 2
    assert list(rows[0]) == list(history.dtype.names)
    for name in ("step", "axial_stress_Pa", "bonds_intact"):
        np.testing.assert_array_equal([r[name] for r in rows], history[name])  # round-trip

    failing = thermodem.Simulation(path, tmp_path / "fails", threads=1)

    def stop_at_the_third(row):
        if row["step"] >= 100:
            raise ValueError("enough")

    failing.on_history_row(stop_at_the_third)
    with pytest.raises(ValueError, match="enough"):
        failing.run()
    with pytest.raises(thermodem.RunError):
        failing.step(1)


def test_ctrl_c_stops_a_heat_only_run(tmp_path):
    """A heat-only run answers a stop request too: KeyboardInterrupt, its outputs so far with
    the state it stopped in as the last history row, exit code 4."""
    sc = thermodem.Scenario.from_file(os.path.join(ROOT, "examples", "heat_fixed_temperature.toml"))
    sc["thermal.end_time_s"] = 1e12  # far more lattice steps than the test waits for
    sc["thermal.output_times_s"] = [0.0]
    sim = thermodem.Simulation(sc, tmp_path / "heat", threads=1)
    sim.step(1)
    interrupt_while(lambda: sim.step(10**12))
    assert sim.stop_reason == "interrupted"
    assert sim.finish() == 4
    run = sim.results()
    assert run.summary["stop_reason"] == "interrupted"
    last = run.history["step"][-1]
    assert 1 < last < 10**12 and last == run.summary["steps"]  # the state it stopped in


def test_snapshots_reach_a_python_callback(tmp_path):
    """on_snapshot is called once per VTK snapshot of the series, at its time, and may read
    the views then (the positions at that time)."""
    sc = thermodem.Scenario.from_file(os.path.join(APP, "toy_ucs.toml"))
    sc["run.vtk_interval_steps"] = 200
    sim = thermodem.Simulation(sc, tmp_path / "snap", threads=1)
    seen = []
    sim.on_snapshot(lambda t: seen.append((t, sim.step_count, float(sim.positions[:, 1].mean()))))
    assert sim.run() == 0
    import xml.etree.ElementTree as ET
    grains = [float(d.get("timestep")) for d in ET.parse(tmp_path / "snap" / "series.pvd").iter("DataSet")
              if d.get("file").startswith("grains_")]
    assert len(seen) == len(grains) > 2
    np.testing.assert_allclose([t for t, _, _ in seen], grains, rtol=1e-9)
    assert [n for _, n, _ in seen][1:3] == [200, 400]


def test_a_dynamic_run_stopped_on_an_output_step_records_it_once(tmp_path):
    """max_steps on an output step (small_dynamic writes a row every 5000 DEM steps): the
    interrupted run's history has that step once, not twice."""
    sim = thermodem.Simulation(os.path.join(APP, "small_dynamic.toml"), tmp_path / "dyn",
                               threads=1, max_steps=5000)
    assert sim.run() == 4
    steps = list(sim.results().history["dem_steps"])
    assert steps == [1, 5000]
