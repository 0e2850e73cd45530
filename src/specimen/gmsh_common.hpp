// What the 2D and 3D gmsh meshers (gmsh_mesher.cpp, gmsh_mesher3d.cpp) share: the gmsh API
// session, the elements and physical groups of the current model, the mesh options and the
// meshing, and the reading of a user's .msh file (its section check, then gmsh in a child
// process with the result through a pipe). Internal to src/specimen, header-only.
#pragma once

#include "common/errors.hpp"

#include <algorithm>
#include <cctype>
#include <cerrno>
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
#include <string>
#include <sys/wait.h>
#include <unistd.h>
#include <unordered_map>
#include <utility>
#include <vector>

namespace thermodem::specimen::detail {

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

inline std::string last_gmsh_error() {
    std::string error;
    try {
        gmsh::logger::getLastError(error);
    } catch (...) {
    }
    return error.empty() ? "unknown gmsh error" : error;
}

/// Index of each node tag in the node list (tags may be sparse and large).
inline std::unordered_map<std::size_t, int>
node_index_by_tag(const std::vector<std::size_t>& tags) {
    std::unordered_map<std::size_t, int> index;
    index.reserve(tags.size());
    for (std::size_t i = 0; i < tags.size(); ++i)
        index.emplace(tags[i], static_cast<int>(i));
    return index;
}

/// The elements a mesher accepts in its dimension, and how its messages name them.
struct ElementKinds {
    int dim;
    std::vector<std::pair<int, std::size_t>> types; ///< gmsh element type, nodes per element
    std::string allowed; ///< e.g. "3-node triangles and 4-node quadrangles (first order)"
    std::string plural;  ///< e.g. "triangles or quadrangles"
};

/// The elements of dimension kinds.dim of the current model, entity by entity and, in each,
/// type by type: add(tag, nodes, group) for each, with `nodes` the indices of its nodes in
/// `node_tags` and `group` the index in `groups` of the entity's first physical group (-1
/// when none). The physical groups of that dimension are appended to `groups` first
/// ("physical_<tag>" when unnamed). InputError naming `source` for an element type that is
/// not in kinds.types, an element with a node not in `node_tags`, or no elements at all.
template <class Add>
void read_elements(const ElementKinds& kinds, const std::vector<std::size_t>& node_tags,
                   std::vector<std::string>& groups, const std::string& source, Add add) {
    const std::unordered_map<std::size_t, int> index = node_index_by_tag(node_tags);
    const auto nodes_per_element = [&](int type) {
        for (const auto& [allowed, count] : kinds.types)
            if (allowed == type) return count;
        return std::size_t{0};
    };
    std::vector<int> types;
    gmsh::model::mesh::getElementTypes(types, kinds.dim, -1);
    for (int type : types)
        if (nodes_per_element(type) == 0) {
            std::string name;
            int dim = 0, order = 0, nn = 0, np = 0;
            std::vector<double> lc;
            gmsh::model::mesh::getElementProperties(type, name, dim, order, nn, lc, np);
            throw InputError(fmt::format("{}: {}D element type '{}' is not supported; allowed: {}",
                                         source, kinds.dim, name, kinds.allowed));
        }

    std::map<int, int> group_of_tag; // physical tag → index into groups
    gmsh::vectorpair physicals;
    gmsh::model::getPhysicalGroups(physicals, kinds.dim);
    for (const auto& [dim, tag] : physicals) {
        std::string name;
        gmsh::model::getPhysicalName(dim, tag, name);
        if (name.empty()) name = fmt::format("physical_{}", tag);
        group_of_tag[tag] = static_cast<int>(groups.size());
        groups.push_back(name);
    }

    std::size_t count = 0;
    gmsh::vectorpair entities;
    gmsh::model::getEntities(entities, kinds.dim);
    for (const auto& [dim, entity] : entities) {
        std::vector<int> phys;
        gmsh::model::getPhysicalGroupsForEntity(dim, entity, phys);
        const auto found = phys.empty() ? group_of_tag.end() : group_of_tag.find(phys.front());
        const int group = found == group_of_tag.end() ? -1 : found->second;
        for (int type : types) {
            std::vector<std::size_t> elem_tags, elem_nodes;
            gmsh::model::mesh::getElementsByType(type, elem_tags, elem_nodes, entity);
            const std::size_t per = nodes_per_element(type);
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
                add(elem_tags[e], ids, group);
                ++count;
            }
        }
    }
    if (count == 0)
        throw InputError(
            fmt::format("{}: no {}D elements ({}) found", source, kinds.dim, kinds.plural));
}

