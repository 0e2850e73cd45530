#include "io/vtk_writer.hpp"

#include "io/vtk_appended.hpp"
#include "io/vtk_grid.hpp"

#include "common/errors.hpp"
#include "measure/measurements.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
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

/// Points (x, y, 0) as the flat array VTK wants.
std::vector<double> points3(const std::vector<Vec2>& p) {
    std::vector<double> out;
    out.reserve(3 * p.size());
    for (const Vec2& x : p)
        out.insert(out.end(), {x.x(), x.y(), 0.0});
    return out;
}

/// Field data naming the materials (the cell array `material` indexes it).
std::string material_names(AppendedArrays& a, const dem::World& world) {
    std::vector<std::string> names;
    for (const dem::Material& m : world.materials())
        names.push_back(m.name);
    return "<FieldData>\n" + a.field_strings("material_names", names) + "</FieldData>\n";
}

/// An unstructured grid of `cells` cells given by offsets into the point list, all of one
/// VTK cell type; `cell_data` the CellData tags.
std::string unstructured_grid(AppendedArrays& a, const std::string& field_data,
                              const std::vector<Vec2>& points,
                              const std::vector<std::int64_t>& offsets, std::uint8_t cell_type,
                              const std::string& cell_data_attributes,
                              const std::string& cell_data) {
    std::vector<std::int64_t> connectivity(points.size());
    for (std::size_t i = 0; i < points.size(); ++i)
        connectivity[i] = static_cast<std::int64_t>(i);
    const auto cells = [&] {
        std::string tags = a.array("Int64", "connectivity", 1, connectivity);
        tags += a.array("Int64", "offsets", 1, offsets);
        tags += a.array("UInt8", "types", 1, std::vector<std::uint8_t>(offsets.size(), cell_type));
        return tags;
    };
    return unstructured_grid_xml(a, field_data, points3(points), offsets.size(), cells,
                                 cell_data_attributes, cell_data);
}

} // namespace

void write_grains_vtu(const std::string& path, const dem::World& world) {
    const dem::Grains& g = world.grains();
    const int n = g.size();
    std::vector<Vec2> points;
    std::vector<std::int64_t> offsets;
    for (int i = 0; i < n; ++i) {
        grain_outline(g, i, points);
        offsets.push_back(static_cast<std::int64_t>(points.size()));
    }
    const std::vector<Mat2> stress = measure::grain_stresses(world);
    std::vector<std::int32_t> broken(n, 0);
    for (int b = 0; b < world.bonds().size(); ++b)
        if (world.bonds().broken[b]) {
            ++broken[world.bonds().grain_a[b]];
            ++broken[world.bonds().grain_b[b]];
        }
    std::vector<double> velocity, tensor;
    for (int i = 0; i < n; ++i) {
        velocity.insert(velocity.end(), {g.velocity[i].x(), g.velocity[i].y(), 0.0});
        const Mat2& s = stress[i];
        tensor.insert(tensor.end(), {s(0, 0), s(0, 1), 0.0, s(1, 0), s(1, 1), 0.0, 0.0, 0.0, 0.0});
    }
    AppendedArrays a;
    std::string cells =
        a.array("Int32", "grain_id", 1, per_cell<std::int32_t>(n, [](int i) { return i; })) +
        a.array("Int32", "material", 1,
                per_cell<std::int32_t>(n, [&](int i) { return g.material[i]; })) +
        a.array("Float64", "velocity", 3, velocity) +
        a.array("Float64", "angular_velocity", 1, g.angular_velocity) +
        a.array("Float64", "stress", 9, tensor) + a.array("Float64", "sweep_radius", 1, g.radius) +
        a.array("Int32", "broken_bonds", 1, broken);
    if (!g.temperature.empty()) cells += a.array("Float64", "temperature_C", 1, g.temperature);
    const std::string field = material_names(a, world);
    write_file_atomic(path, unstructured_grid(a, field, points, offsets, 7,
                                              "Scalars=\"material\" Vectors=\"velocity\" "
                                              "Tensors=\"stress\"",
                                              cells));
}

void write_cracks_vtu(const std::string& path, const dem::World& world) {
    const auto& cracks = world.cracks();
    const int n = static_cast<int>(cracks.size());
    std::vector<Vec2> points;
    for (const dem::Crack& c : cracks)
        points.push_back(c.position);
    AppendedArrays a;
    const std::string cells = crack_cell_data(a, cracks);
    write_file_atomic(path,
                      unstructured_grid(a, "", points,
                                        per_cell<std::int64_t>(n, [](int i) { return i + 1; }), 1,
                                        "Scalars=\"mode\"", cells));
}

void write_platens_vtu(const std::string& path, const dem::World& world) {
    const std::vector<dem::Platen>& platens = world.platens();
    const int n = static_cast<int>(platens.size());
    std::vector<Vec2> points;
    std::vector<double> reaction;
    std::vector<std::string> names;
    for (const dem::Platen& p : platens) {
        // the face across the loaded length, from the platen's corner of the specimen box
        // (lower corner for bottom and left, upper for top and right)
        const Vec2 along = Vec2(-p.normal.y(), p.normal.x()).cwiseAbs();
        const double side = p.normal.x() + p.normal.y() > 0.0 ? 1.0 : -1.0;
        const Vec2 centre = p.point + side * 0.5 * p.loaded_length * along;
        points.push_back(centre - 0.5 * p.loaded_length * along);
        points.push_back(centre + 0.5 * p.loaded_length * along);
        reaction.insert(reaction.end(), {p.reaction.x(), p.reaction.y(), 0.0});
        names.push_back(p.name);
    }
    AppendedArrays a;
    const std::string cells =
        a.array("Int32", "platen_id", 1, per_cell<std::int32_t>(n, [](int i) { return i; })) +
        a.array("Float64", "reaction_N", 3, reaction);
    const std::string field =
        "<FieldData>\n" + a.field_strings("platen_names", names) + "</FieldData>\n";
    write_file_atomic(
        path, unstructured_grid(a, field, points,
                                per_cell<std::int64_t>(n, [](int i) { return 2 * (i + 1); }), 3,
                                "Scalars=\"platen_id\"", cells));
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
