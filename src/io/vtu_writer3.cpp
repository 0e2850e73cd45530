#include "io/vtu_writer3.hpp"

#include "io/vtk_appended.hpp"
#include "io/vtk_grid.hpp"
#include "io/vtk_writer.hpp"

#include <cstdint>
#include <fmt/format.h>

namespace thermodem::io {

namespace {

constexpr std::uint8_t kVtkPolygon = 7;
constexpr std::uint8_t kVtkPolyhedron = 42;

std::vector<double> flat(const std::vector<Vec3>& v) {
    std::vector<double> out;
    out.reserve(3 * v.size());
    for (const Vec3& x : v)
        out.insert(out.end(), {x.x(), x.y(), x.z()});
    return out;
}

/// The cells of an unstructured grid: point ids per cell (CSR), their type, and for
/// polyhedra the face stream (per cell: face count, then per face its size and point ids).
struct Cells3 {
    std::vector<std::int64_t> connectivity, offsets, faces, face_offsets;
    std::uint8_t type;
};

std::string grid3(AppendedArrays& a, const std::string& field_data, const std::vector<Vec3>& points,
                  const Cells3& cells, const std::string& attributes,
                  const std::string& cell_data) {
    const auto cell_arrays = [&] {
        std::string tags = a.array("Int64", "connectivity", 1, cells.connectivity);
        tags += a.array("Int64", "offsets", 1, cells.offsets);
        tags += a.array("UInt8", "types", 1,
                        std::vector<std::uint8_t>(cells.offsets.size(), cells.type));
        if (cells.type == kVtkPolyhedron) {
            tags += a.array("Int64", "faces", 1, cells.faces);
            tags += a.array("Int64", "faceoffsets", 1, cells.face_offsets);
        }
        return tags;
    };
    return unstructured_grid_xml(a, field_data, flat(points), cells.offsets.size(), cell_arrays,
                                 attributes, cell_data);
}

} // namespace

void write_grains3_vtu(const std::string& path, const dem::World3& world) {
    const dem::Grains3& g = world.grains();
    const int n = g.size();
    Cells3 cells;
    cells.type = kVtkPolyhedron;
    std::vector<Vec3> points; // the cores where the grains are now (world_vertex is the step's)
    points.reserve(g.local_vertex.size());
    for (int i = 0; i < n; ++i) {
        const int v0 = g.vertex_begin[i];
        const Mat3 r = g.orientation[i].toRotationMatrix();
        for (int v = v0; v < g.vertex_begin[i + 1]; ++v) {
            cells.connectivity.push_back(v);
            points.push_back(g.position[i] + r * g.local_vertex[v]);
        }
        cells.offsets.push_back(static_cast<std::int64_t>(cells.connectivity.size()));
        cells.faces.push_back(g.face_begin[i + 1] - g.face_begin[i]);
        for (int f = g.face_begin[i]; f < g.face_begin[i + 1]; ++f) {
            cells.faces.push_back(g.face_vertex_begin[f + 1] - g.face_vertex_begin[f]);
            for (int k = g.face_vertex_begin[f]; k < g.face_vertex_begin[f + 1]; ++k)
                cells.faces.push_back(v0 + g.face_vertex[k]);
        }
        cells.face_offsets.push_back(static_cast<std::int64_t>(cells.faces.size()));
    }
    std::vector<std::int32_t> broken(n, 0);
    const dem::Bonds3& b = world.bonds();
    for (int k = 0; k < b.size(); ++k)
        if (b.broken[k]) {
            ++broken[b.grain_a[k]];
            ++broken[b.grain_b[k]];
        }
    AppendedArrays a;
    const std::string data =
        a.array("Int32", "grain_id", 1, per_cell<std::int32_t>(n, [](int i) { return i; })) +
        a.array("Int32", "material", 1,
                per_cell<std::int32_t>(n, [&](int i) { return g.material[i]; })) +
        a.array("Float64", "velocity", 3, flat(g.velocity)) +
        a.array("Float64", "angular_velocity", 3, flat(g.angular_velocity)) +
        a.array("Float64", "sweep_radius", 1, g.radius) +
        a.array("Int32", "broken_bonds", 1, broken);
    std::vector<std::string> names;
    for (const dem::Material& m : world.materials())
        names.push_back(m.name);
    const std::string field =
        "<FieldData>\n" + a.field_strings("material_names", names) + "</FieldData>\n";
    write_file_atomic(
        path, grid3(a, field, points, cells, "Scalars=\"material\" Vectors=\"velocity\"", data));
}

void write_cracks3_vtu(const std::string& path, const dem::World3& world) {
    const std::vector<dem::Crack3>& cracks = world.cracks();
    const int n = static_cast<int>(cracks.size());
    std::vector<Vec3> points;
    Cells3 cells;
    cells.type = kVtkPolygon;
    for (const dem::Crack3& c : cracks) {
        for (const Vec3& p : c.polygon) {
            cells.connectivity.push_back(static_cast<std::int64_t>(points.size()));
            points.push_back(p);
        }
        cells.offsets.push_back(static_cast<std::int64_t>(points.size()));
    }
    AppendedArrays a;
    std::string data = crack_cell_data(a, cracks); // the appended order: these, then the area
    data += a.array("Float64", "area_m2", 1,
                    per_cell<double>(n, [&](int i) { return cracks[i].area; }));
    write_file_atomic(path, grid3(a, "", points, cells, "Scalars=\"mode\"", data));
}

} // namespace thermodem::io