/// Meshes the current OpenCASCADE model in `dim` dimensions with elements of target size h:
/// sizes in [h/2, h], Frontal-Delaunay triangles and, in 3D, sequential Delaunay tetrahedra
/// (reproducible). InputError naming `what` for h <= 0.
inline void generate_mesh(int dim, double element_size, const std::string& what) {
    if (!(element_size > 0.0))
        throw InputError(fmt::format("{}: element size must be > 0, got {:g}", what, element_size));
    gmsh::option::setNumber("Mesh.MeshSizeMax", element_size);
    gmsh::option::setNumber("Mesh.MeshSizeMin", 0.5 * element_size);
    gmsh::option::setNumber("Mesh.Algorithm", 6); // Frontal-Delaunay: well-shaped triangles
    if (dim == 3) gmsh::option::setNumber("Mesh.Algorithm3D", 1); // Delaunay, sequential
    gmsh::model::occ::synchronize();
    gmsh::model::mesh::generate(dim);
}

/// Section structure of a .msh file before gmsh sees it: the file starts with a $MeshFormat
/// section, and every line starting with '$' opens a section ($Name) or closes the open one
/// ($EndName). gmsh 4.8 crashes on some files with broken section markers (found by
/// fuzz/fuzz_msh: an invalid free in GModel's destructor), so those are refused here.
inline void check_msh_sections(const std::string& path) {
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

// --- a mesh through a pipe: little-endian host layout, counts first ------------------------
template <class T> void put(std::string& out, const T& v) {
    out.append(reinterpret_cast<const char*>(&v), sizeof v);
}
template <class T> void put_vector(std::string& out, const std::vector<T>& v) {
    put(out, static_cast<std::uint64_t>(v.size()));
    out.append(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(T));
}
inline void put_string(std::string& out, const std::string& s) {
    put(out, static_cast<std::uint64_t>(s.size()));
    out += s;
}

/// Reads what put, put_vector and put_string wrote; std::runtime_error when it runs short.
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

inline bool write_all(int fd, const std::string& data) {
    std::size_t done = 0;
    while (done < data.size()) {
        const ssize_t n = write(fd, data.data() + done, data.size() - done);
        if (n < 0 && errno == EINTR) continue;
        if (n <= 0) return false;
        done += static_cast<std::size_t>(n);
    }
    return true;
}

inline std::string read_all(int fd) {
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

/// Opens the .msh file with gmsh in this process: convert(path) of its model.
template <class Convert> auto read_msh_here(const std::string& path, Convert convert) {
    GmshSession session;
    try {
        gmsh::open(path);
    } catch (...) {
        throw InputError(
            fmt::format("{}: gmsh cannot read this mesh file: {}", path, last_gmsh_error()));
    }
    return convert(path);
}

/// Reads a user's .msh file: InputError for a missing file or broken sections
/// (check_msh_sections), then convert(path) of the model gmsh reads from it.
///
/// gmsh 4.8 can crash (segmentation fault, invalid free) on malformed .msh files, which
/// fuzz/fuzz_msh finds within minutes. The file is therefore read by gmsh in a child process:
/// the mesh comes back through a pipe (serialize in the child, deserialize here), an
/// InputError as its message, and a crash of the child becomes an InputError of the parent
/// instead of taking the run down. Without a pipe or a child, the file is read here.
template <class Convert, class Serialize, class Deserialize>
auto read_msh_file(const std::string& path, Convert convert, Serialize serialize,
                   Deserialize deserialize) -> decltype(convert(path)) {
    std::error_code ec;
    if (!std::filesystem::is_regular_file(path, ec))
        throw InputError(fmt::format("{}: mesh file not found (or not a regular file)", path));
    check_msh_sections(path);
    int fds[2];
    if (pipe(fds) != 0) return read_msh_here(path, convert);
    std::fflush(nullptr);
    const pid_t child = fork();
    if (child < 0) {
        close(fds[0]);
        close(fds[1]);
        return read_msh_here(path, convert);
    }
    if (child == 0) {
        // the mesh (exit 0) or the error's message (exit 2: InputError, 3: another exception)
        close(fds[0]);
        int code = 0;
        std::string message;
        try {
            message = serialize(read_msh_here(path, convert));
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

} // namespace thermodem::specimen::detail
