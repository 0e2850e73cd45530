#include "io/vti_writer.hpp"

#include "io/vtk_writer.hpp"

#include <cmath>
#include <fmt/format.h>
#include <sstream>

namespace thermodem::io {

void write_temperature_vti(const std::string& path, const std::array<int, 3>& nodes,
                           const std::array<double, 3>& first_node, double spacing,
                           const std::vector<double>& temperature) {
    std::ostringstream o;
    const std::string extent =
        fmt::format("0 {} 0 {} 0 {}", nodes[0] - 1, nodes[1] - 1, nodes[2] - 1);
    o << "<?xml version=\"1.0\"?>\n<VTKFile type=\"ImageData\" version=\"1.0\" "
         "byte_order=\"LittleEndian\">\n"
      << fmt::format("<ImageData WholeExtent=\"{}\" Origin=\"{:.10g} {:.10g} {:.10g}\" "
                     "Spacing=\"{:.10g} {:.10g} {:.10g}\">\n",
                     extent, first_node[0], first_node[1], first_node[2], spacing, spacing, spacing)
      << fmt::format("<Piece Extent=\"{}\">\n<PointData Scalars=\"temperature_C\">\n", extent)
      << "<DataArray type=\"Float64\" Name=\"temperature_C\" format=\"ascii\">\n";
    for (std::size_t i = 0; i < temperature.size(); ++i)
        o << (std::isnan(temperature[i]) ? std::string("nan")
                                         : fmt::format("{:.10g}", temperature[i]))
          << (i % 8 == 7 ? '\n' : ' ');
    o << "\n</DataArray>\n<DataArray type=\"UInt8\" Name=\"material\" format=\"ascii\">\n";
    for (std::size_t i = 0; i < temperature.size(); ++i)
        o << (std::isnan(temperature[i]) ? 0 : 1) << (i % 32 == 31 ? '\n' : ' ');
    o << "\n</DataArray>\n</PointData>\n</Piece>\n</ImageData>\n</VTKFile>\n";
    write_file_atomic(path, o.str());
}

} // namespace thermodem::io
