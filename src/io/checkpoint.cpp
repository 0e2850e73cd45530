#include "io/checkpoint.hpp"

#include "common/errors.hpp"
#include "dem/world3.hpp"

#include <filesystem>
#include <fmt/format.h>
#include <hdf5.h>

namespace thermodem::io {

namespace {

constexpr std::int64_t kFormatVersion = 9; // 2: cracks carry the borehole temperature;
                                           // 3: bonds in grain order (specimen builder);
                                           // 4: world vertices, travels, contact skip bounds;
                                           // 5: grain scales (homothetic expansion);
                                           // 6: grain materials, reference temperature;
                                           // 7: the run loop's state by name;
                                           // 8: 3D grains in the Z-order of build_specimen3,
                                           //    bonded grains' contacts at the bonds' points;
                                           // 9: those contacts kept per bond (bonded_contacts3)

/// HDF5 error printing off for the lifetime of the object (errors become exceptions).
struct QuietHdf5 {
    H5E_auto2_t func;
    void* data;
    QuietHdf5() {
        H5Eget_auto2(H5E_DEFAULT, &func, &data);
        H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
    }
    ~QuietHdf5() { H5Eset_auto2(H5E_DEFAULT, func, data); }
};

/// Dataset names may contain '/', which HDF5 turns into groups created on the way.
class Hdf5Sink : public StateSink {
  public:
    explicit Hdf5Sink(hid_t file) : file_(file) {
        links_ = H5Pcreate(H5P_LINK_CREATE);
        H5Pset_create_intermediate_group(links_, 1);
    }
    ~Hdf5Sink() override { H5Pclose(links_); }
    void put(const std::string& name, const std::vector<double>& v) override {
        write(name, H5T_NATIVE_DOUBLE, v.data(), v.size());
    }
    void put(const std::string& name, const std::vector<std::int64_t>& v) override {
        write(name, H5T_NATIVE_INT64, v.data(), v.size());
    }

  private:
    void write(const std::string& name, hid_t type, const void* data, std::size_t n) {
        const hsize_t dims[1] = {n};
        const hid_t space = H5Screate_simple(1, dims, nullptr);
        const hid_t set =
            H5Dcreate2(file_, name.c_str(), type, space, links_, H5P_DEFAULT, H5P_DEFAULT);
        const herr_t rc =
            set < 0 ? -1 : (n ? H5Dwrite(set, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data) : 0);
        if (set >= 0) H5Dclose(set);
        H5Sclose(space);
        if (rc < 0) throw RunError(fmt::format("checkpoint: writing '{}' failed", name));
    }
    hid_t file_;
    hid_t links_;
};

class Hdf5Source : public StateSource {
  public:
    Hdf5Source(hid_t file, std::string path) : file_(file), path_(std::move(path)) {}
    std::vector<double> doubles(const std::string& name, long expected) override {
        return read<double>(name, H5T_NATIVE_DOUBLE, expected);
    }
    std::vector<std::int64_t> integers(const std::string& name, long expected) override {
        return read<std::int64_t>(name, H5T_NATIVE_INT64, expected);
    }
    /// Whether the file holds `name` (a path of groups and a dataset).
    bool has(const std::string& name) const {
        for (std::size_t end = name.find('/');; end = name.find('/', end + 1)) {
            if (H5Lexists(file_, name.substr(0, end).c_str(), H5P_DEFAULT) <= 0) return false;
            if (end == std::string::npos) return true;
        }
    }

