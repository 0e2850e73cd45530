// A run with grains and no heat (mechanical): loading by platens, prescribed velocities and
// [test] laboratory tests, with stop rules ([stop], the test's post-peak stop), history rows,
// VTK snapshots and checkpoints. One loop for both dimensions: a 3D specimen ([specimen]
// dimension = 3) runs free or a [test] (uniaxial compression along z, Brazilian disc along y)
// with VTU polyhedra and crack faces.
#pragma once

#include "io/scenario.hpp"
#include "run/driver.hpp"

#include <memory>

namespace thermodem::run {

std::unique_ptr<Driver> make_mechanical_run(io::Scenario sc, RunOptions options);
std::unique_ptr<Driver> make_mechanical_run3(io::Scenario sc, RunOptions options);

} // namespace thermodem::run
