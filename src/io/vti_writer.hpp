// VTK XML image data (.vti) of the temperature lattice: one point per lattice node (cell
// centre), point data temperature_C (NaN in void cells) and material (1 material, 0 void).
#pragma once

#include <array>
#include <string>
#include <vector>

namespace thermodem::io {

void write_temperature_vti(const std::string& path, const std::array<int, 3>& nodes,
                           const std::array<double, 3>& first_node, double spacing,
                           const std::vector<double>& temperature);

} // namespace thermodem::io
