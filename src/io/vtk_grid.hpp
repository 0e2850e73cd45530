// The frame of a VTK XML unstructured grid in appended form, shared by the 2D writers
// (io/vtk_writer.cpp) and the 3D ones (io/vtu_writer3.cpp): points, the cell arrays the
// caller appends, cell data, and the appended data that ends the file.
#pragma once

#include "io/vtk_appended.hpp"

#include <cstdint>
#include <fmt/format.h>
#include <sstream>
#include <string>
#include <vector>

namespace thermodem::io {

/// The file's text. `cells()` returns the <Cells> arrays (connectivity, offsets, types, …),
/// appended after the points; `field_data` and `cell_data` were appended before.
template <class Cells>
std::string unstructured_grid_xml(AppendedArrays& a, const std::string& field_data,
                                  const std::vector<double>& points_xyz, std::size_t cell_count,
                                  Cells cells, const std::string& cell_data_attributes,
                                  const std::string& cell_data) {
    std::ostringstream o;
    o << "<?xml version=\"1.0\"?>\n<VTKFile type=\"UnstructuredGrid\" "
      << AppendedArrays::kFileAttributes << ">\n<UnstructuredGrid>\n"
      << field_data
      << fmt::format("<Piece NumberOfPoints=\"{}\" NumberOfCells=\"{}\">\n", points_xyz.size() / 3,
                     cell_count)
      << "<Points>\n"
      << a.array("Float64", "points", 3, points_xyz) << "</Points>\n<Cells>\n"
      << cells() << "</Cells>\n<CellData " << cell_data_attributes << ">\n"
      << cell_data << "</CellData>\n</Piece>\n</UnstructuredGrid>\n"
      << a.appended() << "</VTKFile>\n";
    return o.str();
}

/// value(i) for the cells i = 0 … n−1: one cell-data array.
template <class T, class F> std::vector<T> per_cell(int n, F value) {
    std::vector<T> v(n);
    for (int i = 0; i < n; ++i)
        v[i] = value(i);
    return v;
}

/// The cell data every crack record has, in this order: mode (0 tensile, 1 shear), time_s,
/// step, grain_a, grain_b (2D dem::Crack and 3D dem::Crack3).
template <class Crack>
std::string crack_cell_data(AppendedArrays& a, const std::vector<Crack>& cracks) {
    using Mode = decltype(Crack::mode); // dem::CrackMode
    const int n = static_cast<int>(cracks.size());
    return a.array("Int32", "mode", 1,
                   per_cell<std::int32_t>(
                       n, [&](int i) { return cracks[i].mode == Mode::tensile ? 0 : 1; })) +
           a.array("Float64", "time_s", 1,
                   per_cell<double>(n, [&](int i) { return cracks[i].time; })) +
           a.array("Int64", "step", 1,
                   per_cell<std::int64_t>(n, [&](int i) { return cracks[i].step; })) +
           a.array("Int32", "grain_a", 1,
                   per_cell<std::int32_t>(n, [&](int i) { return cracks[i].grain_a; })) +
           a.array("Int32", "grain_b", 1,
                   per_cell<std::int32_t>(n, [&](int i) { return cracks[i].grain_b; }));
}

} // namespace thermodem::io
