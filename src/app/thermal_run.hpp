// A scenario with only a [thermal] part: the lattice Boltzmann heat solver on its own.
#pragma once

#include "app/simulation.hpp"
#include "io/scenario.hpp"

namespace thermodem::app {

/// Checks the thermal part (builds the lattice, checks τ); returns a one-line description.
std::string check_thermal(const io::Scenario& sc);
/// Runs the heat solver and writes history.csv, temperature_NNNNNN.vti, series.pvd,
/// run.log and summary.json into the output folder. Returns the exit code.
int run_thermal(const io::Scenario& sc, const RunOptions& options);

} // namespace thermodem::app
