// The run folder: history.csv (named columns with units), cracks.csv, VTK series with
// series.pvd, run.log and summary.json. Files that grow during the run are written under a
// ".partial" name and renamed when the run ends, so an interrupted run never leaves a file
// that looks like a finished result.
#pragma once

#include "dem/world.hpp"
#include "dem/world3.hpp"
#include "io/vtk_writer.hpp"

#include <array>
#include <cstdint>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace thermodem::io {

class RunOutput {
  public:
    /// Creates the folder (or, with `resume`, continues its run); throws InputError if it
    /// cannot be created or written. A fresh run needs an empty or absent folder, or
    /// `overwrite`, which first removes every result a run writes (remove_results).
    explicit RunOutput(const std::string& dir, bool resume = false, bool overwrite = false);

    const std::string& dir() const { return dir_; }
    void log(const std::string& line);
    void history_header(const std::vector<std::string>& columns);
    void history_row(const std::vector<double>& values);
    void vtk(const dem::World& world);
    /// Grains and cracks listed in series.pvd at `time` (a coupled run's thermal time).
    void vtk(const dem::World& world, double time);
    /// A 3D world's grains (polyhedra) and cracks (face polygons), listed in series.pvd.
    void vtk(const dem::World3& world);
    /// One temperature-lattice snapshot (temperature_NNNNNN.vti), listed in series.pvd.
    void lattice_vtk(double time, const std::array<int, 3>& nodes,
                     const std::array<double, 3>& first_node, double spacing,
                     const std::vector<double>& temperature);
    /// Continues a run from a checkpoint: history.csv (back under its .partial name) is cut to
    /// `history_bytes` and appended to; the VTK series continues from `vtk_index`.
    void resume(std::int64_t history_bytes, std::size_t columns, int vtk_index,
                const std::vector<PvdEntry>& pvd, int lattice_vtk_index = 0);
    std::int64_t history_bytes();
    int vtk_index() const { return vtk_index_; }
    int lattice_vtk_index() const { return lattice_index_; }
    const std::vector<PvdEntry>& pvd() const { return pvd_; }
    /// Writes a whole result file at once (temporary name, then rename).
    void write_text(const std::string& name, const std::string& text);
    /// Writes cracks.csv (with borehole_temperature_C when `borehole`) and summary.json and
    /// renames history.csv into place.
    void finish(const dem::World& world, const nlohmann::json& summary, bool borehole = false);
    /// The same for a 3D world (cracks.csv: cracks3_csv).
    void finish(const dem::World3& world, const nlohmann::json& summary);
    /// Renames history.csv into place and writes summary.json (runs without grains).
    void finish_files(const nlohmann::json& summary);

  private:
    std::string path(const std::string& name) const;

    std::string dir_;
    std::ofstream log_;
    std::ofstream history_;
    std::size_t columns_ = 0;
    int vtk_index_ = 0;
    int lattice_index_ = 0;
    std::vector<PvdEntry> pvd_;
};

/// Throws InputError unless `dir` is absent or empty, or `overwrite` (then the results a run
/// writes there are removed: result files, *.partial, VTK series, every *.png, and in a
/// staged run's folder its stage folders; other files stay). Called before anything is
/// written.
void prepare_output_folder(const std::string& dir, bool overwrite);

/// cracks.csv text: step,time_s,x_m,y_m,mode,grain_a,grain_b,bond (+ temperature_C when the
/// run is thermally coupled, + borehole_temperature_C when `borehole`)
std::string cracks_csv(const dem::World& world, bool borehole = false);
/// cracks.csv of a 3D world: step,time_s,x_m,y_m,z_m,normal_x,normal_y,normal_z,area_m2,mode,
/// grain_a,grain_b,bond (position: the bond's centroid, normal from grain_a to grain_b)
std::string cracks_csv(const dem::World3& world);

} // namespace thermodem::io
