// A scenario with only a [thermal] part: the lattice Boltzmann heat solver on its own.
#pragma once

#include "io/scenario.hpp"
#include "run/driver.hpp"

#include <memory>
#include <string>

namespace thermodem::run {

/// Checks the thermal part (builds the lattice, checks τ); returns a one-line description.
std::string check_thermal(const io::Scenario& sc);
/// Runs the heat solver and writes history.csv, temperature_NNNNNN.vti, series.pvd,
/// run.log and summary.json into the output folder. Returns the exit code.
std::unique_ptr<Driver> make_thermal_run(io::Scenario sc, RunOptions options);

} // namespace thermodem::run
