// Staged scenarios ([[stage]] tables): the stages run in order on one specimen, each in its
// own subfolder OUT/N_NAME (a whole run folder), each later stage starting from the
// checkpoint the stage before it finished with (dem::World::inherit); OUT/summary.json lists
// every stage's key results. A resumed staged run skips the finished stages and resumes the
// interrupted one from its own checkpoint.
#pragma once

#include "io/scenario.hpp"
#include "run/driver.hpp"

#include <memory>

#include <string>
#include <vector>

namespace thermodem::run {

/// OUT/N_NAME, the folder of stage `index` (0-based) named `name`.
std::string stage_folder(const std::string& out_dir, int index, const std::string& name);

/// The run of a staged scenario: its stages in order, each in OUT/N_NAME.
std::unique_ptr<Driver> make_staged_run(std::vector<io::Scenario> stages, RunOptions options);

/// Builds each stage's specimen (and lattice) and checks its time steps; one line per stage.
std::string check_staged(const std::vector<io::Scenario>& stages);

} // namespace thermodem::run
