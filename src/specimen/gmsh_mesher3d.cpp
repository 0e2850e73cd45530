// The gmsh session, the .msh section check and the reading in a child process are those of
// gmsh_mesher.cpp (2D), repeated here for the 3D elements.
#include "specimen/gmsh_mesher3d.hpp"

#include "common/errors.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fmt/format.h>
#include <fstream>
#include <gmsh.h>
#include <map>
#include <omp.h>
#include <stdexcept>
#include <sys/wait.h>
#include <unistd.h>
#include <unordered_map>

namespace thermodem::specimen {

namespace {

constexpr int kTetrahedron4 = 4; // gmsh element types
constexpr int kHexahedron8 = 5;

/// One gmsh API session: initialised quietly, errors thrown as exceptions, always finalised.
/// gmsh sets the OpenMP thread count to its own General.NumThreads (1) when it starts; the
/// session puts the caller's count back when it ends.
class GmshSession {
  public:
    GmshSession() : threads_(omp_get_max_threads()) {
        gmsh::initialize(0, nullptr, false);
        gmsh::option::setNumber("General.Terminal", 0);
        gmsh::option::setNumber("General.AbortOnError", 2);
    }
    ~GmshSession() {
        gmsh::finalize();
        omp_set_num_threads(threads_);
    }
    GmshSession(const GmshSession&) = delete;
    GmshSession& operator=(const GmshSession&) = delete;

