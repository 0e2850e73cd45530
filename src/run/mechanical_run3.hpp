// A run of a 3D specimen ([specimen] dimension = 3) without heat: free motion or a [test]
// (uniaxial compression along z, Brazilian disc along y) with its stop rules, history rows,
// VTU snapshots (polyhedra and crack faces), checkpoints and summary.json.
#pragma once

#include "io/scenario.hpp"
#include "run/driver.hpp"

#include <memory>

namespace thermodem::run {

std::unique_ptr<Driver> make_mechanical_run3(io::Scenario sc, RunOptions options);

} // namespace thermodem::run
