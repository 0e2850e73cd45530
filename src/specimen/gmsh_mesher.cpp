#include "specimen/gmsh_mesher.hpp"

#include "common/errors.hpp"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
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

constexpr int kTriangle3 = 2;
constexpr int kQuadrangle4 = 3;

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

/// Index of each node tag in the node list (tags may be sparse and large).
std::unordered_map<std::size_t, int> node_index_by_tag(const std::vector<std::size_t>& tags) {
    std::unordered_map<std::size_t, int> index;
    index.reserve(tags.size());
    for (std::size_t i = 0; i < tags.size(); ++i)
        index.emplace(tags[i], static_cast<int>(i));
    return index;
}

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
    const std::unordered_map<std::size_t, int> index = node_index_by_tag(node_tags);

    std::vector<int> types;
    gmsh::model::mesh::getElementTypes(types, 2, -1);
    for (int type : types)
        if (type != kTriangle3 && type != kQuadrangle4) {
            std::string name;
            int dim = 0, order = 0, nn = 0, np = 0;
            std::vector<double> lc;
            gmsh::model::mesh::getElementProperties(type, name, dim, order, nn, lc, np);
            throw InputError(fmt::format("{}: 2D element type '{}' is not supported; allowed: "
                                         "3-node triangles and 4-node quadrangles (first order)",
                                         source, name));
        }

    std::map<int, int> group_of_tag; // physical tag → index into tess.groups
    gmsh::vectorpair physicals;
    gmsh::model::getPhysicalGroups(physicals, 2);
    for (const auto& [dim, tag] : physicals) {
        std::string name;
        gmsh::model::getPhysicalName(dim, tag, name);
        if (name.empty()) name = fmt::format("physical_{}", tag);
        group_of_tag[tag] = static_cast<int>(tess.groups.size());
        tess.groups.push_back(name);
    }

    gmsh::vectorpair entities;
    gmsh::model::getEntities(entities, 2);
    for (const auto& [dim, entity] : entities) {
        std::vector<int> phys;
        gmsh::model::getPhysicalGroupsForEntity(dim, entity, phys);
        const auto found = phys.empty() ? group_of_tag.end() : group_of_tag.find(phys.front());
        const int group = found == group_of_tag.end() ? -1 : found->second;
        for (int type : types) {
            std::vector<std::size_t> elem_tags, elem_nodes;
            gmsh::model::mesh::getElementsByType(type, elem_tags, elem_nodes, entity);
            const std::size_t per = type == kTriangle3 ? 3 : 4;
            for (std::size_t e = 0; e < elem_tags.size(); ++e) {
                std::vector<int> ids;
                for (std::size_t k = 0; k < per; ++k) {
                    const auto node = index.find(elem_nodes[e * per + k]);
                    if (node == index.end())
                        throw InputError(fmt::format("{}: element {} refers to node {}, which the "
                                                     "file does not define",
                                                     source, elem_tags[e],
                                                     elem_nodes[e * per + k]));
                    ids.push_back(node->second);
                }
                tess.add_cell(ids, group);
            }
        }
    }
    if (tess.cell_count() == 0)
        throw InputError(
            fmt::format("{}: no 2D elements (triangles or quadrangles) found", source));
    return tess;
}

void set_mesh_size(double element_size, const std::string& what) {
    if (!(element_size > 0.0))
        throw InputError(fmt::format("{}: element size must be > 0, got {:g}", what, element_size));
    gmsh::option::setNumber("Mesh.MeshSizeMax", element_size);
    gmsh::option::setNumber("Mesh.MeshSizeMin", 0.5 * element_size);
    gmsh::option::setNumber("Mesh.Algorithm", 6); // Frontal-Delaunay: well-shaped triangles
}

Tessellation mesh_surface(const std::string& source, double element_size) {
    set_mesh_size(element_size, source);
    gmsh::model::occ::synchronize();
    gmsh::model::mesh::generate(2);
    return current_mesh(source);
}

} // namespace

Tessellation mesh_rectangle(double width, double height, double element_size) {
    const std::string source = fmt::format("gmsh rectangle {:g} m x {:g} m", width, height);
    if (!(width > 0.0 && height > 0.0)) throw InputError(source + ": width and height must be > 0");
    GmshSession session;
    gmsh::model::add("rectangle");
    gmsh::model::occ::addRectangle(0, 0, 0, width, height);
    return mesh_surface(source, element_size);
}

