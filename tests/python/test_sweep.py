"""A parameter sweep scripted in Python: the critical borehole temperature of a small
specimen against the heating rate of its borehole wall, with a figure."""
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

import thermodem  # noqa: E402
from conftest import ROOT  # noqa: E402


def test_critical_temperature_against_heating_rate(tmp_path):
    base = thermodem.Scenario.from_file(os.path.join(ROOT, "tests", "app", "small_borehole.toml"))
    rates, critical = [1.0, 2.0], []
    for rate in rates:
        sc = base.copy()
        sc["thermal"]["region"][0]["condition"]["ramp_C_per_s"] = rate
        sc["thermal.end_time_s"] = 300.0 / rate  # the same final wall temperature
        sc["thermal.output_times_s"] = [0.0, 300.0 / rate]
        out = tmp_path / f"rate_{rate:g}"
        assert thermodem.Simulation(sc, out, threads=1).run() == 0
        summary = thermodem.read_run(out).summary
        critical.append(summary["critical_borehole_temperature_C"])
    assert all(c is not None and 20.0 < c < 320.0 for c in critical), critical
    fig, ax = plt.subplots()
    ax.plot(rates, critical, "o-")
    ax.set_xlabel("borehole heating rate (°C/s)")
    ax.set_ylabel("critical borehole temperature (°C)")
    fig.savefig(tmp_path / "critical_vs_rate.png")
    assert (tmp_path / "critical_vs_rate.png").stat().st_size > 1000
