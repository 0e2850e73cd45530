// Checkpoints of a run in one HDF5 file, OUTDIR/checkpoint.h5: the world's state (dem::World
// or dem::World3 save/restore) and the run loop's own state (output positions, the compression
// curve so far). Written to checkpoint.h5.partial and renamed, so a crash mid-write leaves the
// last complete checkpoint. A 3D world's file says so (run/dimension = 3); a file without it is
// 2D (as every 2D checkpoint is written): a checkpoint of the other dimension is refused.
#pragma once

#include "dem/world.hpp"
#include "io/vtk_writer.hpp"

#include <cstdint>
#include <functional>
#include <limits>
#include <map>
#include <string>
#include <vector>

namespace thermodem::dem {
class World3;
}

namespace thermodem::io {

/// What the run loop must restore besides the world.
struct RunLoopState {
    std::uint64_t scenario_digest = 0; ///< FNV-1a of the scenario file: resume refuses a change
    std::int64_t history_bytes = 0;    ///< length of history.csv at the checkpoint
    int vtk_index = 0;
    std::vector<PvdEntry> pvd;
    std::vector<double> curve_strain, curve_stress;
    std::int64_t curve_peak = 0;
    int lattice_vtk_index = 0;
    /// The driver's own loop state, each piece by its name (the coupled run: its counters,
    /// statistics and profiles so far; the mechanical run: the specimen strains of its curve).
    std::map<std::string, std::int64_t> counters;
    std::map<std::string, double> values;
    std::map<std::string, std::vector<double>> series;
    std::string text;
    /// Look-ups by name; a missing name is an InputError (not a checkpoint of this kind of run).
    std::int64_t counter(const std::string& name) const;
    double value(const std::string& name) const;
    const std::vector<double>& series_of(const std::string& name) const;
    /// The temperature at which the specimen is stress-free (a coupled run's T0; NaN for a
    /// mechanical run): a run that inherits the specimen expands from it.
    double reference_temperature = std::numeric_limits<double>::quiet_NaN();
    /// A run's last checkpoint, written when it ended: why it stopped (empty while running),
    /// so that resuming a finished run only writes its results again.
    std::string stop_reason, stop_detail;
};

/// What a run inheriting a specimen takes besides the world's state.
struct InheritedSpecimen {
    double reference_temperature; ///< (°C) NaN when the saved run was not thermally coupled
};

/// More state to store with the world (the coupled run's lattice).
using ExtraSave = std::function<void(StateSink&)>;
using ExtraRestore = std::function<void(StateSource&)>;

/// OUTDIR/checkpoint.h5, the one checkpoint of a run folder.
std::string checkpoint_path(const std::string& out_dir);

void write_checkpoint(const std::string& path, const dem::World& world, const RunLoopState& run,
                      const ExtraSave& extra = {});
/// The same file for a 3D world (dem::World3::save), marked as 3D.
void write_checkpoint(const std::string& path, const dem::World3& world, const RunLoopState& run,
                      const ExtraSave& extra = {});
/// Throws InputError unless `path` is a checkpoint of this format written for this scenario
/// file and a world of this dimension (2 or 3; checked before a resume touches the run folder).
void check_checkpoint(const std::string& path, std::uint64_t expected_digest, int dimension = 2);
/// Restores the world and returns the loop state; throws InputError for a missing or
/// unreadable file, one of another dimension, or one written for another scenario.
RunLoopState read_checkpoint(const std::string& path, dem::World& world,
                             std::uint64_t expected_digest, const ExtraRestore& extra = {});
RunLoopState read_checkpoint(const std::string& path, dem::World3& world,
                             std::uint64_t expected_digest, const ExtraRestore& extra = {});

/// Gives `world` the specimen saved in the checkpoint at `path` (dem::World::inherit): the
/// start of a later stage or of a scenario with [specimen] from_checkpoint. Throws InputError
/// for a missing file, another format, a 3D checkpoint or another specimen.
InheritedSpecimen inherit_specimen(const std::string& path, dem::World& world);

} // namespace thermodem::io
