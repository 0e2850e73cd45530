#include "io/output.hpp"

#include "common/errors.hpp"
#include "io/vti_writer.hpp"
#include "io/vtu_writer3.hpp"

#include <algorithm>
#include <cctype>
#include <chrono>
#include <ctime>
#include <filesystem>
#include <fmt/format.h>
#include <fstream>
#include <sstream>

namespace thermodem::io {

namespace fs = std::filesystem;

namespace {

/// True when `dir` holds a staged run (its summary.json says so).
bool holds_staged_run(const std::string& dir) {
    std::ifstream in(fs::path(dir) / "summary.json");
    if (!in) return false;
    try {
        return nlohmann::json::parse(in).value("kind", "") == "staged";
    } catch (const nlohmann::json::exception&) {
        return false;
    }
}

/// A file or folder a run writes (what --overwrite removes); stage folders (N_NAME with a
/// run.log) only in the folder of a staged run.
bool is_result(const fs::directory_entry& entry, bool staged) {
    const std::string name = entry.path().filename().string();
    if (entry.is_directory())
        return staged && !name.empty() && std::isdigit(static_cast<unsigned char>(name[0])) &&
               name.find('_') != std::string::npos && fs::exists(entry.path() / "run.log");
    static const std::vector<std::string> files = {
        "history.csv",  "cracks.csv",         "summary.json",  "series.pvd",
        "profiles.csv", "section_forces.csv", "checkpoint.h5", "run.log"};
    return std::find(files.begin(), files.end(), name) != files.end() ||
           name.ends_with(".partial") || name.ends_with(".png") ||
           (name.ends_with(".vtu") && (name.starts_with("grains_") || name.starts_with("cracks_") ||
                                       name.starts_with("platens_"))) ||
           (name.ends_with(".vti") && name.starts_with("temperature_"));
}

} // namespace

void prepare_output_folder(const std::string& dir, bool overwrite) {
    std::error_code ec;
    if (!fs::exists(dir, ec)) return;
    if (!fs::is_directory(dir, ec))
        throw InputError(
            fmt::format("{}: cannot create the output folder: a file of that name exists", dir));
    if (fs::is_empty(dir, ec)) return;
    if (!overwrite)
        throw InputError(fmt::format(
            "{}: the output folder is not empty{}; give --overwrite to replace its results, "
            "--resume to continue the run in it, or another folder",
            dir, fs::exists(fs::path(dir) / "summary.json") ? " (it holds a run's results)" : ""));
    const bool staged = holds_staged_run(dir);
    std::vector<fs::path> doomed;
    for (const auto& entry : fs::directory_iterator(dir, ec))
        if (is_result(entry, staged)) doomed.push_back(entry.path());
    for (const fs::path& p : doomed) {
        fs::remove_all(p, ec);
        if (ec)
            throw InputError(
                fmt::format("{}: --overwrite cannot remove it: {}", p.string(), ec.message()));
    }
}

RunOutput::RunOutput(const std::string& dir, bool resume, bool overwrite) : dir_(dir) {
    std::error_code ec;
    if (!resume) prepare_output_folder(dir, overwrite);
    fs::create_directories(dir, ec);
    if (ec || !fs::is_directory(dir))
        throw InputError(fmt::format("{}: cannot create the output folder: {}", dir,
                                     ec ? ec.message() : "a file of that name exists"));
    if (resume) {
        // an interrupted run finished its files: take history.csv back, the rest is rewritten
        if (!fs::exists(path("history.csv.partial")) && fs::exists(path("history.csv")))
            fs::rename(path("history.csv"), path("history.csv.partial"));
        if (!fs::exists(path("history.csv.partial")))
            throw InputError(fmt::format("{}: nothing to resume (no history.csv)", dir));
        fs::remove(path("summary.json"), ec);
        fs::remove(path("cracks.csv"), ec);
        log_.open(path("run.log"), std::ios::app);
        if (!log_) throw InputError(fmt::format("{}: the output folder is not writable", dir));
        return;
    }
    log_.open(path("run.log"));
    history_.open(path("history.csv.partial"));
    if (!log_ || !history_)
        throw InputError(fmt::format("{}: the output folder is not writable", dir));
}

void RunOutput::resume(std::int64_t history_bytes, std::size_t columns, int vtk_index,
                       const std::vector<PvdEntry>& pvd, int lattice_vtk_index) {
    const std::string partial = path("history.csv.partial");
    if (static_cast<std::int64_t>(fs::file_size(partial)) < history_bytes)
        throw InputError(fmt::format("{}: shorter than at the checkpoint; cannot resume", partial));
    fs::resize_file(partial, static_cast<std::uintmax_t>(history_bytes));
    history_.open(partial, std::ios::app);
    if (!history_) throw InputError(fmt::format("{}: cannot be reopened", partial));
    columns_ = columns;
    vtk_index_ = vtk_index;
    lattice_index_ = lattice_vtk_index;
    pvd_ = pvd;
}

std::int64_t RunOutput::history_bytes() {
    history_.flush();
    return static_cast<std::int64_t>(fs::file_size(path("history.csv.partial")));
}

std::string RunOutput::path(const std::string& name) const {
    return (fs::path(dir_) / name).string();
}

void RunOutput::log(const std::string& line) {
    const std::time_t now = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
    char stamp[32];
    std::strftime(stamp, sizeof stamp, "%Y-%m-%d %H:%M:%S", std::localtime(&now));
    log_ << stamp << "  " << line << '\n';
    log_.flush();
}

void RunOutput::history_header(const std::vector<std::string>& columns) {
    columns_ = columns.size();
    for (std::size_t i = 0; i < columns.size(); ++i)
        history_ << (i ? "," : "") << columns[i];
    history_ << '\n';
}

void RunOutput::history_row(const std::vector<double>& values) {
    if (values.size() != columns_) throw std::logic_error("history row does not match its header");
    for (std::size_t i = 0; i < values.size(); ++i)
        history_ << (i ? "," : "") << fmt::format("{}", values[i]);
    history_ << '\n';
    history_.flush(); // a long run's progress can be followed in history.csv.partial
}

void RunOutput::vtk(const dem::World& world) {
    vtk(world, world.time());
}

void RunOutput::vtk(const dem::World& world, double time) {
    const std::string grains = fmt::format("grains_{:06d}.vtu", vtk_index_);
    const std::string cracks = fmt::format("cracks_{:06d}.vtu", vtk_index_);
    write_grains_vtu(path(grains), world);
    write_cracks_vtu(path(cracks), world);
    pvd_.push_back({time, 0, grains});
    pvd_.push_back({time, 1, cracks});
    if (!world.platens().empty()) {
        const std::string platens = fmt::format("platens_{:06d}.vtu", vtk_index_);
        write_platens_vtu(path(platens), world);
        pvd_.push_back({time, 3, platens});
    }
    write_pvd(path("series.pvd"), pvd_);
    ++vtk_index_;
}

void RunOutput::vtk(const dem::World3& world) {
    const std::string grains = fmt::format("grains_{:06d}.vtu", vtk_index_);
    const std::string cracks = fmt::format("cracks_{:06d}.vtu", vtk_index_);
    write_grains3_vtu(path(grains), world);
    write_cracks3_vtu(path(cracks), world);
    pvd_.push_back({world.time(), 0, grains});
    pvd_.push_back({world.time(), 1, cracks});
    write_pvd(path("series.pvd"), pvd_);
    ++vtk_index_;
}

void RunOutput::lattice_vtk(double time, const std::array<int, 3>& nodes,
                            const std::array<double, 3>& first_node, double spacing,
                            const std::vector<double>& temperature) {
    const std::string name = fmt::format("temperature_{:06d}.vti", lattice_index_++);
    write_temperature_vti(path(name), nodes, first_node, spacing, temperature);
    pvd_.push_back({time, 2, name});
    write_pvd(path("series.pvd"), pvd_);
}

void RunOutput::write_text(const std::string& name, const std::string& text) {
    write_file_atomic(path(name), text);
}

std::string cracks_csv(const dem::World& world, bool borehole) {
    const bool thermal = !world.grains().temperature.empty();
    std::ostringstream o;
    o << "step,time_s,x_m,y_m,mode,grain_a,grain_b,bond" << (thermal ? ",temperature_C" : "")
      << (borehole ? ",borehole_temperature_C\n" : "\n");
    for (const dem::Crack& c : world.cracks()) {
        o << fmt::format("{},{},{},{},{},{},{},{}", c.step, c.time, c.position.x(), c.position.y(),
                         c.mode == dem::CrackMode::tensile ? "tensile" : "shear", c.grain_a,
                         c.grain_b, c.bond);
        if (thermal) o << fmt::format(",{}", c.temperature);
        o << (borehole ? fmt::format(",{}\n", c.borehole_temperature) : "\n");
    }
    return o.str();
}

std::string cracks_csv(const dem::World3& world) {
    std::ostringstream o;
    o << "step,time_s,x_m,y_m,z_m,normal_x,normal_y,normal_z,area_m2,mode,grain_a,grain_b,bond\n";
    for (const dem::Crack3& c : world.cracks())
        o << fmt::format("{},{},{},{},{},{},{},{},{},{},{},{},{}\n", c.step, c.time, c.position.x(),
                         c.position.y(), c.position.z(), c.normal.x(), c.normal.y(), c.normal.z(),
                         c.area, c.mode == dem::CrackMode::tensile ? "tensile" : "shear", c.grain_a,
                         c.grain_b, c.bond);
    return o.str();
}

void RunOutput::finish(const dem::World3& world, const nlohmann::json& summary) {
    write_file_atomic(path("cracks.csv"), cracks_csv(world));
    finish_files(summary);
}

void RunOutput::finish(const dem::World& world, const nlohmann::json& summary, bool borehole) {
    write_file_atomic(path("cracks.csv"), cracks_csv(world, borehole));
    finish_files(summary);
}

void RunOutput::finish_files(const nlohmann::json& summary) {
    history_.close();
    if (!history_) throw InputError(fmt::format("{}: writing history.csv failed", dir_));
    fs::rename(path("history.csv.partial"), path("history.csv"));
    write_file_atomic(path("summary.json"), summary.dump(2) + "\n");
}

} // namespace thermodem::io
