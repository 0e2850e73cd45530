#include "run/staged_run.hpp"

#include "common/errors.hpp"
#include "io/checkpoint.hpp"
#include "io/output.hpp"
#include "run/coupled_run.hpp"
#include "run/mechanical_run.hpp"
#include "run/prepared_world.hpp"

#include <filesystem>
#include <fmt/format.h>
#include <fstream>
#include <nlohmann/json.hpp>

namespace thermodem::run {

namespace fs = std::filesystem;

namespace {

/// The stage's summary.json, or null when it has none (not run, or not finished writing).
nlohmann::json read_summary(const std::string& folder) {
    std::ifstream in(fs::path(folder) / "summary.json");
    if (!in) return nullptr;
    try {
        return nlohmann::json::parse(in);
    } catch (const nlohmann::json::exception&) {
        return nullptr;
    }
}

bool finished(const nlohmann::json& summary) {
    return summary.is_object() && summary.value("stop_reason", "") != "interrupted";
}

std::string stage_kind(const io::Scenario& sc) {
    if (io::is_coupled(sc)) return sc.thermal ? "coupled (heat lattice)" : "coupled (heating)";
    if (sc.lab_test) return fmt::format("test ({})", io::to_string(sc.lab_test->type));
    return "mechanical";
}

/// DEM steps a stage's summary reports.
long stage_steps(const nlohmann::json& summary) {
    if (summary.contains("dem_steps")) return summary["dem_steps"].get<long>();
    return summary.value("steps", 0L);
}

/// One stage's entry of OUT/summary.json: what it was and its key results.
nlohmann::json stage_entry(const io::Scenario& sc, const std::string& folder,
                           const nlohmann::json& s) {
    nlohmann::json e = {{"name", sc.stage},
                        {"folder", fs::path(folder).filename().string()},
                        {"kind", stage_kind(sc)}};
    for (const char* key :
         {"stop_reason", "bonds_broken", "bonds_broken_inherited", "cracks_tensile", "cracks_shear",
          "increments", "dem_steps", "steps", "test", "youngs_modulus_Pa", "peak_stress_Pa",
          "poisson_ratio", "tensile_strength_Pa", "peak_force_N"})
        if (s.contains(key)) e[key] = s[key];
    if (sc.heating) {
        e["initial_temperature_C"] = sc.heating->initial_temperature;
        e["final_temperature_C"] = sc.heating->final_temperature;
    }
    return e;
}

/// OUT/summary.json: written when the staged run starts ("running"), after each end. It also
/// keeps the scenario file's digest, which a resume must match.
void write_staged_summary(const std::vector<io::Scenario>& stages, const RunOptions& options,
                          const std::vector<nlohmann::json>& summaries, const std::string& state,
                          std::uint64_t digest) {
    nlohmann::json list = nlohmann::json::array();
    for (std::size_t i = 0; i < summaries.size(); ++i)
        if (summaries[i].is_object())
            list.push_back(stage_entry(
                stages[i], stage_folder(options.out_dir, static_cast<int>(i), stages[i].stage),
                summaries[i]));
    const nlohmann::json summary = {{"scenario", stages.front().file},
                                    {"version", THERMODEM_VERSION},
                                    {"kind", "staged"},
                                    {"stop_reason", state},
                                    {"scenario_digest", digest},
                                    {"stage_count", stages.size()},
                                    {"stages", list}};
    io::write_file_atomic((fs::path(options.out_dir) / "summary.json").string(),
                          summary.dump(2) + "\n");
}

} // namespace

std::string stage_folder(const std::string& out_dir, int index, const std::string& name) {
    return (fs::path(out_dir) / fmt::format("{}_{}", index + 1, name)).string();
}

namespace {

/// A [[stage]] scenario: each stage is the run of its kind in OUT/N_NAME, started from the
/// checkpoint the stage before ended with; OUT/summary.json follows the stages.
class StagedRun final : public Driver {
  public:
    StagedRun(std::vector<io::Scenario> stages, RunOptions options)
        : Driver(std::move(options)), stages_(std::move(stages)), summaries_(stages_.size()) {
        digest_ = stages_.front().digest;
        if (options_.resume) {
            // the folder must hold a staged run of this very file (as a single run's checkpoint)
            const nlohmann::json before = read_summary(options_.out_dir);
            if (!before.is_object() || before.value("kind", "") != "staged")
                throw InputError(fmt::format("{}: nothing to resume (no staged run's summary.json)",
                                             options_.out_dir));
            if (before.value("scenario_digest", std::uint64_t{0}) != digest_)
                throw InputError(fmt::format("{}: the staged run was started from another "
                                             "version of the scenario file; resume needs the "
                                             "same file",
                                             options_.out_dir));
        } else {
            check_staged(stages_); // every stage's specimen (and lattice) builds before writing
        }
    }

    RunKind kind() const override { return RunKind::staged; }
    const io::Scenario& scenario() const override {
        return stages_[std::min(next_, stages_.size() - 1)];
    }
    std::string_view step_unit() const override {
        return stage_ ? stage_->step_unit() : std::string_view("DEM steps");
    }
    StopReason stop_reason() const override { return stop_reason_; }
    dem::World* world() override { return stage_ ? stage_->world() : nullptr; }
    double thermal_time() const override {
        return stage_ ? stage_->thermal_time() : Driver::thermal_time();
    }
    const std::map<std::string, std::vector<int>>* groups() const override {
        return stage_ ? stage_->groups() : nullptr;
    }

