#include "specimen/gmsh_mesher.hpp"

#include "common/errors.hpp"
#include "specimen/gmsh_common.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <fmt/format.h>
#include <gmsh.h>
#include <string>
#include <vector>

namespace thermodem::specimen {

namespace {

constexpr int kTriangle3 = 2;
constexpr int kQuadrangle4 = 3;

/// Converts the 2D mesh of the current gmsh model into a tessellation.
Tessellation current_mesh(const std::string& source) {
    Tessellation tess;
    tess.source = source;
    std::vector<std::size_t> node_tags;
    std::vector<double> coords, params;
    gmsh::model::mesh::getNodes(node_tags, coords, params, -1, -1, false, false);
    double extent = 0.0;
    for (std::size_t i = 0; i < node_tags.size(); ++i) {
        tess.nodes.emplace_back(coords[3 * i], coords[3 * i + 1]);
        extent = std::max({extent, std::abs(coords[3 * i]), std::abs(coords[3 * i + 1])});
    }
    for (std::size_t i = 0; i < node_tags.size(); ++i)
        if (std::abs(coords[3 * i + 2]) > 1e-9 * std::max(extent, 1e-300))
            throw InputError(fmt::format("{}: node {} has z = {:g}; thermodem 2D needs a planar "
                                         "mesh in the z = 0 plane",
                                         source, node_tags[i], coords[3 * i + 2]));
    const detail::ElementKinds kinds{2,
                                     {{kTriangle3, 3}, {kQuadrangle4, 4}},
                                     "3-node triangles and 4-node quadrangles (first order)",
                                     "triangles or quadrangles"};
    detail::read_elements(
        kinds, node_tags, tess.groups, source,
        [&](std::size_t, const std::vector<int>& ids, int group) { tess.add_cell(ids, group); });
    return tess;
}

Tessellation mesh_surface(const std::string& source, double element_size) {
    detail::generate_mesh(2, element_size, source);
    return current_mesh(source);
}

} // namespace

Tessellation mesh_rectangle(double width, double height, double element_size) {
    const std::string source = fmt::format("gmsh rectangle {:g} m x {:g} m", width, height);
    if (!(width > 0.0 && height > 0.0)) throw InputError(source + ": width and height must be > 0");
    detail::GmshSession session;
    gmsh::model::add("rectangle");
    gmsh::model::occ::addRectangle(0, 0, 0, width, height);
    return mesh_surface(source, element_size);
}

Tessellation mesh_disc(double radius, double element_size) {
    const std::string source = fmt::format("gmsh disc of radius {:g} m", radius);
    if (!(radius > 0.0)) throw InputError(source + ": radius must be > 0");
    detail::GmshSession session;
    gmsh::model::add("disc");
    gmsh::model::occ::addDisk(0, 0, 0, radius, radius);
    return mesh_surface(source, element_size);
}

Tessellation mesh_square_with_hole(double side, double hole_radius, double element_size) {
    const std::string source =
        fmt::format("gmsh square {:g} m with hole of radius {:g} m", side, hole_radius);
    if (!(side > 0.0 && hole_radius > 0.0 && 2.0 * hole_radius < side))
        throw InputError(source + ": need side > 0 and 0 < hole radius < side / 2");
    detail::GmshSession session;
    gmsh::model::add("square_with_hole");
    const int square = gmsh::model::occ::addRectangle(-side / 2, -side / 2, 0, side, side);
    const int hole = gmsh::model::occ::addDisk(0, 0, 0, hole_radius, hole_radius);
    gmsh::vectorpair out;
    std::vector<gmsh::vectorpair> out_map;
    gmsh::model::occ::cut({{2, square}}, {{2, hole}}, out, out_map);
    return mesh_surface(source, element_size);
}

namespace {

// --- the tessellation through the pipe from the child process that reads a user's file -----
std::string serialize(const Tessellation& t) {
    std::string out;
    std::vector<double> xy;
    for (const Vec2& p : t.nodes)
        xy.insert(xy.end(), {p.x(), p.y()});
    detail::put_vector(out, xy);
    detail::put_vector(out, t.cell_begin);
    detail::put_vector(out, t.cell_nodes);
    detail::put_vector(out, t.cell_group);
    detail::put(out, static_cast<std::uint64_t>(t.groups.size()));
    for (const std::string& g : t.groups)
        detail::put_string(out, g);
    detail::put_string(out, t.source);
    return out;
}

Tessellation deserialize(const std::string& in) {
    detail::Reader r{in};
    Tessellation t;
    const std::vector<double> xy = r.get_vector<double>();
    for (std::size_t i = 0; i + 1 < xy.size(); i += 2)
        t.nodes.emplace_back(xy[i], xy[i + 1]);
    t.cell_begin = r.get_vector<int>();
    t.cell_nodes = r.get_vector<int>();
    t.cell_group = r.get_vector<int>();
    const auto groups = r.get<std::uint64_t>();
    for (std::uint64_t g = 0; g < groups; ++g)
        t.groups.push_back(r.get_string());
    t.source = r.get_string();
    return t;
}

} // namespace

// gmsh reads the file in a child process (gmsh_common.hpp): it may crash on a malformed one.
Tessellation read_msh(const std::string& path) {
    return detail::read_msh_file(path, current_mesh, serialize, deserialize);
}

} // namespace thermodem::specimen
