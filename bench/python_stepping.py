#!/usr/bin/env python3
"""Stepping from Python against the command line, per grain-step (docs/performance.md).

    PYTHONPATH=build/release/python /usr/bin/python3 bench/python_stepping.py [--repeat 3]

Runs bench/disc2400.toml (2395 grains, 3000 DEM steps, one thread) alternately (a) as
`thermodem run` (its summary's us_per_grain_step: wall time from the start of the run to its
summary, over steps × grains) and (b) as thermodem.Simulation stepped in chunks of 100 from
Python, timed the same way (construction to finish). Prints each pair and the ratio of the
medians (Python / CLI); the same machine, interleaved, so the ratio is what to compare.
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
SCENARIO = os.path.join(HERE, "disc2400.toml")


def cli(out):
    subprocess.run([thermodem.program_path(), "run", SCENARIO, "-o", out, "--quiet",
                    "--no-figures", "--threads", "1", "--overwrite"], check=True)
    s = json.load(open(os.path.join(out, "summary.json")))
    return s["us_per_grain_step"]


def python(out, chunk):
    start = time.perf_counter()
    sim = thermodem.Simulation(SCENARIO, out, threads=1, overwrite=True)
    while not sim.finished:
        sim.step(chunk)
    sim.finish()
    wall = time.perf_counter() - start
    return 1e6 * wall / (sim.step_count * sim.grain_count)


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--repeat", type=int, default=3)
    parser.add_argument("--chunk", type=int, default=100)
    args = parser.parse_args()
    work = tempfile.mkdtemp(prefix="thermodem_pybench_")
    try:
        a, b = [], []
        for i in range(args.repeat):
            a.append(cli(os.path.join(work, "cli")))
            b.append(python(os.path.join(work, "py"), args.chunk))
            print(f"repeat {i + 1}: CLI {a[-1]:.4f} us/grain-step, Python (chunks of "
                  f"{args.chunk}) {b[-1]:.4f} us/grain-step")
        ratio = statistics.median(b) / statistics.median(a)
        print(f"median: CLI {statistics.median(a):.4f}, Python {statistics.median(b):.4f} "
              f"us/grain-step; Python / CLI = {ratio:.3f}")
    finally:
        shutil.rmtree(work)


if __name__ == "__main__":
    main()
