// ParaView-readable VTK XML output of a 3D world: grains as VTK_POLYHEDRON cells (their cores,
// faces listed per cell as VTK's "faces"/"faceoffsets" arrays) and cracks as VTK_POLYGON cells
// (the bonded face where the bond broke). Written atomically (io/vtk_writer.hpp).
#pragma once

#include "dem/world3.hpp"

#include <string>

namespace thermodem::io {

/// Writes the grains (.vtu): cell fields grain_id, material, velocity, angular_velocity,
/// sweep_radius, broken_bonds; field data material_names.
void write_grains3_vtu(const std::string& path, const dem::World3& world);
/// Writes the cracks so far (.vtu, one polygon per broken bond): cell fields mode (0 tensile,
/// 1 shear), time_s, step, grain_a, grain_b, area_m2.
void write_cracks3_vtu(const std::string& path, const dem::World3& world);

} // namespace thermodem::io
