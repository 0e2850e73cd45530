#include "io/vtk_writer.hpp"

#include "common/errors.hpp"
#include "measure/measurements.hpp"

#include <cmath>
#include <filesystem>
#include <fmt/format.h>
#include <fstream>
#include <numbers>
#include <sstream>

namespace thermodem::io {

void write_file_atomic(const std::string& path, const std::string& text) {
    const std::string tmp = path + ".tmp";
    {
        std::ofstream out(tmp, std::ios::binary);
        if (!out) throw InputError(fmt::format("{}: cannot write this file", tmp));
        out << text;
        if (!out) throw InputError(fmt::format("{}: write failed (disk full?)", tmp));
    }
    std::filesystem::rename(tmp, path);
}

namespace {

constexpr int kArcSegments = 3;

/// Outline of grain g: each core vertex followed by an arc of radius r between the normals
/// of its two edges.
void grain_outline(const dem::Grains& grains, int g, std::vector<Vec2>& out) {
    const int b = grains.vertex_begin[g], e = grains.vertex_begin[g + 1], n = e - b;
    const double r = grains.radius[g];
    for (int k = 0; k < n; ++k) {
        const Vec2& prev = grains.world_vertex[b + (k + n - 1) % n];
        const Vec2& v = grains.world_vertex[b + k];
        const Vec2& next = grains.world_vertex[b + (k + 1) % n];
        const Vec2 e0 = (v - prev).normalized(), e1 = (next - v).normalized();
        const double a0 = std::atan2(-e0.x(), e0.y());
        double a1 = std::atan2(-e1.x(), e1.y());
        if (a1 < a0) a1 += 2.0 * std::numbers::pi;
        for (int s = 0; s <= kArcSegments; ++s) {
            const double a = a0 + (a1 - a0) * s / kArcSegments;
            out.push_back(v + r * Vec2(std::cos(a), std::sin(a)));
        }
    }
}

template <class F>
void data_array(std::ostringstream& o, const char* type, const char* name, int comps, int count,
                F value) {
    o << fmt::format(
        "<DataArray type=\"{}\" Name=\"{}\" NumberOfComponents=\"{}\" format=\"ascii\">\n", type,
        name, comps);
    for (int i = 0; i < count; ++i)
        o << value(i) << '\n';
    o << "</DataArray>\n";
}

} // namespace

void write_grains_vtu(const std::string& path, const dem::World& world) {
    const dem::Grains& g = world.grains();
    std::vector<Vec2> points;
    std::vector<int> offsets;
    for (int i = 0; i < g.size(); ++i) {
        grain_outline(g, i, points);
        offsets.push_back(static_cast<int>(points.size()));
    }
    const std::vector<Mat2> stress = measure::grain_stresses(world);
    std::vector<int> broken(g.size(), 0);
    for (int b = 0; b < world.bonds().size(); ++b)
        if (world.bonds().broken[b]) {
            ++broken[world.bonds().grain_a[b]];
            ++broken[world.bonds().grain_b[b]];
        }
    std::ostringstream o;
    o << "<?xml version=\"1.0\"?>\n<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" "
         "byte_order=\"LittleEndian\">\n"
      << fmt::format("<UnstructuredGrid>\n<Piece NumberOfPoints=\"{}\" NumberOfCells=\"{}\">\n",
                     points.size(), g.size());
    o << "<Points>\n";
    data_array(o, "Float64", "points", 3, static_cast<int>(points.size()), [&](int i) {
        return fmt::format("{:.10g} {:.10g} 0", points[i].x(), points[i].y());
    });
    o << "</Points>\n<Cells>\n";
    o << "<DataArray type=\"Int64\" Name=\"connectivity\" format=\"ascii\">\n";
    for (std::size_t i = 0; i < points.size(); ++i)
        o << i << (i % 16 == 15 ? '\n' : ' ');
    o << "\n</DataArray>\n";
    data_array(o, "Int64", "offsets", 1, g.size(),
               [&](int i) { return std::to_string(offsets[i]); });
    data_array(o, "UInt8", "types", 1, g.size(), [](int) { return std::string("7"); });
    o << "</Cells>\n<CellData Scalars=\"material\" Vectors=\"velocity\" Tensors=\"stress\">\n";
    data_array(o, "Int32", "grain_id", 1, g.size(), [](int i) { return std::to_string(i); });
    data_array(o, "Int32", "material", 1, g.size(),
               [&](int i) { return std::to_string(g.material[i]); });
    data_array(o, "Float64", "velocity", 3, g.size(), [&](int i) {
        return fmt::format("{:.8g} {:.8g} 0", g.velocity[i].x(), g.velocity[i].y());
    });
    data_array(o, "Float64", "angular_velocity", 1, g.size(),
               [&](int i) { return fmt::format("{:.8g}", g.angular_velocity[i]); });
    data_array(o, "Float64", "stress", 9, g.size(), [&](int i) {
        const Mat2& s = stress[i];
        return fmt::format("{:.8g} {:.8g} 0 {:.8g} {:.8g} 0 0 0 0", s(0, 0), s(0, 1), s(1, 0),
                           s(1, 1));
    });
    data_array(o, "Float64", "sweep_radius", 1, g.size(),
               [&](int i) { return fmt::format("{:.8g}", g.radius[i]); });
    data_array(o, "Int32", "broken_bonds", 1, g.size(),
               [&](int i) { return std::to_string(broken[i]); });
    if (!g.temperature.empty())
        data_array(o, "Float64", "temperature_C", 1, g.size(),
                   [&](int i) { return fmt::format("{:.8g}", g.temperature[i]); });
    o << "</CellData>\n</Piece>\n</UnstructuredGrid>\n</VTKFile>\n";
    write_file_atomic(path, o.str());
}

void write_cracks_vtu(const std::string& path, const dem::World& world) {
    const auto& cracks = world.cracks();
    const int n = static_cast<int>(cracks.size());
    std::ostringstream o;
    o << "<?xml version=\"1.0\"?>\n<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" "
         "byte_order=\"LittleEndian\">\n"
      << fmt::format("<UnstructuredGrid>\n<Piece NumberOfPoints=\"{}\" NumberOfCells=\"{}\">\n", n,
                     n);
    o << "<Points>\n";
    data_array(o, "Float64", "points", 3, n, [&](int i) {
        return fmt::format("{:.10g} {:.10g} 0", cracks[i].position.x(), cracks[i].position.y());
    });
    o << "</Points>\n<Cells>\n";
    data_array(o, "Int64", "connectivity", 1, n, [](int i) { return std::to_string(i); });
    data_array(o, "Int64", "offsets", 1, n, [](int i) { return std::to_string(i + 1); });
    data_array(o, "UInt8", "types", 1, n, [](int) { return std::string("1"); });
    o << "</Cells>\n<CellData Scalars=\"mode\">\n";
    data_array(o, "Int32", "mode", 1, n, [&](int i) {
        return std::to_string(cracks[i].mode == dem::CrackMode::tensile ? 0 : 1);
    });
    data_array(o, "Float64", "time_s", 1, n,
               [&](int i) { return fmt::format("{:.10g}", cracks[i].time); });
    data_array(o, "Int64", "step", 1, n, [&](int i) { return std::to_string(cracks[i].step); });
    data_array(o, "Int32", "grain_a", 1, n,
               [&](int i) { return std::to_string(cracks[i].grain_a); });
    data_array(o, "Int32", "grain_b", 1, n,
               [&](int i) { return std::to_string(cracks[i].grain_b); });
    o << "</CellData>\n</Piece>\n</UnstructuredGrid>\n</VTKFile>\n";
    write_file_atomic(path, o.str());
}

void write_pvd(const std::string& path, const std::vector<PvdEntry>& entries) {
    std::ostringstream o;
    o << "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"1.0\">\n<Collection>\n";
    for (const PvdEntry& e : entries)
        o << fmt::format("<DataSet timestep=\"{:.10g}\" part=\"{}\" file=\"{}\"/>\n", e.time,
                         e.part, e.file);
    o << "</Collection>\n</VTKFile>\n";
    write_file_atomic(path, o.str());
}

} // namespace thermodem::io