  private:
    template <class T> std::vector<T> read(const std::string& name, hid_t type, long expected) {
        const hid_t set = H5Dopen2(file_, name.c_str(), H5P_DEFAULT);
        if (set < 0)
            throw InputError(fmt::format("{}: checkpoint has no '{}' (written by another "
                                         "version?)",
                                         path_, name));
        const hid_t space = H5Dget_space(set);
        hsize_t n = 0;
        H5Sget_simple_extent_dims(space, &n, nullptr);
        std::vector<T> out(n);
        const herr_t rc = n ? H5Dread(set, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, out.data()) : 0;
        H5Sclose(space);
        H5Dclose(set);
        if (rc < 0)
            throw InputError(fmt::format("{}: checkpoint: reading '{}' failed", path_, name));
        if (expected >= 0 && static_cast<long>(n) != expected)
            throw InputError(fmt::format("{}: checkpoint '{}' has {} values, the scenario's world "
                                         "needs {}: it was written for another specimen",
                                         path_, name, n, expected));
        return out;
    }
    hid_t file_;
    std::string path_;
};

} // namespace

std::string checkpoint_path(const std::string& out_dir) {
    return (std::filesystem::path(out_dir) / "checkpoint.h5").string();
}

namespace {

void put_text(StateSink& sink, const std::string& name, const std::string& text) {
    sink.put(name, std::vector<std::int64_t>(text.begin(), text.end()));
}

std::string get_text(StateSource& source, const std::string& name) {
    const std::vector<std::int64_t> chars = source.integers(name);
    return std::string(chars.begin(), chars.end());
}

std::string join_lines(const std::vector<std::string>& names) {
    std::string text;
    for (const std::string& n : names)
        text += n + '\n';
    return text;
}

std::vector<std::string> split_lines(const std::string& text) {
    std::vector<std::string> out;
    for (std::size_t start = 0, end; (end = text.find('\n', start)) != std::string::npos;
         start = end + 1)
        out.push_back(text.substr(start, end - start));
    return out;
}

/// A name → number map as two datasets: run/KIND_names (the names, one per line) and
/// run/KINDs (the numbers in the same order).
/// A name of the loop state: one line, no dataset separator, not the list's own name.
void check_name(const std::string& name) {
    if (name.empty() || name == "names" || name.find_first_of("/\n") != std::string::npos)
        throw RunError(fmt::format("checkpoint: '{}' cannot name a piece of loop state", name));
}

template <class T>
void put_named(StateSink& sink, const std::string& kind, const std::map<std::string, T>& map) {
    std::vector<std::string> names;
    std::vector<T> numbers;
    for (const auto& [name, x] : map) {
        check_name(name);
        names.push_back(name), numbers.push_back(x);
    }
    put_text(sink, "run/" + kind + "_names", join_lines(names));
    sink.put("run/" + kind + "s", numbers);
}

template <class T>
std::map<std::string, T> get_named(StateSource& source, const std::string& kind) {
    const std::vector<std::string> names = split_lines(get_text(source, "run/" + kind + "_names"));
    std::vector<T> numbers;
    if constexpr (std::is_same_v<T, double>)
        numbers = source.doubles("run/" + kind + "s", static_cast<long>(names.size()));
    else
        numbers = source.integers("run/" + kind + "s", static_cast<long>(names.size()));
    std::map<std::string, T> map;
    for (std::size_t i = 0; i < names.size(); ++i)
        map[names[i]] = numbers[i];
    return map;
}

template <class Map> const auto& named(const Map& map, const std::string& name, const char* what) {
    const auto it = map.find(name);
    if (it == map.end())
        throw InputError(
            fmt::format("the checkpoint has no {} '{}' (it was written by another kind "
                        "of run)",
                        what, name));
    return it->second;
}

} // namespace

std::int64_t RunLoopState::counter(const std::string& name) const {
    return named(counters, name, "counter");
}
double RunLoopState::value(const std::string& name) const {
    return named(values, name, "value");
}
const std::vector<double>& RunLoopState::series_of(const std::string& name) const {
    return named(series, name, "series");
}

namespace {

/// The file of either world: `save_world` writes the world's state, `dimension` 3 marks a 3D
/// world (a 2D file is written as before 3D worlds had checkpoints: without the mark).
void write_file(const std::string& path, int dimension,
                const std::function<void(StateSink&)>& save_world, const RunLoopState& run,
                const ExtraSave& extra) {
    const QuietHdf5 quiet;
    const std::string partial = path + ".partial";
    const hid_t file = H5Fcreate(partial.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
    if (file < 0) throw RunError(fmt::format("{}: cannot create the checkpoint", partial));
    try {
        Hdf5Sink sink(file);
        save_world(sink);
        sink.put("run/header", std::vector<std::int64_t>{
                                   kFormatVersion, static_cast<std::int64_t>(run.scenario_digest),
                                   run.history_bytes, run.vtk_index, run.curve_peak});
        if (dimension != 2) sink.put("run/dimension", std::vector<std::int64_t>{dimension});
        std::vector<double> pvd_time;
        std::vector<std::int64_t> pvd_part;
        std::string names;
        for (const PvdEntry& e : run.pvd) {
            pvd_time.push_back(e.time);
            pvd_part.push_back(e.part);
            names += e.file + '\n';
        }
        sink.put("run/pvd_time", pvd_time);
        sink.put("run/pvd_part", pvd_part);
        sink.put("run/pvd_files", std::vector<std::int64_t>(names.begin(), names.end()));
        sink.put("run/curve_strain", run.curve_strain);
        sink.put("run/curve_stress", run.curve_stress);
        sink.put("run/lattice_vtk_index", std::vector<std::int64_t>{run.lattice_vtk_index});
        put_named(sink, "counter", run.counters);
        put_named(sink, "value", run.values);
        std::vector<std::string> series_names;
        for (const auto& [name, v] : run.series) {
            check_name(name);
            series_names.push_back(name);
            sink.put("run/series_" + name, v);
        }
        put_text(sink, "run/series_names", join_lines(series_names));
        sink.put("run/text", std::vector<std::int64_t>(run.text.begin(), run.text.end()));
        sink.put("run/reference_temperature_C", std::vector<double>{run.reference_temperature});
        const std::string stop = run.stop_reason + '\n' + run.stop_detail;
        sink.put("run/stop", std::vector<std::int64_t>(stop.begin(), stop.end()));
        if (extra) extra(sink);
    } catch (...) {
        H5Fclose(file);
        throw;
    }
    if (H5Fclose(file) < 0)
        throw RunError(fmt::format("{}: writing the checkpoint failed", partial));
    std::filesystem::rename(partial, path);
}

} // namespace

void write_checkpoint(const std::string& path, const dem::World& world, const RunLoopState& run,
                      const ExtraSave& extra) {
    write_file(
        path, 2, [&](StateSink& sink) { world.save(sink); }, run, extra);
}

void write_checkpoint(const std::string& path, const dem::World3& world, const RunLoopState& run,
                      const ExtraSave& extra) {
    write_file(
        path, 3, [&](StateSink& sink) { world.save(sink); }, run, extra);
}

namespace {

/// An open checkpoint file, closed when it goes out of scope.
class CheckpointFile {
  public:
    explicit CheckpointFile(const std::string& path) {
        if (!std::filesystem::is_regular_file(path))
            throw InputError(fmt::format("{}: no checkpoint to resume from (the run wrote none "
                                         "yet; see [checkpoint] in docs/scenario.md)",
                                         path));
        file_ = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
        if (file_ < 0) throw InputError(fmt::format("{}: not a readable HDF5 checkpoint", path));
    }
    ~CheckpointFile() { H5Fclose(file_); }
    CheckpointFile(const CheckpointFile&) = delete;
    CheckpointFile& operator=(const CheckpointFile&) = delete;
    hid_t id() const { return file_; }

