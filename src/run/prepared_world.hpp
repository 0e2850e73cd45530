// From a scenario to a world: builds the specimen (tessellation, grains, bonds), its
// materials, groups, boundary conditions, platens and an inherited state, and checks the time
// step. Every kind of run with grains starts here.
#pragma once

#include "dem/world.hpp"
#include "io/output.hpp"
#include "io/scenario.hpp"
#include "specimen/voronoi.hpp"
#include "thermodem/simulation.hpp"

#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace thermodem::run {

struct PreparedWorld {
    static constexpr int dimension = 2;
    std::unique_ptr<dem::World> world;
    std::string specimen_source;
    double critical_time_step;
    int critical_grain;
    std::map<std::string, std::vector<int>> groups;  ///< [[group]] name -> grains
    Vec2 lower = Vec2::Zero(), upper = Vec2::Zero(); ///< the specimen's bounding box (m)
    std::vector<double> material_fractions;          ///< realised area fraction per material
    specimen::GrainSizeStatistics grain_sizes;       ///< of the tessellation's cells
    /// A specimen inherited from a coupled run (from_checkpoint, a later stage): the
    /// temperature at which it is stress-free.
    std::optional<double> reference_temperature;
    long bonds_broken_inherited = 0;   ///< broken before this run (an inherited specimen)
    std::vector<std::string> warnings; ///< plausibility warnings (io/plausibility.hpp)
};

/// Writes the plausibility warnings to the run log and tells them the observer; add_warnings
/// puts them in the summary as "warnings" (when there are any).
void report_warnings(const PreparedWorld& prepared, io::RunOutput& out, RunObserver* observer);
void add_warnings(nlohmann::json& summary, const PreparedWorld& prepared);
/// `check`'s description of a specimen: box, grains, bonds, grain sizes, warnings.
std::string describe_specimen(const PreparedWorld& prepared);

/// summary.json keys of a run whose specimen was inherited (from_checkpoint, stage); none
/// otherwise.
void add_inherited_summary(nlohmann::json& summary, const io::Scenario& sc,
                           const PreparedWorld& prepared);

/// "grain size (equivalent diameter of the cell): mean ..., sd ..., ..." for the run log; a 3D
/// specimen's `definition` is the equivalent sphere diameter.
std::string describe(const specimen::GrainSizeStatistics& g,
                     const char* definition = "equivalent diameter of the cell");
/// The grain-size distribution as summary.json's "grain_size" object (m).
nlohmann::json grain_size_json(const specimen::GrainSizeStatistics& g);

/// Builds everything the scenario describes; throws InputError for what cannot be built
/// (bad mesh, empty group, unsafe time step, ...).
PreparedWorld prepare_world(const io::Scenario& sc);

/// The run folder of a run. With `resume` its checkpoint is checked first (format, the
/// scenario's digest), so a refused resume leaves the folder as it was.
io::RunOutput open_run_output(const io::Scenario& sc, const RunOptions& options);

} // namespace thermodem::run