Tessellation mesh_disc(double radius, double element_size) {
    const std::string source = fmt::format("gmsh disc of radius {:g} m", radius);
    if (!(radius > 0.0)) throw InputError(source + ": radius must be > 0");
    GmshSession session;
    gmsh::model::add("disc");
    gmsh::model::occ::addDisk(0, 0, 0, radius, radius);
    return mesh_surface(source, element_size);
}

Tessellation mesh_square_with_hole(double side, double hole_radius, double element_size) {
    const std::string source =
        fmt::format("gmsh square {:g} m with hole of radius {:g} m", side, hole_radius);
    if (!(side > 0.0 && hole_radius > 0.0 && 2.0 * hole_radius < side))
        throw InputError(source + ": need side > 0 and 0 < hole radius < side / 2");
    GmshSession session;
    gmsh::model::add("square_with_hole");
    const int square = gmsh::model::occ::addRectangle(-side / 2, -side / 2, 0, side, side);
    const int hole = gmsh::model::occ::addDisk(0, 0, 0, hole_radius, hole_radius);
    gmsh::vectorpair out;
    std::vector<gmsh::vectorpair> out_map;
    gmsh::model::occ::cut({{2, square}}, {{2, hole}}, out, out_map);
    return mesh_surface(source, element_size);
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

} // namespace

namespace {

/// Reads the mesh with gmsh in this process.
Tessellation read_msh_here(const std::string& path) {
    GmshSession session;
    try {
        gmsh::open(path);
    } catch (...) {
        throw InputError(
            fmt::format("{}: gmsh cannot read this mesh file: {}", path, last_gmsh_error()));
    }
    return current_mesh(path);
}

// --- the tessellation through a pipe: little-endian host layout, counts first ------------
template <class T> void put(std::string& out, const T& v) {
    out.append(reinterpret_cast<const char*>(&v), sizeof v);
}
template <class T> void put_vector(std::string& out, const std::vector<T>& v) {
    put(out, static_cast<std::uint64_t>(v.size()));
    out.append(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(T));
}
void put_string(std::string& out, const std::string& s) {
    put(out, static_cast<std::uint64_t>(s.size()));
    out += s;
}

struct Reader {
    const std::string& in;
    std::size_t at = 0;
    template <class T> T get() {
        if (at + sizeof(T) > in.size()) throw std::runtime_error("truncated mesh message");
        T v;
        std::memcpy(&v, in.data() + at, sizeof v);
        at += sizeof v;
        return v;
    }
    template <class T> std::vector<T> get_vector() {
        const auto n = get<std::uint64_t>();
        if (n > (in.size() - at) / sizeof(T)) throw std::runtime_error("truncated mesh message");
        std::vector<T> v(n);
        std::memcpy(v.data(), in.data() + at, n * sizeof(T));
        at += n * sizeof(T);
        return v;
    }
    std::string get_string() {
        const auto n = get<std::uint64_t>();
        if (n > in.size() - at) throw std::runtime_error("truncated mesh message");
        std::string s = in.substr(at, n);
        at += n;
        return s;
    }
};

std::string serialize(const Tessellation& t) {
    std::string out;
    std::vector<double> xy;
    for (const Vec2& p : t.nodes)
        xy.insert(xy.end(), {p.x(), p.y()});
    put_vector(out, xy);
    put_vector(out, t.cell_begin);
    put_vector(out, t.cell_nodes);
    put_vector(out, t.cell_group);
    put(out, static_cast<std::uint64_t>(t.groups.size()));
    for (const std::string& g : t.groups)
        put_string(out, g);
    put_string(out, t.source);
    return out;
}

Tessellation deserialize(const std::string& in) {
    Reader r{in};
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

} // namespace

// gmsh 4.8 can crash (segmentation fault, invalid free) on malformed .msh files, which
// fuzz/fuzz_msh finds within minutes. The file is therefore read by gmsh in a child process:
// the tessellation comes back through a pipe, an InputError as its message, and a crash of
// the child becomes an InputError of the parent instead of taking the run down.
Tessellation read_msh(const std::string& path) {
    std::error_code ec;
    if (!std::filesystem::is_regular_file(path, ec))
        throw InputError(fmt::format("{}: mesh file not found (or not a regular file)", path));
    check_msh_sections(path);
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
        _exit(write_all(fds[1], message) ? code : 4);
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

} // namespace thermodem::specimen