  private:
    int threads_;
};

std::string last_gmsh_error() {
    std::string error;
    try {
        gmsh::logger::getLastError(error);
    } catch (...) {
    }
    return error.empty() ? "unknown gmsh error" : error;
}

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

std::unordered_map<std::size_t, int> node_index_by_tag(const std::vector<std::size_t>& tags) {
    std::unordered_map<std::size_t, int> index;
    index.reserve(tags.size());
    for (std::size_t i = 0; i < tags.size(); ++i)
        index.emplace(tags[i], static_cast<int>(i));
    return index;
}

/// The 3D element types of the current model; InputError for any but linear tets and hexes.
std::vector<int> element_types(const std::string& source) {
    std::vector<int> types;
    gmsh::model::mesh::getElementTypes(types, 3, -1);
    for (int type : types)
        if (type != kTetrahedron4 && type != kHexahedron8) {
            std::string name;
            int dim = 0, order = 0, nn = 0, np = 0;
            std::vector<double> lc;
            gmsh::model::mesh::getElementProperties(type, name, dim, order, nn, lc, np);
            throw InputError(fmt::format("{}: 3D element type '{}' is not supported; allowed: "
                                         "4-node tetrahedra and 8-node hexahedra (first order)",
                                         source, name));
        }
    if (types.empty())
        throw InputError(fmt::format("{}: no 3D elements (tetrahedra or hexahedra) found", source));
    return types;
}

/// Physical volumes: gmsh's tag → index into `groups`.
std::map<int, int> physical_volumes(RawMesh3D& m) {
    std::map<int, int> group_of_tag;
    gmsh::vectorpair physicals;
    gmsh::model::getPhysicalGroups(physicals, 3);
    for (const auto& [dim, tag] : physicals) {
        std::string name;
        gmsh::model::getPhysicalName(dim, tag, name);
        if (name.empty()) name = fmt::format("physical_{}", tag);
        group_of_tag[tag] = static_cast<int>(m.groups.size());
        m.groups.push_back(name);
    }
    return group_of_tag;
}

int group_of_entity(int entity, const std::map<int, int>& group_of_tag) {
    std::vector<int> phys;
    gmsh::model::getPhysicalGroupsForEntity(3, entity, phys);
    const auto found = phys.empty() ? group_of_tag.end() : group_of_tag.find(phys.front());
    return found == group_of_tag.end() ? -1 : found->second;
}

/// The 3D mesh of the current gmsh model.
RawMesh3D current_mesh(const std::string& source) {
    RawMesh3D m;
    std::vector<std::size_t> node_tags;
    std::vector<double> params;
    gmsh::model::mesh::getNodes(node_tags, m.xyz, params, -1, -1, false, false);
    const std::unordered_map<std::size_t, int> index = node_index_by_tag(node_tags);
    const std::vector<int> types = element_types(source);
    const std::map<int, int> group_of_tag = physical_volumes(m);
    gmsh::vectorpair entities;
    gmsh::model::getEntities(entities, 3);
    for (const auto& [dim, entity] : entities) {
        const int group = group_of_entity(entity, group_of_tag);
        for (int type : types) {
            std::vector<std::size_t> tags, nodes;
            gmsh::model::mesh::getElementsByType(type, tags, nodes, entity);
            const std::size_t per = type == kTetrahedron4 ? 4 : 8;
            for (std::size_t e = 0; e < tags.size(); ++e) {
                for (std::size_t k = 0; k < per; ++k) {
                    const auto node = index.find(nodes[e * per + k]);
                    if (node == index.end())
                        throw InputError(fmt::format("{}: element {} refers to node {}, which the "
                                                     "file does not define",
                                                     source, tags[e], nodes[e * per + k]));
                    m.elem_nodes.push_back(node->second);
                }
                m.elem_begin.push_back(static_cast<int>(m.elem_nodes.size()));
                m.elem_tag.push_back(tags[e]);
                m.elem_group.push_back(group);
            }
        }
    }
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

void set_mesh_size(double element_size, const std::string& what) {
    if (!(element_size > 0.0))
        throw InputError(fmt::format("{}: element size must be > 0, got {:g}", what, element_size));
    gmsh::option::setNumber("Mesh.MeshSizeMax", element_size);
    gmsh::option::setNumber("Mesh.MeshSizeMin", 0.5 * element_size);
    gmsh::option::setNumber("Mesh.Algorithm", 6);   // Frontal-Delaunay: well-shaped triangles
    gmsh::option::setNumber("Mesh.Algorithm3D", 1); // Delaunay, sequential: reproducible
}

Tessellation3D mesh_solid(const std::string& source, double element_size) {
    set_mesh_size(element_size, source);
    gmsh::model::occ::synchronize();
    gmsh::model::mesh::generate(3);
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

} // namespace

Tessellation3D mesh_box3d(double a, double b, double c, double element_size) {
    const std::string source = fmt::format("gmsh box {:g} m x {:g} m x {:g} m", a, b, c);
    if (!(a > 0.0 && b > 0.0 && c > 0.0)) throw InputError(source + ": the sides must be > 0");
    GmshSession session;
    gmsh::model::add("box");
    gmsh::model::occ::addBox(0, 0, 0, a, b, c);
    return mesh_solid(source, element_size);
}

Tessellation3D mesh_cylinder3d(double radius, double height, double element_size) {
    const std::string source =
        fmt::format("gmsh cylinder of radius {:g} m, height {:g} m", radius, height);
    check_cylinder(radius, height, source);
    GmshSession session;
    gmsh::model::add("cylinder");
    gmsh::model::occ::addCylinder(0, 0, 0, 0, 0, height, radius);
    return mesh_solid(source, element_size);
}

Tessellation3D mesh_disc3d(double radius, double thickness, double element_size) {
    const std::string source =
        fmt::format("gmsh disc of radius {:g} m, thickness {:g} m", radius, thickness);
    check_cylinder(radius, thickness, source);
    GmshSession session;
    gmsh::model::add("disc");
    gmsh::model::occ::addCylinder(0, 0, 0, 0, 0, thickness, radius);
    return mesh_solid(source, element_size);
}

Tessellation3D mesh_box_with_borehole3d(double a, double b, double c, double hole_radius,
                                        double element_size) {
    const std::string source = fmt::format(
        "gmsh box {:g} m x {:g} m x {:g} m with a borehole of radius {:g} m", a, b, c, hole_radius);
    if (!(a > 0.0 && b > 0.0 && c > 0.0 && hole_radius > 0.0 && 2.0 * hole_radius < std::min(a, b)))
        throw InputError(source + ": need sides > 0 and 0 < borehole radius < the smaller of the "
                                  "horizontal sides / 2");
    GmshSession session;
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
    GmshSession session;
    gmsh::model::add("cylinder_with_borehole");
    cut_borehole(gmsh::model::occ::addCylinder(0, 0, 0, 0, 0, height, radius), hole_radius, height);
    return mesh_solid(source, element_size);
}

namespace {

/// Section structure of a .msh file before gmsh sees it: the file starts with a $MeshFormat
/// section, and every line starting with '$' opens a section ($Name) or closes the open one
/// ($EndName). gmsh 4.8 crashes on some files with broken section markers (found by
/// fuzz/fuzz_msh: an invalid free in GModel's destructor), so those are refused here.
void check_msh_sections(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    std::string line, open;
    long number = 0;
    bool first = true;
    while (std::getline(in, line)) {
        ++number;
        if (!line.empty() && line.back() == '\r') line.pop_back();
        if (first && line.find_first_not_of(" \t") == std::string::npos) continue;
        const bool marker = !line.empty() && line[0] == '$';
        if (first && line != "$MeshFormat")
            throw InputError(fmt::format("{}:{}: not a gmsh .msh file (it must start with "
                                         "$MeshFormat)",
                                         path, number));
        first = false;
        if (!marker) continue;
        const std::string name = line.substr(1);
        const bool valid_name =
            !name.empty() && std::all_of(name.begin(), name.end(), [](unsigned char c) {
                return std::isalnum(c) || c == '_';
            });
        if (!valid_name)
            throw InputError(fmt::format("{}:{}: malformed section marker '{}'", path, number,
                                         line.substr(0, 40)));
        if (open.empty()) {
            if (name.starts_with("End"))
                throw InputError(
                    fmt::format("{}:{}: '{}' closes no open section", path, number, line));
            open = name;
        } else if (name == "End" + open) {
            open.clear();
        } else {
            throw InputError(fmt::format("{}:{}: '{}' inside section ${} (expected $End{})", path,
                                         number, line, open, open));
        }
    }
    if (!open.empty())
        throw InputError(
            fmt::format("{}: section ${} is not closed (no $End{})", path, open, open));
    if (first) throw InputError(fmt::format("{}: the mesh file is empty", path));
}

/// Reads the mesh with gmsh in this process.
RawMesh3D read_msh_here(const std::string& path) {
    GmshSession session;
    try {
        gmsh::open(path);
    } catch (...) {
        throw InputError(
            fmt::format("{}: gmsh cannot read this mesh file: {}", path, last_gmsh_error()));
    }
    return current_mesh(path);
}

// --- the raw mesh through a pipe: little-endian host layout, counts first -----------------
template <class T> void put_vector(std::string& out, const std::vector<T>& v) {
    const auto n = static_cast<std::uint64_t>(v.size());
    out.append(reinterpret_cast<const char*>(&n), sizeof n);
    out.append(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(T));
}

struct Reader {
    const std::string& in;
    std::size_t at = 0;
    std::uint64_t count(std::size_t item) {
        std::uint64_t n = 0;
        if (at + sizeof n > in.size()) throw std::runtime_error("truncated mesh message");
        std::memcpy(&n, in.data() + at, sizeof n);
        at += sizeof n;
        if (n > (in.size() - at) / item) throw std::runtime_error("truncated mesh message");
        return n;
    }
    template <class T> std::vector<T> get_vector() {
        std::vector<T> v(count(sizeof(T)));
        std::memcpy(v.data(), in.data() + at, v.size() * sizeof(T));
        at += v.size() * sizeof(T);
        return v;
    }
};

std::string serialize(const RawMesh3D& m) {
    std::string out;
    put_vector(out, m.xyz);
    put_vector(out, m.elem_tag);
    put_vector(out, m.elem_begin);
    put_vector(out, m.elem_nodes);
    put_vector(out, m.elem_group);
    for (const std::string& g : m.groups)
        put_vector(out, std::vector<char>(g.begin(), g.end()));
    return out;
}

RawMesh3D deserialize(const std::string& in) {
    Reader r{in};
    RawMesh3D m;
    m.xyz = r.get_vector<double>();
    m.elem_tag = r.get_vector<std::uint64_t>();
    m.elem_begin = r.get_vector<int>();
    m.elem_nodes = r.get_vector<int>();
    m.elem_group = r.get_vector<int>();
    while (r.at < in.size()) {
        const std::vector<char> g = r.get_vector<char>();
        m.groups.emplace_back(g.begin(), g.end());
    }
    const std::size_t nodes = m.xyz.size() / 3, elems = m.elem_tag.size();
    const bool consistent = m.elem_begin.size() == elems + 1 && m.elem_group.size() == elems &&
                            m.elem_begin.back() == static_cast<int>(m.elem_nodes.size()) &&
                            std::all_of(m.elem_nodes.begin(), m.elem_nodes.end(), [&](int n) {
                                return n >= 0 && static_cast<std::size_t>(n) < nodes;
                            });
    if (!consistent) throw std::runtime_error("inconsistent mesh message");
    return m;
}

bool write_all(int fd, const std::string& data) {
    std::size_t done = 0;
    while (done < data.size()) {
        const ssize_t n = write(fd, data.data() + done, data.size() - done);
        if (n < 0 && errno == EINTR) continue;
        if (n <= 0) return false;
        done += static_cast<std::size_t>(n);
    }
    return true;
}

std::string read_all(int fd) {
    std::string data;
    char buffer[65536];
    for (;;) {
        const ssize_t n = read(fd, buffer, sizeof buffer);
        if (n < 0 && errno == EINTR) continue;
        if (n <= 0) break;
        data.append(buffer, static_cast<std::size_t>(n));
    }
    return data;
}

/// The child's side: gmsh reads the file, the raw mesh (exit 0) or the error's message
/// (exit 2: InputError, 3: another exception) goes into the pipe.
[[noreturn]] void read_in_child(const std::string& path, int fd) {
    int code = 0;
    std::string message;
    try {
        message = serialize(read_msh_here(path));
    } catch (const InputError& e) {
        message = e.what();
        code = 2;
    } catch (const std::exception& e) {
        message = fmt::format("{}: reading the mesh failed: {}", path, e.what());
        code = 3;
    }
    _exit(write_all(fd, message) ? code : 4);
}

/// gmsh 4.8 can crash (segmentation fault, invalid free) on malformed .msh files (fuzz_msh).
/// The file is therefore read by gmsh in a child process: the raw mesh comes back through a
/// pipe, an InputError as its message, and a crash of the child becomes an InputError of the
/// parent instead of taking the run down. The geometry (and its checks) is the parent's.
RawMesh3D read_raw_mesh(const std::string& path) {
    int fds[2];
    if (pipe(fds) != 0) return read_msh_here(path);
    std::fflush(nullptr);
    const pid_t child = fork();
    if (child < 0) {
        close(fds[0]);
        close(fds[1]);
        return read_msh_here(path);
    }
    if (child == 0) {
        close(fds[0]);
        read_in_child(path, fds[1]);
    }
    close(fds[1]);
    const std::string message = read_all(fds[0]);
    close(fds[0]);
    int status = 0;
    while (waitpid(child, &status, 0) < 0 && errno == EINTR) {
    }
    const int code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    if (code == 0) {
        try {
            return deserialize(message);
        } catch (const std::exception& e) {
            throw InputError(fmt::format("{}: reading the mesh failed: {}", path, e.what()));
        }
    }
    if (code == 2 || code == 3) throw InputError(message);
    // a signal, or a sanitizer's exit code after one
    throw InputError(fmt::format("{}: gmsh crashed reading this mesh file ({} {}): the file is "
                                 "malformed",
                                 path, code < 0 ? "signal" : "exit status",
                                 code < 0 ? WTERMSIG(status) : code));
}

} // namespace

Tessellation3D read_msh3d(const std::string& path) {
    std::error_code ec;
    if (!std::filesystem::is_regular_file(path, ec))
        throw InputError(fmt::format("{}: mesh file not found (or not a regular file)", path));
    check_msh_sections(path);
    return tessellation_of(read_raw_mesh(path), path);
}

} // namespace thermodem::specimen
