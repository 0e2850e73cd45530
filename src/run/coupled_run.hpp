// Thermo-mechanically coupled runs: a heat lattice ([thermal]) or a prescribed uniform
// temperature ([heating]) drives the grains' shapes (thermal expansion), and the mechanics follows
//  - quasi-statically (default): after each thermal increment the DEM relaxes with damping
//    until it is in equilibrium (coupling/relaxation.hpp) or a step cap is hit;
//  - dynamically: one clock, the lattice step a whole number of DEM steps.
// The whole coupled algorithm is CoupledRun::run_quasi_static / run_dynamic in the .cpp.
#pragma once

#include "io/scenario.hpp"
#include "run/driver.hpp"

#include <memory>

#include <string>

namespace thermodem::run {

/// Runs a coupled scenario and writes its run folder. Returns the process exit code.
std::unique_ptr<Driver> make_coupled_run(io::Scenario sc, RunOptions options);

/// Builds the specimen and the lattice and checks the time steps; returns a one-line summary.
std::string check_coupled(const io::Scenario& sc);

} // namespace thermodem::run
