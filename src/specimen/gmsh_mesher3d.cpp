// The gmsh session, the elements and physical volumes of a model, the meshing and the .msh
// reading in a child process are those of the 2D mesher: gmsh_common.hpp.
#include "specimen/gmsh_mesher3d.hpp"

#include "common/errors.hpp"
#include "specimen/gmsh_common.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <fmt/format.h>
#include <gmsh.h>
#include <stdexcept>
#include <string>
#include <vector>

namespace thermodem::specimen {

namespace {

constexpr int kTetrahedron4 = 4; // gmsh element types
constexpr int kHexahedron8 = 5;

/// The 3D elements of a mesh as gmsh gives them, before any geometry: what crosses the pipe
/// from the child process that reads a user's file.
struct RawMesh3D {
    std::vector<double> xyz;             ///< node coordinates, 3 per node
    std::vector<std::uint64_t> elem_tag; ///< gmsh's tag per element
    std::vector<int> elem_begin{0};      ///< CSR offsets into elem_nodes (4 or 8 per element)
    std::vector<int> elem_nodes;         ///< node indices
    std::vector<int> elem_group;         ///< physical volume index, -1 when none
    std::vector<std::string> groups;     ///< physical volume names
};

/// The 3D mesh of the current gmsh model.
RawMesh3D current_mesh(const std::string& source) {
    RawMesh3D m;
    std::vector<std::size_t> node_tags;
    std::vector<double> params;
    gmsh::model::mesh::getNodes(node_tags, m.xyz, params, -1, -1, false, false);
    const detail::ElementKinds kinds{3,
                                     {{kTetrahedron4, 4}, {kHexahedron8, 8}},
                                     "4-node tetrahedra and 8-node hexahedra (first order)",
                                     "tetrahedra or hexahedra"};
    detail::read_elements(kinds, node_tags, m.groups, source,
                          [&](std::size_t tag, const std::vector<int>& nodes, int group) {
                              m.elem_nodes.insert(m.elem_nodes.end(), nodes.begin(), nodes.end());
                              m.elem_begin.push_back(static_cast<int>(m.elem_nodes.size()));
                              m.elem_tag.push_back(tag);
                              m.elem_group.push_back(group);
                          });
    return m;
}

// Local faces in gmsh's node numbering (gmsh's MTetrahedron and MHexahedron).
const std::vector<std::vector<int>> kTetFaces{{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
const std::vector<std::vector<int>> kHexFaces{{0, 3, 2, 1}, {0, 1, 5, 4}, {0, 4, 7, 3},
                                              {1, 2, 6, 5}, {2, 3, 7, 6}, {4, 5, 6, 7}};
/// Per node of a tetrahedron or hexahedron, its neighbours along the reference axes ξ, η, ζ
/// (or their reverse in an even number): det[x_a − x_i, x_b − x_i, x_c − x_i] is the Jacobian
/// at that corner, positive for gmsh's orientation.
const std::vector<std::array<int, 4>> kTetCorners{{0, 1, 2, 3}};
const std::vector<std::array<int, 4>> kHexCorners{{0, 1, 3, 4}, {1, 2, 0, 5}, {2, 3, 1, 6},
                                                  {3, 0, 2, 7}, {4, 7, 5, 0}, {5, 4, 6, 1},
                                                  {6, 5, 7, 2}, {7, 6, 4, 3}};

/// Checks that every corner's Jacobian is positive: negative at all corners is an element with
/// its nodes in mirrored order, anything else a degenerate (flat, twisted) element.
void check_orientation(const geometry::ConvexPolyhedron& p,
                       const std::vector<std::array<int, 4>>& corners, const std::string& what) {
    const double size = geometry::bounding_size(p);
    int negative = 0;
    for (const auto& [i, a, b, c] : corners) {
        const Vec3& x = p.vertices[i];
        const double det = (p.vertices[a] - x).dot((p.vertices[b] - x).cross(p.vertices[c] - x));
        if (std::abs(det) <= 1e-9 * size * size * size)
            throw InputError(fmt::format("{} is degenerate (no volume at node {}: flat or "
                                         "collapsed); elements must have positive volume",
                                         what, i));
        if (det < 0.0) ++negative;
    }
    if (negative == static_cast<int>(corners.size()))
        throw InputError(fmt::format("{} is inverted (its nodes are in mirrored order: negative "
                                     "volume); gmsh's node order gives positive volume",
                                     what));
    if (negative > 0)
        throw InputError(fmt::format("{} is tangled (its volume changes sign between corners); "
                                     "elements must be convex",
                                     what));
}

/// A quadrangle face must be planar: a grain's face is a plane polygon.
void check_planar_faces(const geometry::ConvexPolyhedron& p, const std::string& what) {
    const double size = geometry::bounding_size(p);
    for (std::size_t f = 0; f < p.faces.size(); ++f) {
        const Vec3 n = geometry::face_normal(p, f);
        Vec3 mean = Vec3::Zero();
        for (int v : p.faces[f])
            mean += p.vertices[v] / static_cast<double>(p.faces[f].size());
        for (int v : p.faces[f]) {
            const double off = std::abs(n.dot(p.vertices[v] - mean));
            if (off > 1e-9 * size)
                throw InputError(fmt::format("{}: face {} is not planar (a node lies {:.3g} m off "
                                             "its plane, {:.2g} of the element's size; allowed "
                                             "1e-9): split the hexahedra into tetrahedra",
                                             what, f, off, off / size));
        }
    }
}

/// One element as a checked convex polyhedron with its vertices in gmsh's node order.
geometry::ConvexPolyhedron element_cell(const RawMesh3D& m, std::size_t e,
                                        const std::string& source) {
    const bool tet = m.elem_begin[e + 1] - m.elem_begin[e] == 4;
    const std::string what = fmt::format("{}: element {} ({})", source, m.elem_tag[e],
                                         tet ? "tetrahedron" : "hexahedron");
    geometry::ConvexPolyhedron p;
    for (int k = m.elem_begin[e]; k < m.elem_begin[e + 1]; ++k) {
        const double* x = &m.xyz[3 * static_cast<std::size_t>(m.elem_nodes[k])];
        p.vertices.emplace_back(x[0], x[1], x[2]);
    }
    p.faces = tet ? kTetFaces : kHexFaces; // counter-clockwise seen from outside
    // The checks near the origin, where the geometry's face normals are accurate (a mesh may
    // lie far from it: map coordinates); the element keeps its own vertices.
    geometry::ConvexPolyhedron local = p;
    for (Vec3& v : local.vertices)
        v -= p.vertices.front();
    check_orientation(local, tet ? kTetCorners : kHexCorners, what);
    if (!tet) check_planar_faces(local, what);
    geometry::ConvexPolyhedron checked = geometry::checked_convex_polyhedron(local, what);
    checked.vertices = p.vertices;
    return checked;
}

Tessellation3D tessellation_of(const RawMesh3D& m, const std::string& source) {
    Tessellation3D t;
    t.source = source;
    t.groups = m.groups;
    std::vector<std::vector<int>> cell_nodes;
    for (std::size_t e = 0; e + 1 < m.elem_begin.size(); ++e) {
        t.add_cell(element_cell(m, e, source), m.elem_group[e]);
        cell_nodes.emplace_back(m.elem_nodes.begin() + m.elem_begin[e],
                                m.elem_nodes.begin() + m.elem_begin[e + 1]);
    }
    link_faces_by_nodes(t, cell_nodes);
    return t;
}

Tessellation3D mesh_solid(const std::string& source, double element_size) {
    detail::generate_mesh(3, element_size, source);
    return tessellation_of(current_mesh(source), source);
}

/// The solid `solid` minus the cylinder of radius r along the z axis through it.
void cut_borehole(int solid, double hole_radius, double height) {
    const int hole = gmsh::model::occ::addCylinder(0, 0, 0, 0, 0, height, hole_radius);
    gmsh::vectorpair out;
    std::vector<gmsh::vectorpair> out_map;
    gmsh::model::occ::cut({{3, solid}}, {{3, hole}}, out, out_map);
}

void check_cylinder(double radius, double height, const std::string& source) {
    if (!(radius > 0.0 && height > 0.0))
        throw InputError(source + ": radius and height must be > 0");
}

/// The cylinder of radius R along z, z in [0, H], as gmsh model `model` (a cylinder, a disc).
Tessellation3D mesh_upright_cylinder(const std::string& model, const std::string& source,
                                     double radius, double height, double element_size) {
    check_cylinder(radius, height, source);
    detail::GmshSession session;
    gmsh::model::add(model);
    gmsh::model::occ::addCylinder(0, 0, 0, 0, 0, height, radius);
    return mesh_solid(source, element_size);
}

} // namespace

Tessellation3D mesh_box3d(double a, double b, double c, double element_size) {
    const std::string source = fmt::format("gmsh box {:g} m x {:g} m x {:g} m", a, b, c);
    if (!(a > 0.0 && b > 0.0 && c > 0.0)) throw InputError(source + ": the sides must be > 0");
    detail::GmshSession session;
    gmsh::model::add("box");
    gmsh::model::occ::addBox(0, 0, 0, a, b, c);
    return mesh_solid(source, element_size);
}

Tessellation3D mesh_cylinder3d(double radius, double height, double element_size) {
    return mesh_upright_cylinder(
        "cylinder", fmt::format("gmsh cylinder of radius {:g} m, height {:g} m", radius, height),
        radius, height, element_size);
}

Tessellation3D mesh_disc3d(double radius, double thickness, double element_size) {
    return mesh_upright_cylinder(
        "disc", fmt::format("gmsh disc of radius {:g} m, thickness {:g} m", radius, thickness),
        radius, thickness, element_size);
}

Tessellation3D mesh_box_with_borehole3d(double a, double b, double c, double hole_radius,
                                        double element_size) {
    const std::string source = fmt::format(
        "gmsh box {:g} m x {:g} m x {:g} m with a borehole of radius {:g} m", a, b, c, hole_radius);
    if (!(a > 0.0 && b > 0.0 && c > 0.0 && hole_radius > 0.0 && 2.0 * hole_radius < std::min(a, b)))
        throw InputError(source + ": need sides > 0 and 0 < borehole radius < the smaller of the "
                                  "horizontal sides / 2");
    detail::GmshSession session;
    gmsh::model::add("box_with_borehole");
    cut_borehole(gmsh::model::occ::addBox(-a / 2, -b / 2, 0, a, b, c), hole_radius, c);
    return mesh_solid(source, element_size);
}

Tessellation3D mesh_cylinder_with_borehole3d(double radius, double height, double hole_radius,
                                             double element_size) {
    const std::string source =
        fmt::format("gmsh cylinder of radius {:g} m, height {:g} m with a borehole of radius "
                    "{:g} m",
                    radius, height, hole_radius);
    check_cylinder(radius, height, source);
    if (!(hole_radius > 0.0 && hole_radius < radius))
        throw InputError(source + ": need 0 < borehole radius < radius");
    detail::GmshSession session;
    gmsh::model::add("cylinder_with_borehole");
    cut_borehole(gmsh::model::occ::addCylinder(0, 0, 0, 0, 0, height, radius), hole_radius, height);
    return mesh_solid(source, element_size);
}

namespace {

// --- the raw mesh through the pipe from the child process that reads a user's file ------
std::string serialize(const RawMesh3D& m) {
    std::string out;
    detail::put_vector(out, m.xyz);
    detail::put_vector(out, m.elem_tag);
    detail::put_vector(out, m.elem_begin);
    detail::put_vector(out, m.elem_nodes);
    detail::put_vector(out, m.elem_group);
    for (const std::string& g : m.groups)
        detail::put_string(out, g);
    return out;
}

RawMesh3D deserialize(const std::string& in) {
    detail::Reader r{in};
    RawMesh3D m;
    m.xyz = r.get_vector<double>();
    m.elem_tag = r.get_vector<std::uint64_t>();
    m.elem_begin = r.get_vector<int>();
    m.elem_nodes = r.get_vector<int>();
    m.elem_group = r.get_vector<int>();
    while (r.at < in.size())
        m.groups.push_back(r.get_string());
    const std::size_t nodes = m.xyz.size() / 3, elems = m.elem_tag.size();
    const bool consistent = m.elem_begin.size() == elems + 1 && m.elem_group.size() == elems &&
                            m.elem_begin.back() == static_cast<int>(m.elem_nodes.size()) &&
                            std::all_of(m.elem_nodes.begin(), m.elem_nodes.end(), [&](int n) {
                                return n >= 0 && static_cast<std::size_t>(n) < nodes;
                            });
    if (!consistent) throw std::runtime_error("inconsistent mesh message");
    return m;
}

} // namespace

// gmsh reads the file in a child process (gmsh_common.hpp): it may crash on a malformed one.
// The geometry (and its checks) is the parent's.
Tessellation3D read_msh3d(const std::string& path) {
    return tessellation_of(detail::read_msh_file(path, current_mesh, serialize, deserialize), path);
}

} // namespace thermodem::specimen