    void start() override {
        if (started_) return;
        started_ = true;
        if (!options_.resume) io::prepare_output_folder(options_.out_dir, options_.overwrite);
        std::error_code ec;
        fs::create_directories(options_.out_dir, ec);
        if (ec || !fs::is_directory(options_.out_dir))
            throw InputError(fmt::format("{}: cannot create the output folder", options_.out_dir));
        write_summary("running");
    }

    long advance(long n) override {
        long done = 0;
        while (done < n && stop_reason_ == StopReason::running) {
            if (!stage_ && !open_stage()) continue;
            done += in_stage([&] { return stage_->advance(n - done); });
            if (stage_->stop_reason() != StopReason::running) close_stage();
        }
        return done;
    }

    int finish() override {
        if (finished_) return exit_code();
        finished_ = true;
        if (stop_reason_ == StopReason::running) { // stopped by its caller: resumable
            if (stage_) {
                in_stage([&] { return stage_->finish(); });
                summaries_[next_] = read_summary(folder(next_));
            }
            stop_reason_ = StopReason::interrupted;
            write_summary("interrupted");
        }
        return exit_code();
    }

  private:
    int exit_code() const { return stop_reason_ == StopReason::interrupted ? kExitInterrupted : 0; }
    std::string folder(std::size_t i) const {
        return stage_folder(options_.out_dir, static_cast<int>(i), stages_[i].stage);
    }
    void write_summary(const std::string& state) const {
        write_staged_summary(stages_, options_, summaries_, state, digest_);
    }

    /// Runs f on the current stage; a stage that fails (bad inherited state, a guard) is
    /// recorded in OUT/summary.json before the error goes on.
    template <class F> long in_stage(F f) {
        try {
            return f();
        } catch (...) {
            summaries_[next_] = read_summary(folder(next_));
            write_summary(fmt::format("failed in stage '{}'", stages_[next_].stage));
            throw;
        }
    }

    /// Starts stage next_ (skips it when a resumed run had finished it). False when there was
    /// none to start (skipped, or the --max-steps budget is spent).
    bool open_stage() {
        io::Scenario& sc = stages_[next_];
        const std::string dir = folder(next_);
        if (next_ > 0) sc.from_checkpoint = io::checkpoint_path(folder(next_ - 1));
        nlohmann::json done = options_.resume ? read_summary(dir) : nlohmann::json();
        if (finished(done)) {
            summaries_[next_] = done;
            steps_before_ += stage_steps(done);
            next_stage();
            return false;
        }
        RunOptions stage_options = options_;
        stage_options.out_dir = dir;
        stage_options.overwrite = true; // the staged run's own folder (a stage redone afresh)
        stage_options.scenario_text.clear();
        // resume the stage that was interrupted; a stage not started yet starts afresh
        stage_options.resume = options_.resume && fs::exists(io::checkpoint_path(dir));
        if (options_.max_steps > 0) {
            if (steps_before_ >= options_.max_steps) {
                stop_reason_ = StopReason::interrupted;
                write_summary("interrupted");
                return false;
            }
            stage_options.max_steps = options_.max_steps - steps_before_;
        }
        tell(fmt::format("stage {}/{} '{}' ({}) -> {}", next_ + 1, stages_.size(), sc.stage,
                         stage_kind(sc), dir));
        in_stage([&] {
            stage_ = io::is_coupled(sc) ? make_coupled_run(sc, stage_options)
                                        : make_mechanical_run(sc, stage_options);
            stage_->start();
            return 0L;
        });
        return true;
    }

    /// The current stage ended: its results, then the next stage (or the end).
    void close_stage() {
        const int rc = in_stage([&] { return static_cast<long>(stage_->finish()); });
        summaries_[next_] = read_summary(folder(next_));
        const StopReason reason = stage_->stop_reason();
        stage_.reset();
        if (rc != 0) {
            stop_reason_ = StopReason::interrupted;
            write_summary("interrupted");
            return;
        }
        steps_before_ += stage_steps(summaries_[next_]);
        last_stage_reason_ = reason;
        next_stage();
    }

    void next_stage() {
        if (++next_ < stages_.size()) return;
        stop_reason_ = last_stage_reason_;
        write_summary("finished");
        tell(fmt::format("staged run done: {} stages, results in {}", stages_.size(),
                         options_.out_dir));
    }

    std::vector<io::Scenario> stages_;
    std::vector<nlohmann::json> summaries_;
    std::uint64_t digest_ = 0;
    std::size_t next_ = 0;          ///< the stage running (or next to run)
    std::unique_ptr<Driver> stage_; ///< its run
    long steps_before_ = 0;         ///< DEM steps of the stages before (for --max-steps)
    StopReason stop_reason_ = StopReason::running;
    StopReason last_stage_reason_ = StopReason::end_time;
};

} // namespace

std::unique_ptr<Driver> make_staged_run(std::vector<io::Scenario> stages, RunOptions options) {
    return std::make_unique<StagedRun>(std::move(stages), std::move(options));
}

std::string check_staged(const std::vector<io::Scenario>& stages) {
    std::string text = fmt::format("{} stages", stages.size());
    for (const io::Scenario& sc : stages) {
        std::string line;
        if (io::is_coupled(sc)) {
            line = check_coupled(sc);
        } else {
            const PreparedWorld p = prepare_world(sc);
            line = fmt::format("{}\n  time step {:.4g} s (critical {:.4g} s)", describe_specimen(p),
                               p.world->config().time_step, p.critical_time_step);
        }
        text += fmt::format("\n  stage {} '{}' ({}): {}", sc.stage_index + 1, sc.stage,
                            stage_kind(sc), line);
    }
    return text;
}

} // namespace thermodem::run
