// From a 3D scenario ([specimen] dimension = 3) to a dem::World3: the tessellation (cubic grid,
// voro++ Voronoi, gmsh tetrahedra, a 3D .msh file), the grains and face bonds, the material,
// a [test]'s platens and the time step. The 3D counterpart of run/prepared_world.hpp.
#pragma once

#include "common/vec.hpp"
#include "dem/world3.hpp"
#include "io/scenario.hpp"
#include "specimen/voronoi.hpp"

#include <memory>
#include <string>
#include <vector>

namespace thermodem::run {

struct PreparedWorld3 {
    static constexpr int dimension = 3;
    std::unique_ptr<dem::World3> world;
    std::string specimen_source;
    double critical_time_step = 0; ///< min over grains of √(m/k) (s), World3::stable_time_step
    Vec3 lower = Vec3::Zero(), upper = Vec3::Zero(); ///< box of the uneroded cells (m)
    std::vector<double> cell_volume;                 ///< per grain, its tessellation cell (m³)
    double specimen_volume = 0;                      ///< Σ cell volumes (m³)
    specimen::GrainSizeStatistics grain_sizes;       ///< equivalent sphere diameters of the cells
};

/// Builds the world the scenario describes; throws InputError for what cannot be built.
/// A [test] adds two platens: a uniaxial compression loads along z (bottom, top), a Brazilian
/// test a disc (axis z) along y across its diameter (bottom at y min, top at y max).
PreparedWorld3 prepare_world3(const io::Scenario& sc);

/// What the grain sizes of a 3D specimen are (run::describe's definition).
inline constexpr const char* kGrainSize3 = "equivalent sphere diameter of the cell";

} // namespace thermodem::run
