// How a calibration or a study runs its child `thermodem run` processes: a RunLauncher takes a
// batch of runs and returns their exit codes. LocalRunLauncher starts them on this machine, at
// most `jobs` at once; the Python package passes one that submits them to any
// concurrent.futures.Executor (local processes, MPI ranks, a Dask cluster).
#pragma once

#include <chrono>
#include <string>
#include <vector>

namespace thermodem::app {

/// One child run: `thermodem run SCENARIO -o OUT_DIR --threads THREADS --quiet --overwrite
/// [--no-figures]`, its stdout and stderr in LOG.
struct ChildRun {
    std::string name; ///< for progress lines and error messages
    std::string scenario, out_dir, log;
    int threads = 1;
    bool figures = false;
};

/// After a stop request, how long the running runs have to stop by themselves before they are
/// sent SIGTERM (a run stops at the end of its current step or check interval).
inline constexpr std::chrono::seconds kStopGrace{10};

/// The exit code of a run that was never started (the batch was interrupted first).
inline constexpr int kRunNotStarted = -1;

class RunLauncher {
  public:
    virtual ~RunLauncher() = default;
    /// Runs every run of `runs` and returns their exit codes in the same order (128 + the
    /// signal for a run a signal ended; kRunNotStarted for one an interrupt kept from
    /// starting). After a stop request (interrupt_requested()) it starts no more runs and
    /// returns once the running ones have stopped (sent SIGTERM after kStopGrace).
    virtual std::vector<int> run(const std::vector<ChildRun>& runs) = 0;
};

/// Child processes of this machine, at most `jobs` at once; with a progress label, a line on
/// stderr as each run starts and ends ("LABEL: started NAME", "... finished (exit N) in T s").
class LocalRunLauncher final : public RunLauncher {
  public:
    explicit LocalRunLauncher(int jobs, std::string progress_label = {})
        : jobs_(jobs), progress_label_(std::move(progress_label)) {}
    std::vector<int> run(const std::vector<ChildRun>& runs) override;

  private:
    int jobs_;
    std::string progress_label_;
};

} // namespace thermodem::app
