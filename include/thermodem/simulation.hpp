// thermodem's public C++ interface. A Simulation is one run of a scenario (a TOML file, TOML
// text or an io::Scenario): it builds the specimen, the world and the heat lattice at
// construction (bad input throws InputError and writes nothing), then is stepped (`step`) or
// run to its end (`run`) while it writes its run folder (history.csv, cracks.csv, VTK,
// checkpoints, summary.json). What a run tells its user and asks of it (progress lines,
// messages, a stop request) goes through a RunObserver: the library itself prints nothing,
// starts no process and installs no signal handler; the command line and the Python package
// are its clients. docs/python.md and ARCHITECTURE.md show how the pieces fit.
#pragma once

#include "common/errors.hpp"
#include "dem/world.hpp"
#include "dem/world3.hpp"
#include "io/scenario.hpp"

#include <functional>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

namespace thermodem {

/// Why a run ended (summary.json "stop_reason"; `running` before it has).
enum class StopReason {
    running,
    steps,                      ///< the [run] steps cap
    end_time,                   ///< a coupled run reached its thermal end time
    after_peak_stress_fraction, ///< [stop] / [test]: the load fell below the fraction of its peak
    axial_strain,               ///< [stop] axial_strain: reached
    crushed_after_peak,         ///< a [test] specimen crushed after its peak (a guard tripped)
    interrupted,                ///< a stop request (signal, --max-steps, Python's Ctrl-C)
};
std::string_view to_string(StopReason reason);
/// The reason named by `text` (checkpoints); InputError for an unknown name.
StopReason parse_stop_reason(std::string_view text);

/// What a scenario runs: grains only, grains heated (coupled), heat only, or stages.
enum class RunKind { mechanical, coupled, thermal, staged };
std::string_view to_string(RunKind kind);

/// How much a message matters: `info` (a stage starts, where the results are), `warning` (the
/// line starts with "warning: "), `stop` (the run was interrupted: where its outputs are).
enum class MessageLevel { info, warning, stop };

/// What a run tells its user and asks of it. Every member has a silent default.
class RunObserver {
  public:
    virtual ~RunObserver() = default;
    /// About every 2 s of wall time: a progress line and the completed fraction in [0, 1]
    /// (NaN when unknown).
    virtual void progress(const std::string& line, double fraction);
    /// A line for the user; the run log has it too.
    virtual void message(MessageLevel level, const std::string& line);
    /// Polled between DEM steps and increments: true stops the run as interrupted (its
    /// checkpoint is written; a resume continues it bitwise).
    virtual bool stop_requested();
    /// A run folder is complete (each stage's folder too); `figures`: the scenario asks for
    /// its figures ([output] figures).
    virtual void results_written(const std::string& out_dir, bool figures);
};

/// One row of a run's history, handed to the output observers as history.csv gets it. It holds
/// references: valid during the call only (copy the values to keep them).
struct HistoryRow {
    HistoryRow(const std::string& dir, const std::vector<std::string>& names,
               const std::vector<double>& row, const dem::World* grains)
        : out_dir(dir), columns(names), values(row), world(grains) {}
    HistoryRow(const HistoryRow&) = delete;