  private:
    hid_t file_;
};

/// The dimension of the world a checkpoint holds: run/dimension, 2 in a file without it.
std::int64_t saved_dimension(Hdf5Source& source) {
    return source.has("run/dimension") ? source.integers("run/dimension", 1)[0] : 2;
}

/// InputError naming the file unless it holds a world of this dimension.
void check_dimension(Hdf5Source& source, const std::string& path, int dimension) {
    const std::int64_t saved = saved_dimension(source);
    if (saved != dimension)
        throw InputError(fmt::format("{}: the checkpoint holds a {}D world (dimension {}), this "
                                     "run's world is {}D: a checkpoint restores only a world of "
                                     "its own dimension",
                                     path, saved, saved, dimension));
}

/// The header, after checking its format, the world's dimension and that it belongs to this
/// scenario file.
std::vector<std::int64_t> checked_header(Hdf5Source& source, const std::string& path,
                                         std::uint64_t expected_digest, int dimension) {
    std::vector<std::int64_t> header = source.integers("run/header", 5);
    if (header[0] != kFormatVersion)
        throw InputError(
            fmt::format("{}: checkpoint format {} is not {}", path, header[0], kFormatVersion));
    check_dimension(source, path, dimension);
    if (static_cast<std::uint64_t>(header[1]) != expected_digest)
        throw InputError(fmt::format("{}: the checkpoint was written for another version of "
                                     "the scenario file; resume needs the same file",
                                     path));
    return header;
}

} // namespace

void check_checkpoint(const std::string& path, std::uint64_t expected_digest, int dimension) {
    const QuietHdf5 quiet;
    const CheckpointFile file(path);
    Hdf5Source source(file.id(), path);
    checked_header(source, path, expected_digest, dimension);
}

namespace {

/// The file of either world: the loop state is read, then `restore_world` restores the world.
RunLoopState read_file(const std::string& path, int dimension,
                       const std::function<void(StateSource&)>& restore_world,
                       std::uint64_t expected_digest, const ExtraRestore& extra) {
    const QuietHdf5 quiet;
    const CheckpointFile file(path);
    Hdf5Source hdf5(file.id(), path);
    StateSource& source = hdf5;
    const std::vector<std::int64_t> header = checked_header(hdf5, path, expected_digest, dimension);
    RunLoopState run;
    run.scenario_digest = expected_digest;
    run.history_bytes = header[2];
    run.vtk_index = static_cast<int>(header[3]);
    run.curve_peak = header[4];
    const std::vector<double> t = source.doubles("run/pvd_time");
    const std::vector<std::int64_t> part = source.integers("run/pvd_part", t.size());
    const std::vector<std::int64_t> chars = source.integers("run/pvd_files");
    std::string names(chars.begin(), chars.end());
    std::size_t start = 0;
    for (std::size_t k = 0; k < t.size(); ++k) {
        const std::size_t end = names.find('\n', start);
        run.pvd.push_back({t[k], static_cast<int>(part[k]), names.substr(start, end - start)});
        start = end + 1;
    }
    run.curve_strain = source.doubles("run/curve_strain");
    run.curve_stress = source.doubles("run/curve_stress", run.curve_strain.size());
    run.lattice_vtk_index = static_cast<int>(source.integers("run/lattice_vtk_index", 1)[0]);
    run.counters = get_named<std::int64_t>(source, "counter");
    run.values = get_named<double>(source, "value");
    for (const std::string& name : split_lines(get_text(source, "run/series_names")))
        run.series[name] = source.doubles("run/series_" + name);
    const std::vector<std::int64_t> text = source.integers("run/text");
    run.text.assign(text.begin(), text.end());
    run.reference_temperature = source.doubles("run/reference_temperature_C", 1)[0];
    const std::vector<std::int64_t> stop = source.integers("run/stop");
    const std::string stop_text(stop.begin(), stop.end());
    run.stop_reason = stop_text.substr(0, stop_text.find('\n'));
    run.stop_detail = stop_text.substr(stop_text.find('\n') + 1);
    restore_world(source);
    if (extra) extra(source);
    return run;
}

} // namespace

RunLoopState read_checkpoint(const std::string& path, dem::World& world,
                             std::uint64_t expected_digest, const ExtraRestore& extra) {
    return read_file(
        path, 2, [&](StateSource& source) { world.restore(source); }, expected_digest, extra);
}

RunLoopState read_checkpoint(const std::string& path, dem::World3& world,
                             std::uint64_t expected_digest, const ExtraRestore& extra) {
    const auto restore = [&](StateSource& source) {
        try {
            world.restore(source);
        } catch (const InputError& e) { // World3's own checks do not know the file
            const std::string message = e.what();
            if (message.rfind(path, 0) == 0) throw;
            throw InputError(fmt::format("{}: {}", path, message));
        }
    };
    return read_file(path, 3, restore, expected_digest, extra);
}

InheritedSpecimen inherit_specimen(const std::string& path, dem::World& world) {
    const QuietHdf5 quiet;
    if (!std::filesystem::is_regular_file(path))
        throw InputError(fmt::format("{}: no such checkpoint (a finished or interrupted run "
                                     "with grains writes RUN/checkpoint.h5)",
                                     path));
    const CheckpointFile file(path);
    Hdf5Source source(file.id(), path);
    const std::int64_t format = source.integers("run/header", 5)[0];
    if (format != kFormatVersion)
        throw InputError(fmt::format("{}: checkpoint format {} is not {} (written by another "
                                     "version; run that scenario again)",
                                     path, format, kFormatVersion));
    check_dimension(source, path, 2);
    world.inherit(source, path);
    return {source.doubles("run/reference_temperature_C", 1)[0]};
}

} // namespace thermodem::io
