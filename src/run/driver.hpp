// The run driver: every kind of run (mechanical, coupled, heat-only, staged) is a Driver that
// thermodem::Simulation starts, steps and finishes. The base class holds what all of them share:
// the options, the observer (messages, progress, stop requests) and the progress cadence.
#pragma once

#include "thermodem/simulation.hpp"

#include <chrono>
#include <functional>
#include <limits>
#include <map>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

namespace thermodem::io {
class RunOutput;
}

namespace thermodem::run {

using Clock = std::chrono::steady_clock;

/// Wall seconds since `t`.
double seconds_since(Clock::time_point t);
/// "12 s", "3.4 min", "1.2 h".
std::string format_duration(double seconds);

class Driver {
  public:
    /// Sets the OpenMP threads of the run (options.threads > 0) before anything is built.
    explicit Driver(RunOptions options);
    virtual ~Driver() = default;
    Driver(const Driver&) = delete;
    Driver& operator=(const Driver&) = delete;

    virtual RunKind kind() const = 0;
    virtual const io::Scenario& scenario() const = 0;
    /// Opens the outputs (or resumes) and records the initial state; once.
    virtual void start() = 0;
    /// Up to n units after start(); returns the units done (fewer when the run ends).
    virtual long advance(long n) = 0;
    virtual std::string_view step_unit() const = 0;
    virtual StopReason stop_reason() const = 0;
    /// Writes the results where the run stands; returns the exit code. Once.
    virtual int finish() = 0;
    virtual dem::World* world() { return nullptr; }
    /// A 3D run's world ([specimen] dimension = 3); nullptr otherwise.
    virtual dem::World3* world3() { return nullptr; }
    /// A coupled run's thermal time (s); NaN otherwise.
    virtual double thermal_time() const { return std::numeric_limits<double>::quiet_NaN(); }
    virtual const std::map<std::string, std::vector<int>>* groups() const { return nullptr; }

    /// An output observer for the run (before start; a staged run hands it to each stage).
    void add_output(OutputObserver& output) { options_.outputs.push_back(&output); }

    bool started() const { return started_; }
    bool finished_writing() const { return finished_; }
    const RunOptions& options() const { return options_; }

  protected:
    /// A line for the user (the observer's message).
    void tell(const std::string& line, MessageLevel level = MessageLevel::info) const {
        if (options_.observer) options_.observer->message(level, line);
    }
    /// True when the last progress line is more than 2 s old (the first: 2 s after start).
    bool progress_due() {
        if (seconds_since(last_progress_) <= 2.0) return false;
        last_progress_ = Clock::now();
        return true;
    }
    void show_progress(const std::string& line, double fraction) const {
        if (options_.observer) options_.observer->progress(line, fraction);
    }
    /// The observer's stop request, or the max_steps budget (DEM steps) spent.
    bool stop_requested(long dem_steps) const {
        return (options_.max_steps > 0 && dem_steps >= options_.max_steps) ||
               (options_.observer && options_.observer->stop_requested());
    }
    /// The folder is complete: the observer may make its figures.
    void results_written(bool figures) const {
        if (options_.observer) options_.observer->results_written(options_.out_dir, figures);
    }
    void restart_progress_clock() { last_progress_ = Clock::now(); }

    /// The run's outputs: its own files first (history.csv into `out`, unless resuming: the
    /// file has its header; the snapshot files by `write_snapshot`), then the user's. Then the
    /// history's columns go to each (`history_opened`).
    void open_outputs(io::RunOutput& out, std::vector<std::string> columns, bool resuming,
                      std::function<void(const SnapshotEvent&)> write_snapshot);
    /// One history row to each output (with the world, if any).
    void write_history_row(const std::vector<double>& values, const dem::World* world);
    /// A snapshot time: each output's `snapshot` (the run's own files first).
    void write_snapshot(double time, const dem::World* world);
    /// Each output's `run_finished`, once the results are written.
    void outputs_finished(StopReason reason) const;
    /// The wall-time checkpoint interval counts from the start of the stepping.
    void restart_checkpoint_clock() { last_checkpoint_ = Clock::now(); }

    /// The [checkpoint] cadence of every run: due when `interval_steps` DEM steps or
    /// `interval_wall_s` seconds of wall time have passed since the last checkpoint.
    /// RunOptions::checkpoint_policy replaces it.
    bool checkpoint_due(const io::Scenario& sc, long dem_steps) const {
        const long steps = dem_steps - steps_at_checkpoint_;
        if (options_.checkpoint_policy)
            return options_.checkpoint_policy->due(steps, seconds_since(last_checkpoint_));
        return (sc.checkpoint_interval_steps > 0 && steps >= sc.checkpoint_interval_steps) ||
               (sc.checkpoint_interval_wall > 0 &&
                seconds_since(last_checkpoint_) >= sc.checkpoint_interval_wall);
    }
    /// A checkpoint of the state after `dem_steps` was written (or resumed from).
    void checkpoint_written(long dem_steps) {
        steps_at_checkpoint_ = dem_steps;
        last_checkpoint_ = Clock::now();
    }

    RunOptions options_;
    Clock::time_point start_time_ = Clock::now();
    bool started_ = false;
    bool finished_ = false;

  private:
    Clock::time_point last_progress_ = Clock::now();
    Clock::time_point last_checkpoint_ = Clock::now();
    long steps_at_checkpoint_ = 0;
    std::vector<std::string> history_columns_;
    std::vector<std::unique_ptr<OutputObserver>> run_files_; ///< history.csv, snapshot files
    std::vector<OutputObserver*> outputs_;                   ///< run_files_, then the user's
};

} // namespace thermodem::run