    const std::string& out_dir;              ///< the folder it is written in (a stage's)
    const std::vector<std::string>& columns; ///< history.csv's header
    const std::vector<double>& values;       ///< this row, in full precision
    const dem::World* world; ///< the 2D grains now; nullptr in heat-only and 3D runs
    /// The value of a column by name; InputError listing the columns when there is none.
    double operator[](std::string_view column) const;
};

/// A snapshot time of a run: when it writes its VTK series ([run] vtk_interval_steps of a
/// mechanical run and its last state; a coupled or heat-only run's output_times_s). Valid during
/// the call only.
struct SnapshotEvent {
    const std::string& out_dir; ///< the folder (a stage's)
    double time;                ///< (s): the DEM clock, a coupled run's thermal time, the lattice's
    const dem::World* world;    ///< the 2D grains now; nullptr in heat-only and 3D runs
};

/// An output of a run. The run's own files are outputs too: history.csv is the first observer
/// of every run's rows and the VTK series the first of its snapshots (src/run/simulation.cpp);
/// the
/// user's come after them, in the order added. A user's output is fed at the run's history
/// cadence: [run] output_interval_steps of a
/// mechanical or dynamic coupled run, each thermal increment of a quasi-static coupled run,
/// [thermal] history_interval_s of a heat-only run; in every stage of a staged run (each stage
/// is a run folder of its own). A resumed run feeds it from the resumed state on. It must not
/// step the Simulation that calls it.
class OutputObserver {
  public:
    virtual ~OutputObserver() = default;
    /// The columns of the run folder's history, before its first row (also on a resume).
    virtual void history_opened(const std::string& out_dir,
                                const std::vector<std::string>& columns);
    virtual void history_row(const HistoryRow& row);
    /// At each snapshot time (after the run's own VTK files of it are written).
    virtual void snapshot(const SnapshotEvent& event);
    /// The run folder's results are written (summary.json): why the run ended.
    virtual void run_finished(const std::string& out_dir, StopReason reason);
};

/// When a run writes its checkpoint (besides its end and a stop request). The default is the
/// scenario's [checkpoint] (interval_steps DEM steps, interval_wall_s seconds of wall time).
class CheckpointPolicy {
  public:
    virtual ~CheckpointPolicy() = default;
    /// Asked after every DEM step of mechanical and dynamic coupled runs (a quasi-static
    /// coupled run checkpoints after every increment): the DEM steps and wall seconds since the
    /// last checkpoint.
    virtual bool due(long steps_since, double wall_seconds_since) = 0;
};

struct RunOptions {
    std::string out_dir;    ///< the run folder
    int threads = 0;        ///< OpenMP threads; 0: OpenMP's default
    bool resume = false;    ///< continue from OUT/checkpoint.h5 (same scenario bytes)
    long max_steps = 0;     ///< > 0: stop as interrupted after this DEM step (checkpoint kept)
    bool overwrite = false; ///< a fresh run may replace the results in a non-empty folder
    RunObserver* observer = nullptr;               ///< not owned; nullptr: a silent run
    std::vector<OutputObserver*> outputs;          ///< not owned; the user's own outputs
    CheckpointPolicy* checkpoint_policy = nullptr; ///< not owned; nullptr: [checkpoint]
    /// The TOML text of a scenario given as text (Simulation::from_toml): OUT/scenario.toml.
    std::string scenario_text;
};

namespace run {
class Driver;
}

/// One run of a scenario. Move-only.
class Simulation {
  public:
    /// Reads a scenario file (one-stage or staged) and builds its run.
    static Simulation from_file(const std::string& path, RunOptions options);
    /// Scenario TOML text; `origin` is the file it stands for (relative paths resolve against
    /// its folder; messages name it). The run folder gets a copy of the text (scenario.toml).
    static Simulation from_toml(const std::string& text, const std::string& origin,
                                RunOptions options);
    /// One parsed scenario (one stage), e.g. changed in place after io::load_scenario.
    Simulation(io::Scenario scenario, RunOptions options);
    /// The stages of a staged scenario (io::load_stages).
    Simulation(std::vector<io::Scenario> stages, RunOptions options);
    ~Simulation();
    Simulation(Simulation&&) noexcept;
    Simulation& operator=(Simulation&&) noexcept;

    RunKind kind() const;
    /// The scenario of the run (of the current stage in a staged run).
    const io::Scenario& scenario() const;

    /// Opens the run folder (or the checkpoint of a resume) and records the initial state;
    /// `step` and `run` call it when it was not called. Nothing is written before.
    void start();
    /// Advances by up to `n` units: DEM steps (mechanical and dynamic coupled runs), thermal
    /// increments (quasi-static coupled runs), lattice steps (heat-only runs); a staged run
    /// steps its current stage and moves to the next when it ends. Stops early when the run
    /// ends (a stop rule, the end time, a stop request). Returns the units done.
    long step(long n);
    /// What `step` counts ("DEM steps", "increments", "lattice steps").
    std::string_view step_unit() const;
    /// True once the run has ended (stop_reason() is then not `running`).
    bool finished() const;
    StopReason stop_reason() const;
    /// Steps to the end and writes the results (finish). Returns the exit code: 0, or
    /// kExitInterrupted when a stop request ended it.
    int run();
    /// Steps until `stop` returns true (asked after every `check_every` units) or the run ends
    /// by its own rules; does not finish it (finish() then ends it as interrupted, resumable;
    /// or step on). Returns the units done.
    long run_until(const std::function<bool(const Simulation&)>& stop, long check_every = 1);
    /// Adds an output observer (not owned; it must outlive the run); before start().
    void add_output(OutputObserver& output);
    /// Ends the run where it stands: the last outputs, the final checkpoint and summary.json.
    /// A run not finished by its own rules ends as interrupted (resumable). Idempotent.
    int finish();

    /// The DEM world (of the current stage); heat-only and 3D runs have none (InputError).
    dem::World& world();
    const dem::World& world() const;
    /// The 3D DEM world of a run with [specimen] dimension = 3 (InputError otherwise).
    dem::World3& world3();
    /// A coupled run's thermal time (s); NaN for other runs.
    double thermal_time() const;
    /// The grain groups of the scenario by name ([[group]] tables).
    const std::vector<int>& group(const std::string& name) const;
    const RunOptions& options() const;

  private:
    explicit Simulation(std::unique_ptr<run::Driver> driver);
    /// Runs f on the driver; an exception it throws (a guard, a bad inherited state, an
    /// output folder that cannot be written) ends this Simulation: later calls throw RunError
    /// (a new Simulation with resume continues from the last checkpoint).
    template <class F> auto guarded(F f);
    std::unique_ptr<run::Driver> driver_;
    std::string failure_; ///< what stopped the run, when an exception did
};

/// One scenario's check (`thermodem check`): builds it and describes the specimen, the time
/// step and the lattice. Throws InputError for what cannot be built.
std::string check_scenario_file(const std::string& path);

} // namespace thermodem
